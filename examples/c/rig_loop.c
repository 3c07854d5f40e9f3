/*
 * rig_loop.c: the loop a rig runs at the controller's sample period:
 *
 *   every T:  read the sensors -> estimate -> hs_controller_step -> write the valve command
 *
 * woken at absolute times by clock_nanosleep(CLOCK_MONOTONIC,
 * TIMER_ABSTIME), with SCHED_FIFO priority where the system allows it
 * (root, or CAP_SYS_NICE), and the memory locked with mlockall. The
 * sensors and the valve here are stand-ins (read_sensors, write_command):
 * a rig puts its I/O there. The estimator is the one of params.h, the
 * scenario's (the Butterworth chain, the Kalman filter, the pressure
 * filters), so the controller sees what it saw in the simulator. It measures the period jitter, the wake-up
 * time minus the scheduled one, and prints p50, p99 and max.
 *
 *   rig_loop [seconds]          (default 60)
 */
#define _GNU_SOURCE
#include <math.h>
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>

#include "params.h"

#define NS_PER_S 1000000000L

/* Stand-in for the rig's sensors: a piston that follows the last command,
 * its position read by a 1 um encoder, pressures near rest. */
typedef struct {
    double position, pressure_a, pressure_b;
} RawSensors;

static double piston[HS_AXES];

static RawSensors read_sensors(int axis, double u_last, double t) {
    piston[axis] += 0.05 * u_last * HS_SAMPLE_PERIOD;
    RawSensors raw = {
        .position = round((0.1 + piston[axis]) * 1e6) / 1e6,
        .pressure_a = 64e5 + 1e5 * sin(t),
        .pressure_b = 57e5,
    };
    return raw;
}

/* The estimator of params.h: what the controller was designed and
 * simulated with (the laboratory's chain or Kalman filter), or the raw
 * samples for ideal sensors. */
#if defined(HS_ESTIMATOR_BUTTERWORTH)
static HsChainState chain[HS_AXES];
#elif defined(HS_ESTIMATOR_KALMAN)
static double kalman[HS_AXES][3];
#endif
#if defined(HS_HAS_PRESSURE_FILTER)
static HsBiquadState pressure[HS_AXES][2];
#endif

static void settle(int axis, RawSensors raw) {
#if defined(HS_ESTIMATOR_BUTTERWORTH)
    hs_chain_settle(&HS_POSITION_CHAIN, &chain[axis], raw.position, 0.0);
#elif defined(HS_ESTIMATOR_KALMAN)
    kalman[axis][0] = raw.position;
    kalman[axis][1] = 0.0;
    kalman[axis][2] = 0.0;
#endif
#if defined(HS_HAS_PRESSURE_FILTER)
    hs_biquad_settle(&HS_PRESSURE_FILTER, &pressure[axis][0], raw.pressure_a);
    hs_biquad_settle(&HS_PRESSURE_FILTER, &pressure[axis][1], raw.pressure_b);
#endif
    (void)raw;
    (void)axis;
}

static HsMeasurement estimate(int axis, RawSensors raw) {
    HsMeasurement m = {
        .position = raw.position,
        .velocity = 0.0,
        .acceleration = NAN,
        .pressure_a = raw.pressure_a,
        .pressure_b = raw.pressure_b,
        .supply_pressure = NAN,
    };
#if defined(HS_ESTIMATOR_BUTTERWORTH)
    hs_chain_step(&HS_POSITION_CHAIN, &chain[axis], raw.position, HS_SAMPLE_PERIOD, &m.position, &m.velocity);
#elif defined(HS_ESTIMATOR_KALMAN)
    hs_kalman_step(&HS_KALMAN, &kalman[axis], raw.position);
    m.position = kalman[axis][0];
    m.velocity = kalman[axis][1];
    m.acceleration = kalman[axis][2];
#endif
#if defined(HS_HAS_PRESSURE_FILTER)
    m.pressure_a = hs_biquad_step(&HS_PRESSURE_FILTER, &pressure[axis][0], raw.pressure_a);
    m.pressure_b = hs_biquad_step(&HS_PRESSURE_FILTER, &pressure[axis][1], raw.pressure_b);
#endif
    (void)axis;
    return m;
}

/* Stand-in for the valve amplifier's output. */
static volatile double valve_output[HS_AXES];
static void write_command(int axis, double u) { valve_output[axis] = u; }

static int by_value(const void *a, const void *b) {
    long x = *(const long *)a, y = *(const long *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv) {
    double seconds = argc > 1 ? atof(argv[1]) : 60.0;
    long period = (long)llround(HS_SAMPLE_PERIOD * 1e9);
    long samples = (long)(seconds / HS_SAMPLE_PERIOD);
    if (samples < 1 || period < 1) {
        fprintf(stderr, "usage: %s [seconds > T]\n", argv[0]);
        return 2;
    }
    long *late = malloc((size_t)samples * sizeof *late);
    if (late == NULL) {
        perror("malloc");
        return 2;
    }
    struct sched_param sp = {.sched_priority = 80};
    int fifo = sched_setscheduler(0, SCHED_FIFO, &sp) == 0;
    int locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
    HsController c[HS_AXES];
    double u[HS_AXES] = {0};
    for (int i = 0; i < HS_AXES; i++) {
        if (hs_controller_init(&c[i], &HS_LAWS[i], HS_SAMPLE_PERIOD) != HS_STATUS_OK) {
            fprintf(stderr, "axis %d: hs_controller_init failed\n", i + 1);
            return 1;
        }
        settle(i, read_sensors(i, 0.0, 0.0));
    }
    memset(late, 0, (size_t)samples * sizeof *late);
    struct timespec next;
    clock_gettime(CLOCK_MONOTONIC, &next);
    for (long k = 0; k < samples; k++) {
        next.tv_nsec += period;
        while (next.tv_nsec >= NS_PER_S) {
            next.tv_nsec -= NS_PER_S;
            next.tv_sec += 1;
        }
        clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, NULL);
        struct timespec woke;
        clock_gettime(CLOCK_MONOTONIC, &woke);
        late[k] = (woke.tv_sec - next.tv_sec) * NS_PER_S + (woke.tv_nsec - next.tv_nsec);
        double t = (double)k * HS_SAMPLE_PERIOD;
        for (int i = 0; i < HS_AXES; i++) {
            HsMeasurement m = estimate(i, read_sensors(i, u[i], t));
            HsReference r = {.position = 0.1 + 0.01 * sin(t), .velocity = 0.01 * cos(t), .acceleration = -0.01 * sin(t), .jerk = 0.0};
            if (hs_controller_step(&c[i], &m, &r, NULL, &u[i]) != HS_STATUS_OK) {
                u[i] = 0.0;
            }
            write_command(i, u[i]);
        }
    }
    qsort(late, (size_t)samples, sizeof *late, by_value);
    printf("%s: %ld periods of %ld us (%s, memory %s): wake-up jitter p50 %.1f us, p99 %.1f us, max %.1f us\n",
           HS_SCENARIO, samples, period / 1000, fifo ? "SCHED_FIFO 80" : "SCHED_OTHER (no permission for SCHED_FIFO)",
           locked ? "locked" : "not locked", (double)late[samples / 2] / 1e3,
           (double)late[(long)(0.99 * (double)(samples - 1))] / 1e3, (double)late[samples - 1] / 1e3);
    free(late);
    return 0;
}
