/* qoptr map, simulate and replay: the performance map, a mission flown by the models with a
 * battery and noisy sensors, and the onboard estimator run over a sensor log. */
#include "cli.h"
#include "estimator_host.h"
#include "svg.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define G0 9.80665

/* ---- performance map --------------------------------------------------------------------- */
int perf_map_build(const vehicle_file *vf, double drag_scale, double eff_delta, qp_perf_map *m, bool progress)
{
    static vehicle_file w;
    w = *vf;
    w.v.flat_plate_m2 = (qp_real)(w.v.flat_plate_m2 * drag_scale);
    w.v.eff_motor = (qp_real)(w.v.eff_motor + eff_delta);
    /* 24 stations and 24 azimuth steps: the map's resolution (power within about 1 % of 40 x 36) */
    w.main.def.n_stations = 24;
    qp_rotor mr, tr;
    qp_hub hub;
    qp_diag d = {0};
    if (QP_IS_ERROR(qp_rotor_init(&w.main.def, &mr, &d)) || QP_IS_ERROR(qp_rotor_init(&w.tail, &tr, &d)) ||
        !w.main.has_hub || QP_IS_ERROR(qp_hub_init(&w.main.hub, &mr, &hub, &d)))
        return -1;
    memset(m, 0, sizeof *m);
    for (int i = 0; i < QP_MAP_NV; i++) m->speed_m_s[i] = (float)(2.5 * i);
    const double mf[QP_MAP_NM] = {0.75, 1.0, 1.25, 1.5};
    for (int i = 0; i < QP_MAP_NM; i++) m->mass_kg[i] = (float)(vf->v.mass_kg * mf[i]);
    const double rho[QP_MAP_ND] = {0.90, 1.06, 1.225};
    for (int i = 0; i < QP_MAP_ND; i++) m->density_kg_m3[i] = (float)rho[i];
    m->rpm[0] = (float)vf->v.rpm_min;
    m->rpm[1] = (float)vf->v.rpm_nominal;
    m->rpm[2] = (float)vf->v.rpm_max;
    for (int ir = 0; ir < QP_MAP_NR; ir++)
        for (int id = 0; id < QP_MAP_ND; id++)
            for (int im = 0; im < QP_MAP_NM; im++) {
                qp_forward_op op;
                memset(&op, 0, sizeof op);
                op.rotor_speed_rpm = m->rpm[ir];
                /* density given: temperature from ISA sea level, pressure from the gas law */
                if (QP_IS_ERROR(qp_atmosphere_custom((qp_real)rho[id], 1.789e-5f, 340.3f, &op.air, &d))) return -1;
                op.tip_loss = true;
                op.inflow = w.main.inflow;
                op.n_azimuth = 24;
                qp_hover_ws h1, h2;
                qp_forward_ws fw;
                if (qp_hover_ws_reset(&h1) || qp_hover_ws_reset(&h2) || qp_forward_ws_reset(&fw)) return -1;
                double last = NAN;
                for (int iv = 0; iv < QP_MAP_NV; iv++) {
                    qp_power p;
                    qp_status s = qp_vehicle_power(&w.v, &mr, &hub, &tr, &op, m->mass_kg[im], m->speed_m_s[iv], 0.0f,
                                                   &h1, &h2, &fw, &p, &d);
                    /* a failed trim, stall or an autorotative (non-physical here) state: not a map value */
                    bool bad = QP_IS_ERROR(s) || (s & (QP_WARN_STALL | QP_WARN_NOT_CONVERGED)) ||
                               !(p.shaft_w > 0.05 * w.v.mass_kg * G0);
                    double pw = bad ? last : p.electrical_w;
                    if (progress && bad)
                        fprintf(stderr, "map: no trim at %.0f rpm, rho %.3f, %.1f kg, %.1f m/s (status %d): previous speed's value used\n",
                                (double)m->rpm[ir], rho[id], (double)m->mass_kg[im], (double)m->speed_m_s[iv], s);
                    if (!isfinite(pw)) pw = 5.0 * w.v.mass_kg * G0 * 10; /* beyond the rotor: a large finite cost */
                    m->power_w[ir][id][im][iv] = (float)pw;
                    last = pw;
                }
                if (progress) fprintf(stderr, "map: rpm %d density %d mass %d\r", ir, id, im);
            }
    if (progress) fprintf(stderr, "\n");
    if (qp_perf_map_validate(m) != QP_OK) {
        if (progress) fprintf(stderr, "map: invalid map (non-finite or non-positive power)\n");
        return -1;
    }
    return 0;
}

/* A float literal that is valid C for any value ("0.0f", not "0f"). */
static void put_f(FILE *f, double v, int prec)
{
    char b[48];
    snprintf(b, sizeof b, "%.*g", prec, v);
    if (!strpbrk(b, ".eEn")) strcat(b, ".0");
    fprintf(f, "%sf", b);
}

int cmd_map(int argc, char **argv)
{
    bool used[256];
    if (argc > 256) return CLI_USAGE;
    cli_args a;
    cli_init(&a, argc, argv, used);
    const char *veh = cli_get(&a, "--vehicle"), *out = cli_get(&a, "--out"), *name = cli_get(&a, "--name");
    if (!cli_all_used(&a)) return CLI_USAGE;
    if (!veh || !out) {
        fprintf(stderr, "qoptr: map needs --vehicle FILE and --out FILE.c\n");
        return CLI_USAGE;
    }
    static vehicle_file vf;
    char err[400];
    if (vehicle_file_load(veh, &vf, err, sizeof err)) {
        fprintf(stderr, "qoptr: --vehicle: %s\n", err);
        return CLI_USAGE;
    }
    static qp_perf_map m;
    if (perf_map_build(&vf, 1.0, 0.0, &m, true)) {
        fprintf(stderr, "qoptr: map: the map could not be computed\n");
        return 1;
    }
    FILE *f = fopen(out, "w");
    if (!f) return 1;
    fprintf(f, "/* Generated by `qoptr map --vehicle %s --out %s`: do not edit.\n"
               " * Electrical power required (W) of the vehicle against airspeed, mass, density and rotor speed:\n"
               " * hover by BEMT (weight x download factor), forward flight by the forward-flight module trimmed\n"
               " * to weight and fuselage drag (24 azimuth steps), tail rotor as a hovering rotor, drivetrain\n"
               " * efficiencies and avionics load from the vehicle file. */\n#include \"qp_estimator.h\"\n\n",
            veh, out);
    fprintf(f, "const qp_perf_map qp_map_%s = {\n", name ? name : "vehicle");
    fprintf(f, "    .speed_m_s = {");
    for (int i = 0; i < QP_MAP_NV; i++) fprintf(f, "%s", i ? ", " : ""), put_f(f, m.speed_m_s[i], 9);
    fprintf(f, "},\n    .mass_kg = {");
    for (int i = 0; i < QP_MAP_NM; i++) fprintf(f, "%s", i ? ", " : ""), put_f(f, m.mass_kg[i], 9);
    fprintf(f, "},\n    .density_kg_m3 = {");
    for (int i = 0; i < QP_MAP_ND; i++) fprintf(f, "%s", i ? ", " : ""), put_f(f, m.density_kg_m3[i], 9);
    fprintf(f, "},\n    .rpm = {");
    for (int i = 0; i < QP_MAP_NR; i++) fprintf(f, "%s", i ? ", " : ""), put_f(f, m.rpm[i], 9);
    fprintf(f, "},\n    .power_w = {\n");
    for (int ir = 0; ir < QP_MAP_NR; ir++) {
        fprintf(f, "        {\n");
        for (int id = 0; id < QP_MAP_ND; id++) {
            fprintf(f, "            {\n");
            for (int im = 0; im < QP_MAP_NM; im++) {
                fprintf(f, "                {");
                for (int iv = 0; iv < QP_MAP_NV; iv++) fprintf(f, "%s", iv ? ", " : ""), put_f(f, m.power_w[ir][id][im][iv], 7);
                fprintf(f, "},\n");
            }
            fprintf(f, "            },\n");
        }
        fprintf(f, "        },\n");
    }
    fprintf(f, "    },\n};\n");
    return fclose(f) ? 1 : 0;
}

/* ---- mission simulation ------------------------------------------------------------------- */
typedef struct {
    char type[16];
    double duration_s, speed, climb;
} segment;

static int load_mission(const char *path, segment *seg, int max, int *n, char *err, size_t errlen)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, errlen, "%s: cannot open", path);
        return -1;
    }
    char line[256];
    int ln = 0;
    *n = 0;
    while (fgets(line, sizeof line, f)) {
        ln++;
        char *h = strchr(line, '#');
        if (h) *h = '\0';
        segment s = {"", 0, 0, 0};
        int k = sscanf(line, "%15s %lf %lf %lf", s.type, &s.duration_s, &s.speed, &s.climb);
        if (k <= 0) continue;
        if (k < 2 || *n >= max || !(s.duration_s > 0 && s.duration_s < 1e5) || s.speed < 0 || s.speed > 40 ||
            fabs(s.climb) > 10 ||
            (strcmp(s.type, "hover") && strcmp(s.type, "climb") && strcmp(s.type, "cruise") && strcmp(s.type, "descent"))) {
            snprintf(err, errlen, "%s:%d: expected 'hover|climb|cruise|descent duration_s [speed_mps [climb_mps]]'", path, ln);
            fclose(f);
            return -1;
        }
        seg[(*n)++] = s;
    }
    fclose(f);
    if (*n == 0) {
        snprintf(err, errlen, "%s: no segments", path);
        return -1;
    }
    return 0;
}

static unsigned long long rng_state;
static double rnd_normal(void)
{
    /* fixed-seed LCG + Box-Muller: the same log on every machine */
    double u[2];
    for (int i = 0; i < 2; i++) {
        rng_state = rng_state * 6364136223846793005ULL + 1442695040888963407ULL;
        u[i] = ((double)(rng_state >> 11) + 0.5) / 9007199254740992.0;
    }
    return sqrt(-2 * log(u[0])) * cos(2 * 3.14159265358979323846 * u[1]);
}

int cmd_simulate(int argc, char **argv)
{
    bool used[256];
    if (argc > 256) return CLI_USAGE;
    cli_args a;
    cli_init(&a, argc, argv, used);
    const char *veh = cli_get(&a, "--vehicle"), *mis = cli_get(&a, "--mission"), *out = cli_get(&a, "--out");
    double seed = 1;
    if (!cli_number(&a, "--seed", &seed, false)) return CLI_USAGE;
    if (!cli_all_used(&a)) return CLI_USAGE;
    if (!veh || !mis || !out) {
        fprintf(stderr, "qoptr: simulate needs --vehicle FILE --mission FILE --out LOG.csv\n");
        return CLI_USAGE;
    }
    static vehicle_file vf;
    char err[400];
    if (vehicle_file_load(veh, &vf, err, sizeof err)) {
        fprintf(stderr, "qoptr: --vehicle: %s\n", err);
        return CLI_USAGE;
    }
    segment seg[64];
    int ns;
    if (load_mission(mis, seg, 64, &ns, err, sizeof err)) {
        fprintf(stderr, "qoptr: --mission: %s\n", err);
        return CLI_USAGE;
    }
    qp_rotor mr, tr;
    qp_hub hub;
    qp_diag d = {0};
    if (QP_IS_ERROR(qp_rotor_init(&vf.main.def, &mr, &d)) || QP_IS_ERROR(qp_rotor_init(&vf.tail, &tr, &d)) ||
        !vf.main.has_hub || QP_IS_ERROR(qp_hub_init(&vf.main.hub, &mr, &hub, &d)))
        return CLI_USAGE;
    FILE *f = fopen(out, "w");
    if (!f) {
        fprintf(stderr, "qoptr: --out: cannot write '%s'\n", out);
        return 1;
    }
    rng_state = (unsigned long long)seed;
    fprintf(f, "%s\n", LOG_HEADER);
    const qp_vehicle_def *v = &vf.v;
    double soc = 1.0, alt = 0.0, t = 0.0, consumed = 0.0, cap_c = v->capacity_ah * 3600.0;
    qp_hover_ws h1, h2;
    qp_forward_ws fw;
    if (qp_hover_ws_reset(&h1) || qp_hover_ws_reset(&h2) || qp_forward_ws_reset(&fw)) return 1;
    for (int k = 0; k < ns; k++) {
        qp_forward_op op;
        memset(&op, 0, sizeof op);
        op.rotor_speed_rpm = v->rpm_nominal;
        if (QP_IS_ERROR(qp_atmosphere_isa((qp_real)alt, 0.0f, &op.air, &d))) return 1;
        op.tip_loss = true;
        op.inflow = vf.main.inflow;
        op.n_azimuth = 24;
        qp_power p;
        qp_status s = qp_vehicle_power(v, &mr, &hub, &tr, &op, v->mass_kg, (qp_real)seg[k].speed, (qp_real)seg[k].climb,
                                       &h1, &h2, &fw, &p, &d);
        if (QP_IS_ERROR(s)) {
            fprintf(stderr, "qoptr: simulate: segment %d: %s\n", k + 1, qp_status_str(s));
            return 1;
        }
        /* the truth: the models themselves (hover climb and descent by BEMT, which flags the
         * vortex-ring region; forward climb as the potential-energy rate) */
        double ptrue = p.electrical_w;
        fprintf(stderr, "simulate: segment %d/%d %-7s %.0f s, %.1f m/s, %.1f m/s climb: %.1f W\n", k + 1, ns, seg[k].type,
                seg[k].duration_s, seg[k].speed, seg[k].climb, ptrue);
        int steps = (int)(seg[k].duration_s * 10 + 0.5);
        for (int i = 0; i < steps; i++) {
            qp_real voc_r;
            if (qp_battery_ocv(v, (qp_real)soc, &voc_r) < 0) return 1;
            double voc = voc_r, disc = voc * voc - 4 * ptrue * v->r_internal_ohm;
            double vl = disc > 0 ? 0.5 * (voc + sqrt(disc)) : 0.5 * voc, cur = ptrue / vl;
            qp_real e_true;
            if (qp_battery_usable_energy(v, (qp_real)soc, (qp_real)ptrue, &e_true) != QP_OK) return 1;
            qp_air air;
            if (QP_IS_ERROR(qp_atmosphere_isa((qp_real)alt, 0.0f, &air, &d))) return 1;
            fprintf(f, "%.0f,%.1f,%.2f,%.1f,%.2f,%.2f,%.2f,%.3f,%.3f,%.5f,%.2f,%.6f,%.1f\n", t * 1000,
                    air.pressure_pa + 5 * rnd_normal(), air.temperature_k + 0.2 * rnd_normal(),
                    v->rpm_nominal + 3 * rnd_normal(), seg[k].speed + 0.3 * rnd_normal() * (seg[k].speed > 0),
                    seg[k].speed + 0.2 * rnd_normal() * (seg[k].speed > 0), seg[k].climb + 0.1 * rnd_normal(),
                    vl + 0.05 * rnd_normal(), cur + 0.3 * rnd_normal(), consumed, ptrue, soc, (double)e_true / ptrue);
            soc -= cur * 0.1 / cap_c;
            consumed += cur * 0.1 / 3600.0;
            alt += seg[k].climb * 0.1;
            t += 0.1;
            if (soc <= v->reserve_frac) break;
        }
    }
    return fclose(f) ? 1 : 0;
}

/* ---- replay --------------------------------------------------------------------------------- */
static void parse_field(const char *s, uint32_t t, qp_sample *out)
{
    out->t_ms = t;
    if (!s || !*s) {
        out->valid = false;
        out->value = 0;
        return;
    }
    out->valid = true;
    out->value = (qp_real)strtod(s, NULL); /* "nan" gives NaN: the estimator must reject it */
}

int replay_log(const char *log, const qp_est_config *cfg, FILE *out, est_trace *trace)
{
    FILE *f = fopen(log, "r");
    if (!f) return -1;
    char line[1024];
    if (!fgets(line, sizeof line, f)) {
        fclose(f);
        return -1;
    }
    qp_est_state st;
    qp_diag d = {0};
    if (qp_est_init(cfg, &st, &d) != QP_OK) {
        fclose(f);
        return -2;
    }
    if (out)
        fprintf(out, "time_s,power_meas_w,power_pred_raw_w,power_pred_corr_w,correction,soc,true_soc,endurance_corr_s,"
                     "endurance_raw_s,true_endurance_s,best_endurance_speed_mps,endurance_best_s,flags\n");
    int n = 0;
    while (fgets(line, sizeof line, f)) {
        char *fld[16] = {0};
        int k = 0;
        char *p = line;
        line[strcspn(line, "\r\n")] = '\0';
        while (k < 16) {
            fld[k++] = p;
            char *c = strchr(p, ',');
            if (!c) break;
            *c = '\0';
            p = c + 1;
        }
        if (k < 13) continue;
        if (!strcmp(fld[0], "reset")) { /* a reset mid-flight: the state is lost */
            if (qp_est_init(cfg, &st, &d) != QP_OK) break;
            continue;
        }
        uint32_t t = (uint32_t)strtoul(fld[0], NULL, 10);
        qp_est_inputs in;
        parse_field(fld[1], t, &in.static_pressure_pa);
        parse_field(fld[2], t, &in.oat_k);
        parse_field(fld[3], t, &in.rotor_rpm);
        parse_field(fld[4], t, &in.airspeed_m_s);
        parse_field(fld[5], t, &in.groundspeed_m_s);
        parse_field(fld[6], t, &in.climb_m_s);
        parse_field(fld[7], t, &in.battery_v);
        parse_field(fld[8], t, &in.battery_a);
        parse_field(fld[9], t, &in.consumed_ah);
        qp_est_out o;
        if (QP_IS_ERROR(qp_est_step(cfg, &st, &in, t, &o))) break;
        double tsoc = strtod(fld[11], NULL), tend = strtod(fld[12], NULL);
        if (out)
            fprintf(out, "%.1f,%.2f,%.2f,%.2f,%.5f,%.5f,%.5f,%.1f,%.1f,%.1f,%.1f,%.1f,%u\n", t / 1000.0, (double)o.power_meas_w,
                    (double)o.power_pred_raw_w, (double)o.power_pred_corr_w, (double)o.correction, (double)o.soc, tsoc,
                    (double)o.endurance_now_s, (double)o.endurance_raw_s, tend, (double)o.best_endurance_speed_m_s,
                    (double)o.endurance_best_s, o.flags);
        if (trace && n < EST_TRACE_MAX) {
            trace->t[n] = t / 1000.0;
            trace->corr[n] = o.endurance_now_s;
            trace->raw[n] = o.endurance_raw_s;
            trace->truth[n] = tend;
            trace->flags[n] = o.flags;
            trace->all_finite &= isfinite(o.endurance_now_s) && isfinite(o.power_pred_corr_w) && isfinite(o.soc) &&
                                 isfinite(o.range_m) && isfinite(o.endurance_best_s);
            trace->n = n + 1;
        }
        n++;
    }
    fclose(f);
    return n > 0 ? 0 : -1;
}

void est_default_config(qp_est_config *c, const qp_vehicle_def *v, const qp_perf_map *m, const qp_rotor *mr,
                        const qp_rotor *tr)
{
    memset(c, 0, sizeof *c);
    c->vehicle = v;
    c->map = m;
    c->main_rotor = mr;
    c->tail_rotor = tr;
    c->hover_speed_m_s = 1.0f;
    c->mass_kg = v->mass_kg;
    c->timeout_ms = 500;
    c->frozen_ms = 2000;
    c->correction_tau_s = 10.0f;
    c->correction_min = 0.5f;
    c->correction_max = 2.0f;
    c->outlier_ratio = 0.35f;
    c->soc_voltage_tau_s = 200.0f;
    c->input_tau_s = 0.5f;
}

int cmd_replay(int argc, char **argv)
{
    bool used[256];
    if (argc > 256) return CLI_USAGE;
    cli_args a;
    cli_init(&a, argc, argv, used);
    const char *veh = cli_get(&a, "--vehicle"), *log = cli_get(&a, "--log"), *out = cli_get(&a, "--out");
    const char *plot = cli_get(&a, "--plot");
    double ds = 1.0, de = 0.0;
    if (!cli_number(&a, "--model-drag-scale", &ds, false) || !cli_number(&a, "--model-eff-delta", &de, false)) return CLI_USAGE;
    if (!cli_all_used(&a)) return CLI_USAGE;
    if (!veh || !log || !out) {
        fprintf(stderr, "qoptr: replay needs --vehicle FILE --log LOG.csv --out EST.csv\n");
        return CLI_USAGE;
    }
    static vehicle_file vf;
    char err[400];
    if (vehicle_file_load(veh, &vf, err, sizeof err)) {
        fprintf(stderr, "qoptr: --vehicle: %s\n", err);
        return CLI_USAGE;
    }
    static qp_perf_map m;
    const qp_perf_map *map = &m;
    if (ds == 1.0 && de == 0.0 && !strcmp(vf.name, "responder_700")) {
        map = &qp_map_responder_700; /* the compiled-in map, as on board */
    } else if (perf_map_build(&vf, ds, de, &m, true)) {
        fprintf(stderr, "qoptr: replay: map failed\n");
        return 1;
    }
    /* the estimator's vehicle is the (possibly deliberately wrong) model */
    static qp_vehicle_def mv;
    mv = vf.v;
    mv.flat_plate_m2 = (qp_real)(mv.flat_plate_m2 * ds);
    mv.eff_motor = (qp_real)(mv.eff_motor + de);
    static qp_rotor mr, trr;
    qp_diag dg = {0};
    if (QP_IS_ERROR(qp_rotor_init(&vf.main.def, &mr, &dg)) || QP_IS_ERROR(qp_rotor_init(&vf.tail, &trr, &dg))) return 1;
    qp_est_config cfg;
    est_default_config(&cfg, &mv, map, &mr, &trr);
    FILE *o = fopen(out, "w");
    if (!o) return 1;
    static est_trace tr;
    memset(&tr, 0, sizeof tr);
    tr.all_finite = true;
    int r = replay_log(log, &cfg, o, &tr);
    if (fclose(o) || r) {
        fprintf(stderr, "qoptr: replay: cannot read '%s'\n", log);
        return 1;
    }
    if (plot) {
        static double a1[EST_TRACE_MAX], b1[EST_TRACE_MAX], c1[EST_TRACE_MAX];
        for (int i = 0; i < tr.n; i++) {
            a1[i] = tr.corr[i] / 60;
            b1[i] = tr.raw[i] / 60;
            c1[i] = tr.truth[i] / 60;
        }
        svg_panel p[1];
        memset(p, 0, sizeof p);
        p[0].title = "Remaining endurance";
        p[0].xlabel = "time (s)";
        p[0].ylabel = "min";
        svg_series s0 = {tr.t, c1, tr.n, "true", 0, 0, 0}, s1 = {tr.t, a1, tr.n, "predicted, corrected", 0, 0, 0},
                   s2 = {tr.t, b1, tr.n, "predicted, uncorrected", 1, 0, 0};
        p[0].s[0] = s0;
        p[0].s[1] = s1;
        p[0].s[2] = s2;
        p[0].n_series = 3;
        if (svg_write(plot, "Onboard estimator replay", p, 1, 1)) return 1;
    }
    return 0;
}
