/*
 * step_cost.c: the cost of one hs_controller_step of each axis's law in
 * params.h, from C, as a rig calls it.
 *
 *   step_cost [steps]          (default 1000000)
 *
 * Each step is timed alone with clock_gettime(CLOCK_MONOTONIC) after a
 * warm-up of 10^4 steps; the inputs move along a slow sine so that no
 * step repeats the previous one. Prints, per axis, the median and the
 * maximum over `steps` steps, and the timer's own cost (an empty pair of
 * clock_gettime calls, median), which each figure includes; then the mean
 * of a batch of the same steps with one clock pair around it, which
 * includes making the inputs (a few sin and cos). It runs
 * under SCHED_FIFO where the system allows it, so that the maximum is the
 * step's and not another process's time slice.
 */
#define _GNU_SOURCE
#include <math.h>
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "params.h"

static double now_ns(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

/* The inputs at time t: a slow sine, so that no step repeats the last. */
static void inputs(double t, HsMeasurement *m, HsReference *r) {
    HsMeasurement measured = {
        .position = 0.1 + 0.02 * sin(t),
        .velocity = 0.02 * cos(t),
        .acceleration = -0.02 * sin(t),
        .pressure_a = 64e5 + 5e5 * sin(3.0 * t),
        .pressure_b = 57e5 - 5e5 * sin(3.0 * t),
        .supply_pressure = NAN,
    };
    HsReference reference = {.position = 0.1 + 0.021 * sin(t), .velocity = 0.021 * cos(t), .acceleration = 0.0, .jerk = 0.0};
    *m = measured;
    *r = reference;
}

static int by_value(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv) {
    long steps = argc > 1 ? atol(argv[1]) : 1000000;
    if (steps < 1) {
        fprintf(stderr, "usage: %s [steps >= 1]\n", argv[0]);
        return 2;
    }
    struct sched_param sp = {.sched_priority = 80};
    int fifo = sched_setscheduler(0, SCHED_FIFO, &sp) == 0;
    double *cost = malloc((size_t)steps * sizeof *cost);
    if (cost == NULL) {
        perror("malloc");
        return 2;
    }
    for (long k = 0; k < steps; k++) {
        double t0 = now_ns();
        cost[k] = now_ns() - t0;
    }
    qsort(cost, (size_t)steps, sizeof *cost, by_value);
    double timer = cost[steps / 2];
    printf("%s, T = %g s, %s: timer overhead %.0f ns (median, included below)\n", HS_SCENARIO, HS_SAMPLE_PERIOD,
           fifo ? "SCHED_FIFO 80" : "SCHED_OTHER", timer);
    for (int i = 0; i < HS_AXES; i++) {
        HsController c;
        if (hs_controller_init(&c, &HS_LAWS[i], HS_SAMPLE_PERIOD) != HS_STATUS_OK) {
            fprintf(stderr, "axis %d: hs_controller_init failed\n", i + 1);
            return 1;
        }
        double sink = 0.0;
        for (long k = -10000; k < steps; k++) {
            double t = (double)(k + 10000) * HS_SAMPLE_PERIOD;
            HsMeasurement m;
            HsReference r;
            inputs(t, &m, &r);
            double u;
            double t0 = now_ns();
            HsStatus status = hs_controller_step(&c, &m, &r, NULL, &u);
            double dt = now_ns() - t0;
            if (status != HS_STATUS_OK) {
                fprintf(stderr, "axis %d: step %ld: status %d\n", i + 1, k, (int)status);
                return 1;
            }
            sink += u;
            if (k >= 0) {
                cost[k] = dt;
            }
        }
        /* The mean, one clock pair around all the steps: below the timer's resolution. */
        hs_controller_reset(&c);
        double batch0 = now_ns();
        for (long k = 0; k < steps; k++) {
            double t = (double)k * HS_SAMPLE_PERIOD;
            HsMeasurement m;
            HsReference r;
            inputs(t, &m, &r);
            double u;
            hs_controller_step(&c, &m, &r, NULL, &u);
            sink += u;
        }
        double mean = (now_ns() - batch0) / (double)steps;
        qsort(cost, (size_t)steps, sizeof *cost, by_value);
        printf("axis %d (%s): median %.0f ns, p99 %.0f ns, max %.0f ns over %ld steps; mean with its inputs %.1f ns (u sum %.3g)\n",
               i + 1, HS_LAW_NAMES[i], cost[steps / 2], cost[(long)(0.99 * (double)(steps - 1))], cost[steps - 1], steps,
               mean, sink);
    }
    free(cost);
    return 0;
}
