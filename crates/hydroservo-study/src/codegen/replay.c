/*
 * replay.c: steps the controllers of params.h through a trajectory.csv that
 * hydroservo wrote for the same scenario, sample by sample, and compares
 * each valve command with the log's.
 *
 *   replay trajectory.csv
 *
 * For every row and axis it builds the measurement the controller got (the
 * columns of params.h: `_meas` / `_est` with laboratory sensors, the true
 * signals with ideal ones) and the reference with its derivatives, calls
 * hs_controller_step and compares the command with `u<i>` bit for bit. It
 * prints `max |u - u_log| = ...` and exits 0 only when every command is
 * bit-identical; 1 when one differs; 2 when the log cannot be read (a
 * missing column, a row that is not every sample).
 *
 * Written by `hydroservo codegen`; the same file for every scenario.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "params.h"

#define MAX_COLUMNS 512

static int column_index(char *const *names, int count, const char *name, const char *file) {
    if (name == NULL) {
        return -1;
    }
    for (int i = 0; i < count; i++) {
        if (strcmp(names[i], name) == 0) {
            return i;
        }
    }
    fprintf(stderr, "%s: no column %s, which the controller of params.h reads\n", file, name);
    exit(2);
}

static double value_or_nan(const double *row, int index) {
    return index < 0 ? NAN : row[index];
}

static uint64_t bits_of(double x) {
    uint64_t b;
    memcpy(&b, &x, sizeof b);
    return b;
}

int main(int argc, char **argv) {
    if (argc != 2) {
        fprintf(stderr, "usage: %s trajectory.csv\n", argv[0]);
        return 2;
    }
    const char *file = argv[1];
    FILE *in = fopen(file, "r");
    if (in == NULL) {
        perror(file);
        return 2;
    }
    char *line = NULL;
    size_t cap = 0;
    if (getline(&line, &cap, in) < 0) {
        fprintf(stderr, "%s: empty\n", file);
        return 2;
    }
    line[strcspn(line, "\r\n")] = '\0';
    char *names[MAX_COLUMNS];
    int count = 0;
    for (char *tok = strtok(line, ","); tok != NULL && count < MAX_COLUMNS; tok = strtok(NULL, ",")) {
        names[count++] = strdup(tok);
    }
    int col_t = column_index(names, count, "t", file);
    int pos[HS_AXES], vel[HS_AXES], acc[HS_AXES], pa[HS_AXES], pb[HS_AXES], ps[HS_AXES];
    int ref[HS_AXES], ref_v[HS_AXES], ref_a[HS_AXES], ref_j[HS_AXES], cmd[HS_AXES];
    HsController controllers[HS_AXES];
    for (int i = 0; i < HS_AXES; i++) {
        pos[i] = column_index(names, count, HS_COL_POSITION[i], file);
        vel[i] = column_index(names, count, HS_COL_VELOCITY[i], file);
        acc[i] = column_index(names, count, HS_COL_ACCELERATION[i], file);
        pa[i] = column_index(names, count, HS_COL_PRESSURE_A[i], file);
        pb[i] = column_index(names, count, HS_COL_PRESSURE_B[i], file);
        ps[i] = column_index(names, count, HS_COL_SUPPLY_PRESSURE[i], file);
        ref[i] = column_index(names, count, HS_COL_REFERENCE[i], file);
        ref_v[i] = column_index(names, count, HS_COL_REFERENCE_VELOCITY[i], file);
        ref_a[i] = column_index(names, count, HS_COL_REFERENCE_ACCELERATION[i], file);
        ref_j[i] = column_index(names, count, HS_COL_REFERENCE_JERK[i], file);
        cmd[i] = column_index(names, count, HS_COL_COMMAND[i], file);
        HsStatus status = hs_controller_init(&controllers[i], &HS_LAWS[i], HS_SAMPLE_PERIOD);
        if (status != HS_STATUS_OK) {
            fprintf(stderr, "params.h: axis %d: hs_controller_init gives status %d\n", i + 1, (int)status);
            return 2;
        }
    }
    double row[MAX_COLUMNS];
    long samples = 0, differing = 0;
    double max_difference = 0.0;
    while (getline(&line, &cap, in) > 0) {
        char *p = line;
        for (int c = 0; c < count; c++) {
            char *end;
            row[c] = strtod(p, &end);
            if (end == p) {
                fprintf(stderr, "%s: row %ld, column %s: not a number\n", file, samples + 2, names[c]);
                return 2;
            }
            p = (*end == ',') ? end + 1 : end;
        }
        /* The controller runs at every sample: the log must hold every one. */
        double t_expected = (double)samples * HS_SAMPLE_PERIOD;
        if (fabs(row[col_t] - t_expected) > 1e-9 * fmax(1.0, t_expected)) {
            fprintf(stderr,
                    "%s: row %ld has t = %.17g s, the controller's sample %ld is at %.17g s: replay needs every "
                    "sample (record_every = 1)\n",
                    file, samples + 2, row[col_t], samples, t_expected);
            return 2;
        }
        for (int i = 0; i < HS_AXES; i++) {
            HsMeasurement m = {
                .position = row[pos[i]],
                .velocity = row[vel[i]],
                .acceleration = value_or_nan(row, acc[i]),
                .pressure_a = row[pa[i]],
                .pressure_b = row[pb[i]],
                .supply_pressure = value_or_nan(row, ps[i]),
            };
            HsReference r = {
                .position = value_or_nan(row, ref[i]),
                .velocity = value_or_nan(row, ref_v[i]),
                .acceleration = value_or_nan(row, ref_a[i]),
                .jerk = value_or_nan(row, ref_j[i]),
            };
            double u;
            HsStatus status = hs_controller_step(&controllers[i], &m, ref[i] < 0 ? NULL : &r, NULL, &u);
            if (status != HS_STATUS_OK) {
                fprintf(stderr, "%s: row %ld, axis %d: hs_controller_step gives status %d\n", file, samples + 2,
                        i + 1, (int)status);
                return 1;
            }
            double logged = row[cmd[i]];
            double difference = fabs(u - logged);
            if (difference > max_difference) {
                max_difference = difference;
            }
            if (bits_of(u) != bits_of(logged)) {
                if (differing == 0) {
                    fprintf(stderr, "first difference: row %ld (t = %.17g s), axis %d: u = %.17g, u_log = %.17g\n",
                            samples + 2, row[col_t], i + 1, u, logged);
                }
                differing++;
            }
        }
        samples++;
    }
    free(line);
    fclose(in);
    printf("max |u - u_log| = %.3e over %ld samples x %d axes (%s); %ld commands differ\n", max_difference, samples,
           HS_AXES, HS_SCENARIO, differing);
    return (differing == 0 && samples > 0) ? 0 : 1;
}
