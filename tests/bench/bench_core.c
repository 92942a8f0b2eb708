/* make bench: wall-clock figures (indicative, this machine) and single-call targets for
 * callgrind instruction counts (deterministic). Not part of make test. */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "qp_hover.h"
#include "qp_tables.h"
#include "rotor_file.h"

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static volatile qp_real sink;
static rotor_file rf;
static qp_rotor rot;

/* Targets for callgrind --toggle-collect: keep them out of line. */
__attribute__((noinline)) void bench_target_lookup1000(void)
{
    qp_coeffs c;
    for (int i = 0; i < 1000; i++) {
        if (qp_airfoil_coeffs(&qp_table_naca0012, (qp_real)(0.001 * (i % 300)), (qp_real)(1e5 + 500.0 * i), 0.2f,
                              NULL, &c) >= 0)
            sink += c.cl;
    }
}

__attribute__((noinline)) void bench_target_solve(qp_hover_ws *ws)
{
    qp_hover_result r;
    qp_diag d;
    if (qp_hover_solve(&rot, &rf.op, 0.0917f, ws, &r, NULL, &d) >= 0) sink += r.power_w;
}

__attribute__((noinline)) void bench_target_trim(qp_hover_ws *ws, qp_real thrust_n)
{
    qp_hover_result r;
    qp_diag d;
    if (qp_hover_trim(&rot, &rf.op, thrust_n, ws, &r, NULL, &d) >= 0) sink += r.power_w;
}

/* Not counted: brings the workspace to a trimmed state nearby. */
__attribute__((noinline)) void bench_warmup_trim(qp_hover_ws *ws)
{
    qp_hover_result r;
    qp_diag d;
    if (qp_hover_trim(&rot, &rf.op, 82.42f, ws, &r, NULL, &d) >= 0) sink += r.power_w;
}

int main(int argc, char **argv)
{
    char err[200];
    if (rotor_file_load("host_sim/rotors/baseline_700.ini", &rf, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    qp_diag d;
    if (qp_rotor_init(&rf.def, &rot, &d) != QP_OK) return 1;
    qp_hover_ws ws;
    if (qp_hover_ws_reset(&ws) != QP_OK) return 1;
    if (argc > 2 && strcmp(argv[1], "--once") == 0) {
        /* one call of a target, for instruction counting */
        if (!strcmp(argv[2], "lookup1000")) bench_target_lookup1000();
        else if (!strcmp(argv[2], "solve-cold")) bench_target_solve(&ws);
        else if (!strcmp(argv[2], "trim-cold")) bench_target_trim(&ws, 82.42f);
        else if (!strcmp(argv[2], "trim-warm")) {
            bench_warmup_trim(&ws); /* previous trim at 82.42 N (not counted) */
            bench_target_trim(&ws, 83.5f);
        } else return 2;
        return 0;
    }
    printf("bench (%s build, %d stations; wall clock on this machine, indicative only)\n",
#ifdef QP_REAL_DOUBLE
           "double",
#else
           "float",
#endif
           rot.n);
    int n = 2000000;
    double t0 = now_s();
    for (int k = 0; k < n / 1000; k++) bench_target_lookup1000();
    double t1 = now_s();
    printf("  airfoil lookup:            %8.1f ns per call\n", (t1 - t0) / n * 1e9);
    int m = 20000;
    t0 = now_s();
    for (int k = 0; k < m; k++) {
        if (qp_hover_ws_reset(&ws) != QP_OK) return 1;
        bench_target_solve(&ws);
    }
    t1 = now_s();
    printf("  hover solve, cold start:   %8.2f us per call\n", (t1 - t0) / m * 1e6);
    t0 = now_s();
    for (int k = 0; k < m; k++) bench_target_solve(&ws);
    t1 = now_s();
    printf("  hover solve, warm start:   %8.2f us per call\n", (t1 - t0) / m * 1e6);
    t0 = now_s();
    for (int k = 0; k < m; k++) {
        if (qp_hover_ws_reset(&ws) != QP_OK) return 1;
        bench_target_trim(&ws, 82.42f);
    }
    t1 = now_s();
    printf("  hover trim, cold start:    %8.2f us per call\n", (t1 - t0) / m * 1e6);
    qp_hover_result r;
    t0 = now_s();
    for (int k = 0; k < m; k++) {
        /* the flight-code pattern: thrust changes a little between calls */
        if (qp_hover_trim(&rot, &rf.op, 82.42f + (qp_real)(k % 7) * 0.3f, &ws, &r, NULL, &d) >= 0) sink += r.power_w;
    }
    t1 = now_s();
    printf("  hover trim, warm start:    %8.2f us per call\n", (t1 - t0) / m * 1e6);
    printf("  workspace sizes: qp_rotor %zu B, qp_hover_ws %zu B, qp_hover_result %zu B, stations %zu B\n",
           sizeof(qp_rotor), sizeof(qp_hover_ws), sizeof(qp_hover_result), sizeof(qp_hover_stations));
    return 0;
}
