/* Forward flight: continuity with hover, momentum checks, classical flapping, robustness. */
#include "qp_test.h"
#include "qp_forward.h"
#include "qp_tables.h"
#include "rotor_file.h"

#define PI 3.14159265358979323846
#define D2R (PI / 180.0)
#ifndef NAZ
#define NAZ 144
#endif

static rotor_file load(const char *path)
{
    static rotor_file rf;
    char err[200];
    int r = rotor_file_load(path, &rf, err, sizeof err);
    if (r) printf("%s\n", err);
    CHECK(r == 0);
    return rf;
}

static qp_forward_op op_from(const rotor_file *rf)
{
    qp_forward_op op;
    memset(&op, 0, sizeof op);
    op.rotor_speed_rpm = rf->op.rotor_speed_rpm;
    op.air = rf->op.air;
    op.tip_loss = rf->op.tip_loss;
    op.inflow = rf->inflow;
    op.n_azimuth = (uint8_t)rf->n_azimuth;
    op.collective_rad = (qp_real)(5 * D2R);
    return op;
}

/* mu = 0, uniform inflow: same power as the hover module at the same thrust (within 2 %). */
static void test_hover_continuity(void)
{
    rotor_file rf = load("host_sim/rotors/baseline_700.ini");
    qp_rotor rot;
    qp_hub hub;
    qp_diag d = {0};
    CHECK(qp_rotor_init(&rf.def, &rot, &d) == QP_OK);
    CHECK(qp_hub_init(&rf.hub, &rot, &hub, &d) == QP_OK);
    qp_hover_ws hws;
    CHECK(qp_hover_ws_reset(&hws) == QP_OK);
    qp_hover_result h;
    CHECK(qp_hover_trim(&rot, &rf.op, 82.42f, &hws, &h, NULL, &d) == QP_OK);
    qp_forward_op op = op_from(&rf);
    op.inflow = QP_INFLOW_UNIFORM;
    qp_forward_ws ws;
    CHECK(qp_forward_ws_reset(&ws) == QP_OK);
    qp_forward_result f;
    qp_status s = qp_forward_trim(&rot, &hub, &op, QP_TRIM_THRUST, 82.42f, 0.0f, &ws, &f, &d);
    CHECK(!QP_IS_ERROR(s) && !(s & QP_WARN_NOT_CONVERGED));
    printf("  mu 0: forward %.2f W at %.2f N, hover %.2f W\n", (double)f.power_w, (double)f.thrust_n, (double)h.power_w);
    CHECK_REL(f.thrust_n, 82.42, 0.001);
    CHECK_REL(f.power_w, h.power_w, 0.02);
}

/* Mangler-Squire: both types (and mixes) have disk-mean inflow CT / (2 V). */
static void test_mangler_squire_mean(void)
{
    const double ct = 0.008, v = 0.2;
    for (int k = 0; k < 3; k++) {
        double w1 = 0.5 * k, sum = 0;
        const int nr = 400, np = 72;
        for (int i = 0; i < nr; i++) {
            double r = (i + 0.5) / nr;
            for (int j = 0; j < np; j++) {
                qp_real l;
                CHECK(qp_mangler_squire_inflow((qp_real)ct, (qp_real)v, (qp_real)(2 * D2R), (qp_real)w1, (qp_real)r,
                                               (qp_real)(2 * PI * j / np), &l) == QP_OK);
                sum += l * r * (1.0 / nr) * (2 * PI / np);
            }
        }
        double mean = sum / PI;
        CHECK_REL(mean, ct / (2 * v), 0.01);
    }
    qp_real l;
    CHECK(qp_mangler_squire_inflow(0.008f, 0.0f, 0.0f, 0.5f, 0.5f, 0.0f, &l) == QP_ERR_RANGE);
    CHECK(qp_mangler_squire_inflow(NAN, 0.2f, 0.0f, 0.5f, 0.5f, 0.0f, &l) == QP_ERR_NONFINITE);
}

/* A test table: Cl = 2 pi sin(alpha), Cd tiny: linear lift near 0 and the reverse-flow lift that
 * the classical closed forms imply (U_T^2 theta - U_P U_T with U_T < 0). */
static float s_cl[QP_TABLE_N_ALPHA], s_cd[QP_TABLE_N_ALPHA], s_cm[QP_TABLE_N_ALPHA];
static const float s_lre[1] = {13.8155106f}, s_mach[1] = {0.0f};
static qp_airfoil_table s_tab;

static const qp_airfoil_table *sine_table(void)
{
    for (int k = 0; k < QP_TABLE_N_ALPHA; k++) {
        double a = k < QP_TABLE_N_OUT ? -180.0 + 5.0 * k
                   : k < QP_TABLE_N_OUT + QP_TABLE_N_IN ? -25.0 + 0.5 * (k - QP_TABLE_N_OUT)
                                                        : 25.0 + 5.0 * (k - QP_TABLE_N_OUT - QP_TABLE_N_IN + 1);
        s_cl[k] = (float)(2 * PI * sin(a * D2R));
        s_cd[k] = 1e-5f;
        s_cm[k] = 0.0f;
    }
    s_tab = qp_table_naca0012;
    s_tab.name = "sine";
    s_tab.n_re = 1;
    s_tab.log_re = s_lre;
    s_tab.mach = s_mach;
    s_tab.cl = s_cl;
    s_tab.cd = s_cd;
    s_tab.cm = s_cm;
    return &s_tab;
}

/* Rigid articulated blade, no hinge offset, uniform inflow, no losses: flapping against the
 * closed forms (Leishman, psi = 0 aft): beta0 = gamma/8 [theta0 (1 + mu^2) - 4/3 lambda],
 * beta1c = (-8/3 mu theta0 + 2 mu lambda) / (1 - mu^2/2), beta1s = -4/3 mu beta0 / (1 + mu^2/2). */
static void test_classical_flapping(void)
{
    qp_rotor_def def;
    memset(&def, 0, sizeof def);
    def.n_blades = 4;
    def.radius_m = 1.0f;
    def.root_cutout_m = 0.0f;
    def.chord_m.n = 1;
    def.chord_m.v[0] = 0.06f;
    def.twist_deg.n = 1;
    def.n_segments = 1;
    def.segment_end_r[0] = 1.0f;
    def.airfoil[0] = sine_table();
    def.n_stations = 60;
    qp_rotor rot;
    qp_diag d = {0};
    CHECK(qp_rotor_init(&def, &rot, &d) == QP_OK);
    qp_hub_def hd;
    memset(&hd, 0, sizeof hd);
    hd.kind = QP_HUB_ARTICULATED;
    const double gamma = 8.0, ib = 1.225 * 2 * PI * 0.06 / gamma;
    hd.mass_m0_kg_m = (qp_real)(3 * ib); /* uniform blade from the hub: I_b = m R^3 / 3 */
    hd.no_lag = true; /* rigid flapping blade: the closed forms have no lag */
    qp_hub hub;
    CHECK(qp_hub_init(&hd, &rot, &hub, &d) == QP_OK);
    CHECK_REL(hub.lock_number_ref, gamma, 1e-3);
    qp_forward_op op;
    memset(&op, 0, sizeof op);
    op.rotor_speed_rpm = (qp_real)(60.0 / (2 * PI) * 100.0); /* Omega R = 100 m/s */
    CHECK(qp_atmosphere_isa(0, 0, &op.air, &d) == QP_OK);
    op.tip_loss = false;
    op.inflow = QP_INFLOW_UNIFORM;
    op.n_azimuth = NAZ;
    op.collective_rad = (qp_real)(4 * D2R);
    op.shaft_angle_rad = (qp_real)(2 * D2R);
    qp_forward_ws ws;
    CHECK(qp_forward_ws_reset(&ws) == QP_OK);
    double worst = 0;
    for (int k = 1; k <= 3; k++) {
        double mu = 0.1 * k;
        op.speed_m_s = (qp_real)(mu * 100.0 / cos(2 * D2R));
        qp_forward_result r;
        qp_status s = qp_forward_solve(&rot, &hub, &op, &ws, &r, &d);
        CHECK(!QP_IS_ERROR(s) && !(s & QP_WARN_NOT_CONVERGED));
        double th = 4 * D2R, lam = r.lambda, m = r.mu;
        double b0 = gamma / 8 * (th * (1 + m * m) - 4.0 / 3.0 * lam);
        double b1c = (-8.0 / 3.0 * m * th + 2 * m * lam) / (1 - m * m / 2);
        double b1s = -4.0 / 3.0 * m * b0 / (1 + m * m / 2);
        printf("  mu %.2f: beta0 %.4f (%.4f) beta1c %.4f (%.4f) beta1s %.4f (%.4f) deg\n", m, r.coning_rad / D2R, b0 / D2R,
               r.beta_1c_rad / D2R, b1c / D2R, r.beta_1s_rad / D2R, b1s / D2R);
        CHECK_REL(r.coning_rad, b0, 0.02);
        CHECK_REL(r.beta_1c_rad, b1c, 0.02);
        /* The closed form drops second-harmonic flapping and reverse-flow terms, which grow with
         * mu: measured 0.7 % at mu 0.1, 2.0 % at 0.2, 3.8 % at 0.3 (and 0.2/1.4/3.2 % at 2 deg
         * collective, so not an angle effect). Tolerance 2 % to mu 0.2, 4 % at 0.3. */
        CHECK_REL(r.beta_1s_rad, b1s, k < 3 ? 0.021 : 0.04);
        worst = fmax(worst, fabs(r.beta_1c_rad / b1c - 1));
    }
    (void)worst;
}

/* Glauert's mean inflow tends to CT / (2 mu) at high speed. */
static void test_glauert_high_speed(void)
{
    rotor_file rf = load("host_sim/rotors/ch47_model.ini");
    qp_rotor rot;
    qp_hub hub;
    qp_diag d = {0};
    CHECK(qp_rotor_init(&rf.def, &rot, &d) == QP_OK);
    CHECK(qp_hub_init(&rf.hub, &rot, &hub, &d) == QP_OK);
    qp_forward_op op = op_from(&rf);
    op.inflow = QP_INFLOW_GLAUERT;
    op.speed_m_s = 40.0f;
    qp_forward_ws ws;
    CHECK(qp_forward_ws_reset(&ws) == QP_OK);
    qp_forward_result r;
    qp_status s = qp_forward_solve(&rot, &hub, &op, &ws, &r, &d);
    CHECK(!QP_IS_ERROR(s));
    double v = sqrt(r.mu * r.mu + r.lambda * r.lambda);
    CHECK_REL(r.lambda0, r.ct / (2 * v), 1e-3); /* momentum satisfied */
    CHECK_REL(r.lambda0, r.ct / (2 * r.mu), 0.01); /* high-speed limit */
}

/* Reference design finding (CH-47C model, CT/sigma 0.08): lateral flapping with uniform inflow is
 * much smaller than with Drees or Pitt-Peters at mu 0.08. */
static void test_ch47_lateral_flapping(void)
{
    rotor_file rf = load("host_sim/rotors/ch47_model.ini");
    qp_rotor rot;
    qp_hub hub;
    qp_diag d = {0};
    CHECK(qp_rotor_init(&rf.def, &rot, &d) == QP_OK);
    CHECK(qp_hub_init(&rf.hub, &rot, &hub, &d) == QP_OK);
    double vt = 1574 * PI / 30 * 0.83, thrust = 0.08 * 0.0892 * rf.op.air.density_kg_m3 * PI * 0.83 * 0.83 * vt * vt;
    double b1s[3];
    qp_inflow_model m[3] = {QP_INFLOW_UNIFORM, QP_INFLOW_DREES, QP_INFLOW_PITT_PETERS};
    for (int i = 0; i < 3; i++) {
        qp_forward_op op = op_from(&rf);
        op.inflow = m[i];
        op.speed_m_s = (qp_real)(0.08 * vt);
        qp_forward_ws ws;
        CHECK(qp_forward_ws_reset(&ws) == QP_OK);
        qp_forward_result r;
        qp_status s = qp_forward_trim(&rot, &hub, &op, QP_TRIM_THRUST, (qp_real)thrust, 0.0f, &ws, &r, &d);
        CHECK(!QP_IS_ERROR(s) && !(s & QP_WARN_NOT_CONVERGED));
        b1s[i] = fabs(r.beta_1s_rad / D2R);
    }
    printf("  CH-47 mu 0.08: |beta_1s| uniform %.3f, Drees %.3f, Pitt-Peters %.3f deg\n", b1s[0], b1s[1], b1s[2]);
    CHECK(b1s[1] > 3 * b1s[0] && b1s[2] > 3 * b1s[0]);
}

/* Zero lag damping is solved (Newton shooting finds the periodic orbit directly). */
static void test_zero_lag_damping(void)
{
    rotor_file rf = load("host_sim/rotors/ch47_model.ini");
    rf.hub.lag_damper_nms_rad = 0.0f;
    qp_rotor rot;
    qp_hub hub;
    qp_diag d = {0};
    CHECK(qp_rotor_init(&rf.def, &rot, &d) == QP_OK);
    CHECK(qp_hub_init(&rf.hub, &rot, &hub, &d) == QP_OK);
    qp_forward_op op = op_from(&rf);
    op.speed_m_s = 20.0f;
    op.collective_rad = (qp_real)(8 * D2R);
    qp_forward_ws ws;
    CHECK(qp_forward_ws_reset(&ws) == QP_OK);
    qp_forward_result r;
    qp_status s = qp_forward_solve(&rot, &hub, &op, &ws, &r, &d);
    CHECK(!QP_IS_ERROR(s) && !(s & QP_WARN_NOT_CONVERGED));
    CHECK(isfinite(r.lag_mean_rad) && fabs(r.lag_mean_rad) < 0.5);
}

static void test_forward_robustness(void)
{
    rotor_file rf = load("host_sim/rotors/baseline_700.ini");
    qp_rotor rot;
    qp_hub hub;
    qp_diag d = {0};
    CHECK(qp_rotor_init(&rf.def, &rot, &d) == QP_OK);
    CHECK(qp_hub_init(&rf.hub, &rot, &hub, &d) == QP_OK);
    const float bad[5] = {NAN, INFINITY, -1.0f, 1e30f, 0.0f};
    int failures = 0;
    for (int f = 0; f < 6; f++)
        for (int k = 0; k < 5; k++) {
            qp_forward_op op = op_from(&rf);
            op.speed_m_s = 10.0f;
            switch (f) {
            case 0: op.speed_m_s = bad[k]; break;
            case 1: op.rotor_speed_rpm = bad[k]; break;
            case 2: op.collective_rad = bad[k]; break;
            case 3: op.shaft_angle_rad = bad[k]; break;
            case 4: op.air.density_kg_m3 = bad[k]; break;
            default: op.n_azimuth = (uint8_t)(k * 7); break;
            }
            qp_forward_ws ws;
            CHECK(qp_forward_ws_reset(&ws) == QP_OK);
            qp_forward_result r;
            d.field = NULL;
            qp_status s = qp_forward_solve(&rot, &hub, &op, &ws, &r, &d);
            if (QP_IS_ERROR(s) && d.field == NULL) {
                failures++;
                printf("  field %d value %d: error %d without a field name\n", f, k, s);
            }
            if (!QP_IS_ERROR(s) && !(isfinite(r.power_w) && isfinite(r.ct) && isfinite(r.beta_1c_rad))) {
                failures++;
                printf("  field %d value %d: non-finite result\n", f, k);
            }
        }
    CHECK(failures == 0);
    qp_hub_def hd = rf.hub;
    hd.mass_m0_kg_m = NAN;
    qp_hub h2;
    CHECK(qp_hub_init(&hd, &rot, &h2, &d) == QP_ERR_NONFINITE && d.field != NULL);
    qp_forward_op op = op_from(&rf);
    qp_forward_ws ws;
    qp_forward_result r;
    CHECK(qp_forward_ws_reset(&ws) == QP_OK);
    CHECK(qp_forward_trim(&rot, &hub, &op, QP_TRIM_THRUST, -5.0f, 0.0f, &ws, &r, &d) == QP_ERR_RANGE);
}

int main(void)
{
    QT_RUN(test_hover_continuity);
    QT_RUN(test_mangler_squire_mean);
    QT_RUN(test_classical_flapping);
    QT_RUN(test_glauert_high_speed);
    QT_RUN(test_ch47_lateral_flapping);
    QT_RUN(test_zero_lag_damping);
    QT_RUN(test_forward_robustness);
    return qt_done();
}
