/*
 * abi.c: the C ABI of hydroservo-control, called from C as a rig calls it:
 * error codes for NULL pointers and bad parameters, state get/set as a
 * rollback, reset, poles to gains, and a non-finite input that nulls the
 * valve. Prints "abi: all checks passed" and exits 0, or names the first
 * check that failed and exits 1. Links without -lm: the library needs only
 * the C library.
 */
#include <stdio.h>
#include <string.h>

#include "hydroservo_control.h"

static int failures = 0;

#define CHECK(cond)                                                   \
    do {                                                              \
        if (!(cond)) {                                                \
            fprintf(stderr, "abi.c:%d: failed: %s\n", __LINE__, #cond); \
            failures++;                                               \
        }                                                             \
    } while (0)

static HsMeasurement at(double x) {
    HsMeasurement m;
    memset(&m, 0, sizeof m);
    m.position = x;
    m.pressure_a = 60e5;
    m.pressure_b = 55e5;
    m.acceleration = 0.0 / 0.0;
    m.supply_pressure = 0.0 / 0.0;
    return m;
}

int main(void) {
    HsLaw pid;
    memset(&pid, 0, sizeof pid);
    pid.tag = HS_LAW_PID;
    pid.pid.k_p = 10.0;
    pid.pid.k_i = 50.0;
    pid.pid.k_d = 0.2;
    pid.pid.derivative_filter = 4e-3;
    pid.pid.anti_windup = true;
    HsController c;
    CHECK(hs_controller_init(NULL, &pid, 1e-3) == HS_STATUS_NULL_POINTER);
    CHECK(hs_controller_init(&c, NULL, 1e-3) == HS_STATUS_NULL_POINTER);
    CHECK(hs_controller_init(&c, &pid, 0.0) == HS_STATUS_INVALID_PARAMETER);
    CHECK(hs_controller_init(&c, &pid, 1.0 / 0.0) == HS_STATUS_INVALID_PARAMETER);
    HsLaw bad = pid;
    bad.pid.k_p = -1.0;
    CHECK(hs_controller_init(&c, &bad, 1e-3) == HS_STATUS_INVALID_PARAMETER);
    CHECK(hs_controller_init(&c, &pid, 1e-3) == HS_STATUS_OK);

    /* By hand (the PID's doc): e = 0.01 -> u = 0.1 + 5e-4, then e = 0.008. */
    HsReference r = {.position = 0.11, .velocity = 0.0, .acceleration = 0.0, .jerk = 0.0};
    HsMeasurement m1 = at(0.10), m2 = at(0.102);
    double u1, u2, u;
    HsOutput out;
    CHECK(hs_controller_step(&c, &m1, &r, &out, &u1) == HS_STATUS_OK);
    CHECK(u1 > 0.1005 - 1e-15 && u1 < 0.1005 + 1e-15);
    CHECK(out.channels[0] == 5e-4 * 1.0 || (out.channels[0] > 5e-4 - 1e-18 && out.channels[0] < 5e-4 + 1e-18));
    HsLawState saved;
    CHECK(hs_controller_get_state(&c, &saved) == HS_STATUS_OK);
    CHECK(hs_controller_step(&c, &m2, &r, NULL, &u2) == HS_STATUS_OK);
    /* Rollback: the same step again from the saved state, bit for bit. */
    CHECK(hs_controller_set_state(&c, &saved) == HS_STATUS_OK);
    CHECK(hs_controller_step(&c, &m2, &r, NULL, &u) == HS_STATUS_OK);
    CHECK(memcmp(&u, &u2, sizeof u) == 0);
    /* Reset: the first step again. */
    CHECK(hs_controller_reset(&c) == HS_STATUS_OK);
    CHECK(hs_controller_step(&c, &m1, &r, NULL, &u) == HS_STATUS_OK);
    CHECK(memcmp(&u, &u1, sizeof u) == 0);
    /* A NULL reference holds the measured position: zero error, zero command. */
    CHECK(hs_controller_reset(&c) == HS_STATUS_OK);
    CHECK(hs_controller_step(&c, &m1, NULL, NULL, &u) == HS_STATUS_OK);
    CHECK(u == 0.0);
    CHECK(hs_controller_step(&c, NULL, &r, NULL, &u) == HS_STATUS_NULL_POINTER);
    CHECK(hs_controller_step(&c, &m1, &r, NULL, NULL) == HS_STATUS_NULL_POINTER);
    /* A non-finite measurement nulls the valve and leaves the state. */
    CHECK(hs_controller_get_state(&c, &saved) == HS_STATUS_OK);
    HsMeasurement broken = at(0.0 / 0.0);
    u = 0.5;
    CHECK(hs_controller_step(&c, &broken, &r, NULL, &u) == HS_STATUS_NON_FINITE);
    CHECK(u == 0.0);
    HsLawState after;
    CHECK(hs_controller_get_state(&c, &after) == HS_STATUS_OK);
    CHECK(memcmp(&after, &saved, sizeof after) == 0);
    /* A saturated command is clamped to the valve's travel. */
    HsReference far = {.position = 10.0, .velocity = 0.0, .acceleration = 0.0, .jerk = 0.0};
    CHECK(hs_controller_reset(&c) == HS_STATUS_OK);
    CHECK(hs_controller_step(&c, &m1, &far, &out, &u) == HS_STATUS_OK);
    CHECK(u == 1.0 && out.u > 1.0);

    /* Poles to gains: -100 +- 40i gives s^2 + 200 s + 11600. */
    HsPole poles[3] = {{-100.0, 40.0}, {-100.0, -40.0}, {-150.0, 0.0}};
    double gains[3];
    CHECK(hs_gains_from_poles(poles, 2, gains) == HS_STATUS_OK);
    CHECK(gains[0] == 200.0 && gains[1] == 11600.0);
    CHECK(hs_gains_from_poles(poles, 3, gains) == HS_STATUS_OK);
    CHECK(gains[0] == 350.0 && gains[1] == 41600.0 && gains[2] == 1740000.0);
    HsPole unstable[2] = {{1.0, 0.0}, {-1.0, 0.0}};
    CHECK(hs_gains_from_poles(unstable, 2, gains) == HS_STATUS_INVALID_POLES);
    CHECK(hs_gains_from_poles(poles, 1, gains) == HS_STATUS_INVALID_POLES);
    CHECK(hs_gains_from_poles(NULL, 2, gains) == HS_STATUS_NULL_POINTER);

    /* The estimators: a biquad's impulse response, a Kalman filter that takes the sample. */
    HsBiquad f = {.b = {0.25, 0.5, 0.25}, .a = {0.0, 0.0}};
    HsBiquadState s = {0.0, 0.0};
    CHECK(hs_biquad_step(&f, &s, 1.0) == 0.25 && hs_biquad_step(&f, &s, 0.0) == 0.5);
    HsKalman k = {.transition = {{1.0, 1e-3, 5e-7}, {0.0, 1.0, 1e-3}, {0.0, 0.0, 1.0}}, .gain = {1.0, 0.0, 0.0}};
    double state[3] = {0.1, 0.2, 0.0};
    CHECK(hs_kalman_step(&k, &state, 0.25) == HS_STATUS_OK && state[0] == 0.25);
    CHECK(hs_kalman_step(NULL, &state, 0.25) == HS_STATUS_NULL_POINTER);

    if (failures > 0) {
        fprintf(stderr, "abi: %d check(s) failed\n", failures);
        return 1;
    }
    printf("abi: all checks passed\n");
    return 0;
}
