/* The estimator step cut into slices (qp_est_step_slice): over the whole reference mission and
 * through the work budget's limit cases, every output of every step is bit-identical to the
 * unsliced qp_est_step's, at 1, 7 and 64 evaluations per slice; no slice does more fresh
 * evaluations than its limit, and together they do exactly the step's (nothing re-evaluated). */
#include "qp_test.h"
#include "qp_estimator.h"
#include "fixture_vehicle.h"

extern const qp_perf_map qp_map_responder_700;

#define LOG "tests/golden/reference_log.csv"
#define MAX_ROWS 6000

static fx_vehicle fx;
static qp_est_inputs rows[MAX_ROWS];
static uint32_t rows_ms[MAX_ROWS];
static int n_rows;
static qp_est_out ref_out[MAX_ROWS];
static qp_status ref_st[MAX_ROWS];

/* A field of the log: empty is no reading, "nan" a corrupt one. */
static qp_sample sample(const char *f, size_t len, uint32_t t)
{
    qp_sample s = {0, t, false};
    if (len == 0) return s;
    s.valid = true;
    s.value = (qp_real)strtod(f, NULL); /* "nan" reads as NaN */
    return s;
}

/* The reference mission's sensor log (tests/golden, the estimator tests' golden mission). */
static int load_log(void)
{
    FILE *f = fopen(LOG, "r");
    if (!f) return -1;
    char line[512];
    if (!fgets(line, sizeof line, f)) {
        fclose(f);
        return -1;
    }
    n_rows = 0;
    while (n_rows < MAX_ROWS && fgets(line, sizeof line, f)) {
        const char *fld[13];
        size_t len[13];
        char *p = line;
        int k = 0;
        while (k < 13) {
            fld[k] = p;
            len[k] = strcspn(p, ",\r\n");
            k++;
            if (p[len[k - 1]] != ',') break;
            p += len[k - 1] + 1;
        }
        if (k != 13) continue;
        uint32_t t = (uint32_t)strtoul(fld[0], NULL, 10);
        qp_est_inputs *in = &rows[n_rows];
        qp_sample *dst[9] = {&in->static_pressure_pa, &in->oat_k, &in->rotor_rpm, &in->airspeed_m_s,
                             &in->groundspeed_m_s, &in->climb_m_s, &in->battery_v, &in->battery_a, &in->consumed_ah};
        for (int i = 0; i < 9; i++) *dst[i] = sample(fld[i + 1], len[i + 1], t);
        rows_ms[n_rows++] = t;
    }
    fclose(f);
    return n_rows;
}

/* Every output field, bit for bit (reals by their representation: a NaN or -0 would count). */
static bool same_out(const qp_est_out *a, const qp_est_out *b)
{
    const qp_real *ra[] = {&a->density_kg_m3, &a->density_altitude_m, &a->speed_used_m_s, &a->rpm_used,
                           &a->power_pred_raw_w, &a->power_pred_corr_w, &a->power_meas_w, &a->correction,
                           &a->correction_hover, &a->correction_forward, &a->soc, &a->soc_sigma, &a->energy_j,
                           &a->endurance_now_s, &a->endurance_raw_s, &a->endurance_best_s,
                           &a->best_endurance_speed_m_s, &a->best_range_speed_m_s, &a->range_m};
    const qp_real *rb[] = {&b->density_kg_m3, &b->density_altitude_m, &b->speed_used_m_s, &b->rpm_used,
                           &b->power_pred_raw_w, &b->power_pred_corr_w, &b->power_meas_w, &b->correction,
                           &b->correction_hover, &b->correction_forward, &b->soc, &b->soc_sigma, &b->energy_j,
                           &b->endurance_now_s, &b->endurance_raw_s, &b->endurance_best_s,
                           &b->best_endurance_speed_m_s, &b->best_range_speed_m_s, &b->range_m};
    for (size_t i = 0; i < sizeof ra / sizeof ra[0]; i++)
        if (memcmp(ra[i], rb[i], sizeof(qp_real)) != 0) return false;
    return a->flags == b->flags && a->rejected_samples == b->rejected_samples && a->outliers == b->outliers &&
           a->regime == b->regime && a->hover_model == b->hover_model && a->hover_evaluations == b->hover_evaluations;
}

static void config(qp_est_config *cfg, qp_real mass_kg)
{
    CHECK(qp_est_config_defaults(cfg, &fx.v, &qp_map_responder_700, &fx.main_rotor, &fx.tail_rotor) == QP_OK);
    cfg->mass_kg = mass_kg;
}

/* What a sliced run saw: the most fresh evaluations of one slice, the most slices of one step,
 * steps whose slices' evaluations did not add up to the step's, steps that differ. */
typedef struct {
    uint32_t most_evals, most_slices, sum_wrong, differ, over;
} slice_stats;

/* One step in slices of max_evals: the fresh evaluations of each slice read from the resumable
 * state (what the slice left of its limit). */
static qp_status sliced_step(const qp_est_config *cfg, qp_est_state *st, const qp_est_inputs *in, uint32_t t,
                             uint32_t max_evals, qp_est_out *o, slice_stats *ss)
{
    bool done = false;
    uint32_t slices = 0, evals = 0;
    qp_status s = QP_OK;
    while (!done && slices < 100000) {
        bool hover = st->work.phase == QP_EST_PHASE_HOVER;
        s = qp_est_step_slice(cfg, st, in, t, max_evals, o, &done);
        if (QP_IS_ERROR(s)) return s;
        slices++;
        if (hover) {
            uint32_t e = max_evals - st->work.resume.left;
            evals += e;
            if (e > ss->most_evals) ss->most_evals = e;
            if (e > max_evals) ss->over++;
        }
    }
    if (slices > ss->most_slices) ss->most_slices = slices;
    if (evals != o->hover_evaluations) ss->sum_wrong++;
    return s;
}

static void run_reference(const qp_est_config *cfg)
{
    static qp_est_state st;
    qp_diag d = {0};
    CHECK(qp_est_init(cfg, &st, &d) == QP_OK);
    for (int i = 0; i < n_rows; i++) ref_st[i] = qp_est_step(cfg, &st, &rows[i], rows_ms[i], &ref_out[i]);
}

static slice_stats run_sliced(const qp_est_config *cfg, uint32_t max_evals)
{
    static qp_est_state st;
    qp_diag d = {0};
    slice_stats ss;
    memset(&ss, 0, sizeof ss);
    CHECK(qp_est_init(cfg, &st, &d) == QP_OK);
    for (int i = 0; i < n_rows; i++) {
        qp_est_out o;
        qp_status s = sliced_step(cfg, &st, &rows[i], rows_ms[i], max_evals, &o, &ss);
        if (s != ref_st[i] || !same_out(&o, &ref_out[i])) {
            if (ss.differ < 3) printf("  %u evaluations per slice: step %d differs\n", (unsigned)max_evals, i);
            ss.differ++;
        }
    }
    return ss;
}

static void test_reference_mission_identical(void)
{
    if (load_log() < 1000) {
        CHECK(n_rows >= 1000);
        return;
    }
    qp_est_config cfg;
    config(&cfg, fx.v.mass_kg);
    run_reference(&cfg);
    uint32_t hover_steps = 0, worst = 0;
    for (int i = 0; i < n_rows; i++) {
        hover_steps += ref_out[i].hover_model;
        if (ref_out[i].hover_evaluations > worst) worst = ref_out[i].hover_evaluations;
    }
    printf("  reference mission: %d steps, %u by the hover branch, worst step %u evaluations\n", n_rows,
           (unsigned)hover_steps, (unsigned)worst);
    CHECK(hover_steps > 100); /* the mission exercises the sliced branch */
    static const uint32_t sizes[3] = {1, 7, 64};
    for (int k = 0; k < 3; k++) {
        slice_stats ss = run_sliced(&cfg, sizes[k]);
        printf("  %2u evaluations per slice: %u steps differ, most %u fresh evaluations in a slice, most %u slices "
               "in a step\n",
               (unsigned)sizes[k], (unsigned)ss.differ, (unsigned)ss.most_evals, (unsigned)ss.most_slices);
        CHECK(ss.differ == 0);
        CHECK(ss.over == 0);
        CHECK(ss.most_evals == sizes[k] || sizes[k] > worst); /* slices do use their limit */
        CHECK(ss.sum_wrong == 0); /* each evaluation done once: the replay re-evaluates nothing */
    }
}

/* The budget's limit cases sliced: a cold start, a jump in every input at once and a stalled
 * rotor (ten times the mass: the stall search and the budget stop), identical both ways. */
static void limit_inputs(qp_est_inputs *in, uint32_t t, bool jump)
{
    memset(in, 0, sizeof *in);
    qp_sample s = {0, t, true};
    s.value = jump ? QP_C(80000.0) : QP_C(101325.0);
    in->static_pressure_pa = s;
    s.value = jump ? QP_C(318.0) : QP_C(288.0);
    in->oat_k = s;
    s.value = jump ? QP_C(1850.0) : QP_C(1500.0);
    in->rotor_rpm = s;
    s.value = QP_C(0.0);
    in->airspeed_m_s = in->groundspeed_m_s = s;
    s.value = jump ? QP_C(-4.0) : QP_C(0.0);
    in->climb_m_s = s;
    s.value = QP_C(48.0);
    in->battery_v = s;
    s.value = QP_C(18.0);
    in->battery_a = s;
}

static void test_limits_identical(void)
{
    static const qp_real mass[2] = {QP_C(1.0), QP_C(10.0)};
    static const uint32_t sizes[4] = {0, 1, 7, 64};
    for (int m = 0; m < 2; m++) {
        qp_est_config cfg;
        config(&cfg, mass[m] * fx.v.mass_kg);
        cfg.input_tau_s = QP_C(0.0);
        static qp_est_state st[4];
        qp_diag d = {0};
        for (int k = 0; k < 4; k++) {
            CHECK(qp_est_init(&cfg, &st[k], &d) == QP_OK);
            CHECK(qp_hover_ws_reset(&st[k].main_ws) == QP_OK && qp_hover_ws_reset(&st[k].tail_ws) == QP_OK);
        }
        uint32_t differ = 0, flags = 0;
        slice_stats ss;
        memset(&ss, 0, sizeof ss);
        for (uint32_t i = 0; i < 12; i++) {
            qp_est_inputs in;
            limit_inputs(&in, 100 * i, i >= 6);
            qp_est_out o0, o;
            qp_status s0 = qp_est_step(&cfg, &st[0], &in, 100 * i, &o0);
            flags |= o0.flags;
            for (int k = 1; k < 4; k++) {
                qp_status s = sliced_step(&cfg, &st[k], &in, 100 * i, sizes[k], &o, &ss);
                differ += s != s0 || !same_out(&o, &o0);
            }
        }
        printf("  mass x %.0f: %u steps differ (flags seen 0x%x)\n", (double)mass[m], (unsigned)differ, (unsigned)flags);
        CHECK(differ == 0);
        CHECK(ss.over == 0 && ss.sum_wrong == 0);
        if (m == 1) CHECK(flags & QP_EST_BUDGET); /* the budget's stop is among the cases replayed */
    }
}

/* A sliced step left part-way is finished by qp_est_step before the new one (never dropped), and
 * the slice refuses what it cannot use. */
static void test_pending_and_errors(void)
{
    qp_est_config cfg;
    config(&cfg, fx.v.mass_kg);
    static qp_est_state a, b;
    qp_diag d = {0};
    CHECK(qp_est_init(&cfg, &a, &d) == QP_OK && qp_est_init(&cfg, &b, &d) == QP_OK);
    qp_est_inputs in0, in1;
    limit_inputs(&in0, 0, false);
    limit_inputs(&in1, 100, true);
    qp_est_out o, oa, ob;
    bool done = true;
    CHECK(qp_est_step_slice(&cfg, &a, &in0, 0, 3, &o, &done) == QP_OK && !done);
    CHECK(qp_est_step_slice(&cfg, &a, &in0, 0, 3, &o, &done) == QP_OK && !done); /* part-way in the hover trims */
    qp_status sa = qp_est_step(&cfg, &a, &in1, 100, &oa);
    qp_status sb = qp_est_step(&cfg, &b, &in0, 0, &ob);
    CHECK(!QP_IS_ERROR(sb));
    sb = qp_est_step(&cfg, &b, &in1, 100, &ob);
    CHECK(sa == sb && same_out(&oa, &ob));
    CHECK(qp_est_step_slice(&cfg, &a, &in0, 200, 3, &o, NULL) == QP_ERR_NULL);
    CHECK(qp_est_step_slice(NULL, &a, &in0, 200, 3, &o, &done) == QP_ERR_NULL);
    qp_est_state raw;
    memset(&raw, 0, sizeof raw);
    CHECK(qp_est_step_slice(&cfg, &raw, &in0, 200, 3, &o, &done) == QP_ERR_CONFIG);
}

int main(void)
{
    CHECK(fx_vehicle_build(&fx) == 0);
    QT_RUN(test_reference_mission_identical);
    QT_RUN(test_limits_identical);
    QT_RUN(test_pending_and_errors);
    return qt_done();
}
