/* make bench: wall-clock figures (indicative, this machine) and single-call targets for
 * callgrind instruction counts (deterministic). Not part of make test. */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "qp_forward.h"
#include "estimator_host.h"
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

/* The default model (what a rotor file gets when it says nothing: qp_hover_physics_set_validated)
 * beside the reference-design setting of baseline_700.ini above; same rotor, same thrust. */
static qp_rotor rot_validated;
static int setup_validated(void)
{
    qp_rotor_def d = rf.def;
    qp_diag dg;
    if (qp_hover_physics_set_validated(&d.physics) != QP_OK) return 1;
    return qp_rotor_init(&d, &rot_validated, &dg) == QP_OK ? 0 : 1;
}

__attribute__((noinline)) void bench_target_trim_validated(qp_hover_ws *ws, qp_real thrust_n)
{
    qp_hover_result r;
    qp_diag d;
    if (qp_hover_trim(&rot_validated, &rf.op, thrust_n, ws, &r, NULL, &d) >= 0) sink += r.power_w;
}

/* Not counted: brings the workspace to a trimmed state nearby. */
__attribute__((noinline)) void bench_warmup_trim(qp_hover_ws *ws)
{
    qp_hover_result r;
    qp_diag d;
    if (qp_hover_trim(&rot, &rf.op, 82.42f, ws, &r, NULL, &d) >= 0) sink += r.power_w;
}

static rotor_file ch;
static qp_rotor ch_rot;
static qp_hub ch_hub;

static int setup_forward(int n_psi, int n_r, qp_forward_op *op)
{
    char err[200];
    if (rotor_file_load("host_sim/rotors/ch47_model.ini", &ch, err, sizeof err)) return -1;
    ch.def.n_stations = (uint8_t)n_r;
    qp_diag d;
    if (qp_rotor_init(&ch.def, &ch_rot, &d) != QP_OK || qp_hub_init(&ch.hub, &ch_rot, &ch_hub, &d) != QP_OK) return -1;
    memset(op, 0, sizeof *op);
    op->rotor_speed_rpm = ch.op.rotor_speed_rpm;
    op->air = ch.op.air;
    op->tip_loss = true;
    op->inflow = QP_INFLOW_DREES;
    op->n_azimuth = (uint8_t)n_psi;
    op->speed_m_s = 20.0f;
    op->collective_rad = 0.14f;
    return 0;
}

/* revolutions of the last forward target: make bench divides the instructions by revolutions x
 * azimuth steps x stations (the cost per blade element and azimuth step) */
static unsigned fwd_last_revs;

__attribute__((noinline)) void bench_target_revolution(qp_forward_op *op, qp_forward_ws *ws)
{
    /* a warm periodic pass at fixed controls: the revolution integrations of one solve */
    qp_forward_result r;
    qp_diag d;
    if (qp_forward_solve(&ch_rot, &ch_hub, op, ws, &r, &d) >= 0) {
        sink += r.power_w;
        fwd_last_revs = r.revolutions;
    }
}

__attribute__((noinline)) void bench_target_forward_trim(qp_forward_op *op, qp_forward_ws *ws)
{
    qp_forward_result r;
    qp_diag d;
    if (qp_forward_trim(&ch_rot, &ch_hub, op, QP_TRIM_THRUST, 354.0f, 0.03f, ws, &r, &d) >= 0) {
        sink += r.power_w;
        fwd_last_revs = r.trim_revolutions;
    }
}

static vehicle_file veh;
static uint32_t est_last_evals;
static qp_rotor est_mr, est_tr;
static qp_est_config est_cfg;

static int setup_estimator(void)
{
    char err[300];
    if (vehicle_file_load("tables/vehicles/responder_700/responder_700.ini", &veh, err, sizeof err)) return -1;
    qp_diag d;
    if (qp_rotor_init(&veh.main.def, &est_mr, &d) != QP_OK || qp_rotor_init(&veh.tail, &est_tr, &d) != QP_OK) return -1;
    if (qp_est_config_defaults(&est_cfg, &veh.v, &qp_map_responder_700, &est_mr, &est_tr) != QP_OK) return 1;
    return 0;
}

static void fill_inputs(qp_est_inputs *in, uint32_t t, qp_real speed)
{
    qp_sample s = {0, t, true};
    s.value = 98000.0f; in->static_pressure_pa = s;
    s.value = 290.0f; in->oat_k = s;
    s.value = 1500.0f + (qp_real)(t % 7); in->rotor_rpm = s;
    s.value = speed; in->airspeed_m_s = s;
    in->groundspeed_m_s = s;
    s.value = 0.0f; in->climb_m_s = s;
    s.value = 48.0f; in->battery_v = s;
    s.value = 16.0f + 0.1f * (qp_real)(t % 5); in->battery_a = s;
    s.value = 1.0f; in->consumed_ah = s;
}

__attribute__((noinline)) void bench_warm_est(qp_est_state *st, uint32_t t, qp_real speed)
{
    qp_est_inputs in;
    fill_inputs(&in, t, speed);
    qp_est_out o;
    if (qp_est_step(&est_cfg, st, &in, t, &o) >= 0) sink += o.endurance_now_s;
}

__attribute__((noinline)) void bench_target_est_step(qp_est_state *st, uint32_t t, qp_real speed)
{
    qp_est_inputs in;
    fill_inputs(&in, t, speed);
    qp_est_out o;
    if (qp_est_step(&est_cfg, st, &in, t, &o) >= 0) sink += o.endurance_now_s;
    est_last_evals = o.hover_evaluations;
}

__attribute__((noinline)) void bench_target_map_slice(void)
{
    /* one slice refresh: QP_MAP_NV power values for the current mass, density and rotor speed */
    for (int k = 0; k < QP_MAP_NV; k++) {
        qp_real p;
        if (qp_perf_map_power(&qp_map_responder_700, qp_map_responder_700.speed_m_s[k], 8.3f, 1.15f, 1480.0f, &p) >= 0)
            sink += p;
    }
}

static int est_once(const char *mode)
{
    if (setup_estimator()) return 1;
    static qp_est_state st;
    qp_diag d;
    if (!strcmp(mode, "est-limit")) {
        /* the step at its limits: cold workspaces, a stalled rotor (ten times the mass) and every
         * input away from the last step; stops at its work budget */
        est_cfg.mass_kg = 10.0f * est_cfg.vehicle->mass_kg;
        if (qp_est_init(&est_cfg, &st, &d) != QP_OK) return 1;
        if (qp_hover_ws_reset(&st.main_ws) != QP_OK || qp_hover_ws_reset(&st.tail_ws) != QP_OK) return 1;
        bench_target_est_step(&st, 1000, 0.0f);
        fprintf(stderr, "evaluations %u\n", (unsigned)est_last_evals);
        return 0;
    }
    if (qp_est_init(&est_cfg, &st, &d) != QP_OK) return 1;
    qp_real v = strstr(mode, "hover") ? 0.0f : 12.0f;
    for (uint32_t t = 0; t < 1000; t += 100) bench_warm_est(&st, t, v);
    bench_target_est_step(&st, 1000, v);
    if (strstr(mode, "hover")) fprintf(stderr, "evaluations %u\n", (unsigned)est_last_evals);
    return 0;
}

static void bench_estimator(void)
{
    if (setup_estimator()) return;
    qp_est_state st;
    qp_diag d;
    if (qp_est_init(&est_cfg, &st, &d) != QP_OK) return;
    for (int b = 0; b < 2; b++) {
        qp_real v = b ? 12.0f : 0.0f;
        int m = 20000;
        double t0 = now_s();
        for (int k = 0; k < m; k++) bench_target_est_step(&st, (uint32_t)(k * 100), v);
        double t1 = now_s();
        printf("  estimator step (%s):%*s%8.2f us per call\n", b ? "cruise, map" : "hover, BEMT", b ? 3 : 3, "", (t1 - t0) / m * 1e6);
    }
    int m = 200000;
    double t0 = now_s();
    for (int k = 0; k < m; k++) bench_target_map_slice();
    double t1 = now_s();
    printf("  map-slice refresh (11 speeds): %6.3f us per call\n", (t1 - t0) / m * 1e6);
    printf("  estimator state %zu B, config %zu B, map %zu B\n", sizeof(qp_est_state), sizeof(qp_est_config), sizeof(qp_perf_map));
}

static void bench_forward(int n_psi, int n_r)
{
    qp_forward_op op;
    if (setup_forward(n_psi, n_r, &op)) return;
    qp_forward_ws ws;
    if (qp_forward_ws_reset(&ws) != QP_OK) return;
    bench_target_revolution(&op, &ws); /* warm */
    int m = 200;
    double t0 = now_s();
    for (int k = 0; k < m; k++) bench_target_revolution(&op, &ws);
    double t1 = now_s();
    printf("  forward solve %2d x %2d, warm:  %8.3f ms per call (%d revolutions)\n", n_psi, n_r, (t1 - t0) / m * 1e3,
           ws.revolutions);
    m = 20;
    t0 = now_s();
    for (int k = 0; k < m; k++) {
        if (qp_forward_ws_reset(&ws) != QP_OK) return;
        qp_forward_op o = op;
        bench_target_forward_trim(&o, &ws);
    }
    t1 = now_s();
    qp_forward_result fr;
    qp_diag fd;
    qp_forward_op oc = op;
    if (qp_forward_ws_reset(&ws) != QP_OK || qp_forward_trim(&ch_rot, &ch_hub, &oc, QP_TRIM_THRUST, 354.0f, 0.03f, &ws, &fr, &fd) < 0)
        return;
    printf("  forward trim %2d x %2d, cold:   %8.3f ms per call (%u iterations, %u solves, %u revolutions)\n", n_psi, n_r,
           (t1 - t0) / m * 1e3, (unsigned)fr.trim_iterations, (unsigned)fr.trim_solves, (unsigned)fr.trim_revolutions);
    /* flight-code pattern: retrim as the speed changes by 0.5 m/s, from the previous state */
    qp_forward_op o = op;
    m = 40;
    t0 = now_s();
    for (int k = 0; k < m; k++) {
        o.speed_m_s = 20.0f + 0.5f * (qp_real)(k % 4);
        bench_target_forward_trim(&o, &ws);
    }
    t1 = now_s();
    o.speed_m_s = 20.5f;
    if (qp_forward_trim(&ch_rot, &ch_hub, &o, QP_TRIM_THRUST, 354.0f, 0.03f, &ws, &fr, &fd) < 0) return;
    printf("  forward trim %2d x %2d, warm:   %8.3f ms per call (20.5 m/s after 20: %u iterations, %u solves, %u revolutions)\n",
           n_psi, n_r, (t1 - t0) / m * 1e3, (unsigned)fr.trim_iterations, (unsigned)fr.trim_solves,
           (unsigned)fr.trim_revolutions);
    printf("  forward workspace %zu B, hub %zu B\n", sizeof(qp_forward_ws), sizeof(qp_hub));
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
        else if (!strcmp(argv[2], "solve-warm")) {
            qp_hover_result r;
            for (int i = 0; i < 3; i++) /* not counted: converge the workspace at this collective */
                if (qp_hover_solve(&rot, &rf.op, 0.0917f, &ws, &r, NULL, &d) >= 0) sink += r.power_w;
            bench_target_solve(&ws);
        }
        else if (!strcmp(argv[2], "trim-cold")) bench_target_trim(&ws, 82.42f);
        else if (!strcmp(argv[2], "trim-cold-default")) {
            if (setup_validated()) return 1;
            bench_target_trim_validated(&ws, 82.42f);
        }
        else if (!strncmp(argv[2], "est-", 4)) return est_once(argv[2]);
        else if (!strcmp(argv[2], "map-slice")) bench_target_map_slice();
        else if (!strncmp(argv[2], "forward", 7)) {
            int big = strstr(argv[2], "36") != NULL;
            qp_forward_op op;
            if (setup_forward(big ? 36 : 24, big ? 40 : 20, &op)) return 1;
            qp_forward_ws fws;
            if (qp_forward_ws_reset(&fws) != QP_OK) return 1;
            if (strstr(argv[2], "trim")) bench_target_forward_trim(&op, &fws);
            else {
                bench_warmup_trim(&ws);
                bench_target_revolution(&op, &fws);
            }
            fprintf(stderr, "elements %u revolutions %u\n", fwd_last_revs * (unsigned)op.n_azimuth * ch_rot.n,
                    fwd_last_revs);
        }
        else if (!strcmp(argv[2], "trim-warm")) {
            bench_warmup_trim(&ws); /* previous trim at 82.42 N (not counted) */
            bench_target_trim(&ws, 83.5f);
        } else if (!strcmp(argv[2], "trim-detail")) {
            /* not a benchmark: how a cold trim and a warm retrim spend their rotor solves */
            qp_hover_result r;
            const qp_real t_n[3] = {82.42f, 83.5f, 82.0f};
            for (int i = 0; i < 3; i++) {
                qp_status st = qp_hover_trim(&rot, &rf.op, t_n[i], &ws, &r, NULL, &d);
                printf("trim %.2f N (%s): status %d, %u rotor solves, %u annulus evaluations\n", (double)t_n[i],
                       i ? "warm" : "cold", (int)st, (unsigned)r.trim_iterations, (unsigned)r.evaluations);
            }
            for (int i = 0; i < 3; i++) {
                qp_status st = qp_hover_solve(&rot, &rf.op, 0.0917f, &ws, &r, NULL, &d);
                printf("solve at 0.0917 rad: status %d, %u annulus evaluations\n", (int)st, (unsigned)r.evaluations);
            }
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
    double solves = 0.0, evals = 0.0;
    t0 = now_s();
    for (int k = 0; k < m; k++) {
        /* the flight-code pattern: thrust changes a little between calls */
        if (qp_hover_trim(&rot, &rf.op, 82.42f + (qp_real)(k % 7) * 0.3f, &ws, &r, NULL, &d) >= 0) sink += r.power_w;
        solves += r.trim_iterations;
        evals += r.evaluations;
    }
    t1 = now_s();
    printf("  hover trim, warm start:    %8.2f us per call (mean %.2f rotor solves, %.0f annulus evaluations)\n",
           (t1 - t0) / m * 1e6, solves / m, evals / m);
    bench_estimator();
    bench_forward(36, 40);
    bench_forward(24, 20);
    printf("  workspace sizes: qp_rotor %zu B, qp_hover_ws %zu B, qp_hover_result %zu B, stations %zu B\n",
           sizeof(qp_rotor), sizeof(qp_hover_ws), sizeof(qp_hover_result), sizeof(qp_hover_stations));
    return 0;
}
