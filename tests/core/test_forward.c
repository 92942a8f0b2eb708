/* Forward flight: continuity with hover, momentum checks, classical flapping, robustness. */
#include "qp_test.h"
#include "qp_forward.h"
#include "qp_tables.h"
#include "fixtures.h"

#define PI 3.14159265358979323846
#define D2R (PI / 180.0)
#ifndef NAZ
#define NAZ 144
#endif

/* A fixture: the rotor of a rotor file (tests/core/fixtures.h). */
static fx_rotor fixture(void (*make)(fx_rotor *))
{
    fx_rotor f;
    make(&f);
    return f;
}

/* The rotor and hub of a fixture (both must validate). */
static void init_rotor(const fx_rotor *rf, qp_rotor *rot, qp_hub *hub)
{
    qp_diag d = {0};
    CHECK(qp_rotor_init(&rf->def, rot, &d) == QP_OK);
    CHECK(qp_hub_init(&rf->hub, rot, hub, &d) == QP_OK);
}

static qp_forward_op op_from(const fx_rotor *rf)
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

/* mu = 0, uniform inflow: same power as the hover module at the same thrust (within 0.2 %, the
 * figure docs/forward-flight.md claims; measured 0.19 %). */
static void test_hover_continuity(void)
{
    fx_rotor rf = fixture(fx_baseline_700);
    qp_rotor rot;
    qp_hub hub;
    qp_diag d = {0};
    init_rotor(&rf, &rot, &hub);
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
    CHECK_REL(f.power_w, h.power_w, 0.002);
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

/* Mangler-Squire series written out to n = nmax (the coefficients, double precision):
 * lambda_i / (2 CT / V) for the mix w1 type I + (1 - w1) type III. */
static double ms_series(double r, double psi, double X, double w1, int nmax)
{
    double nu = sqrt(fmax(1 - r * r, 0)), q = (1 - nu) / (1 + nu), s1 = sqrt(fmax(1 - nu * nu, 0));
    double t1 = 0.75 * nu / 2 + (3 * PI / 16) * s1 * X * cos(psi); /* c0/2 + (-1)^1 c1 cos psi */
    double t3 = 15.0 / 8 * nu * (1 - nu * nu) / 2 + (15 * PI / 256) * (5 - 9 * nu * nu) * s1 * X * cos(psi) -
                (45 * PI / 256) * pow(1 - nu * nu, 1.5) * pow(X, 3) * cos(3 * psi);
    for (int n = 2; n <= nmax; n += 2) {
        double sg = ((n - 2) / 2) % 2 ? -1 : 1, qn = pow(q, n / 2.0) * pow(X, n), cn = cos(n * psi);
        t1 += sg * 0.75 * ((n + nu) / (n * n - 1.0)) * qn * cn;
        t3 += sg * 15.0 / 8 * (((n + nu) / (n * n - 1.0)) * ((9 * nu * nu + n * n - 6) / (n * n - 9.0)) + 3 * nu / (n * n - 9.0)) *
              qn * cn;
    }
    return w1 * t1 + (1 - w1) * t3;
}

/* Harmonics kept (even n <= 14): against 400 harmonics the truncation error stays below 1 % of
 * the mean inflow CT/(2V) out to r = 0.95 (largest for type III with the disk edgewise). */
static void test_mangler_squire_harmonics(void)
{
    const double ct = 0.008, v = 0.2;
    double worst = 0;
    bool all_ok = true;
    for (int t = 0; t < 2; t++) {
        for (int ia = 0; ia < 3; ia++) {
            double aoa = (ia == 0 ? 0.0 : ia == 1 ? 2.0 : 10.0) * D2R, sa = sin(aoa), X = sqrt((1 - sa) / (1 + sa));
            for (int i = 1; i <= 95; i++) {
                double r = i / 100.0;
                for (int j = 0; j < 180; j++) {
                    double psi = 2 * PI * j / 180;
                    qp_real l;
                    all_ok = all_ok && qp_mangler_squire_inflow((qp_real)ct, (qp_real)v, (qp_real)aoa, (qp_real)t, (qp_real)r,
                                                                (qp_real)psi, &l) == QP_OK;
                    double ref = 2 * ct / v * ms_series(r, psi, X, t, 400);
                    worst = fmax(worst, fabs(l - ref) / (ct / (2 * v)));
                }
            }
        }
    }
    printf("  Mangler-Squire, even harmonics to n = 14: largest error %.2f %% of the mean inflow (r <= 0.95)\n", 100 * worst);
    CHECK(all_ok);
    CHECK(worst < 0.01);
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

/* The closed forms' rotor: 4 rectangular untwisted blades of 0.06 m chord from the hub (R = 1 m),
 * the sine table, 60 stations; a centrally hinged rigid flapping blade (no lag) whose uniform
 * mass gives Lock number gamma at sea level (I_b = m R^3 / 3). */
static void classical_rotor(double gamma, qp_rotor *rot, qp_hub *hub)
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
    qp_diag d = {0};
    CHECK(qp_rotor_init(&def, rot, &d) == QP_OK);
    qp_hub_def hd;
    memset(&hd, 0, sizeof hd);
    hd.kind = QP_HUB_ARTICULATED;
    hd.mass_m0_kg_m = (qp_real)(3 * 1.225 * 2 * PI * 0.06 / gamma);
    hd.no_lag = true; /* rigid flapping blade: the closed forms have no lag */
    CHECK(qp_hub_init(&hd, rot, hub, &d) == QP_OK);
}

/* The operating point of the classical rotor's tests: Omega R = 100 m/s, sea level, uniform
 * inflow, n azimuth steps, the collective in degrees. */
static qp_forward_op classical_op(uint8_t n_azimuth, double collective_deg)
{
    qp_forward_op op;
    memset(&op, 0, sizeof op);
    op.rotor_speed_rpm = (qp_real)(60.0 / (2 * PI) * 100.0);
    qp_diag d = {0};
    CHECK(qp_atmosphere_isa(0, 0, &op.air, &d) == QP_OK);
    op.inflow = QP_INFLOW_UNIFORM;
    op.n_azimuth = n_azimuth;
    op.collective_rad = (qp_real)(collective_deg * D2R);
    return op;
}

/* The classical linear flap equation of a centrally hinged blade in uniform inflow (the closed
 * forms' own model, Lock number g, collective th, inflow lam, advance ratio mu),
 *   beta'' + g/2 (1/4 + mu s/3) beta' + [1 + g/2 mu c (1/3 + mu s/2)] beta
 *     = g/2 [th (1/4 + 2 mu s/3 + mu^2 s^2/2) - lam (1/3 + mu s/2)],  s = sin psi, c = cos psi,
 * integrated to its periodic state by RK4 (3600 steps per revolution, 30 revolutions) and
 * Fourier-analysed: its exact first harmonics, without the closed forms' harmonic truncation. */
static void classical_flap_exact(double g, double th, double lam, double mu, double *b0, double *b1c, double *b1s)
{
    const int n = 3600;
    const double h = 2 * PI / n;
    double y[2] = {g / 8 * th, 0}, psi = 0, a0 = 0, ac = 0, as = 0;
    for (int rev = 0; rev < 30; rev++) {
        a0 = ac = as = 0;
        for (int i = 0; i < n; i++, psi += h) {
            a0 += y[0];
            ac += y[0] * cos(psi);
            as += y[0] * sin(psi);
            double k[4][2], yt[2];
            for (int stage = 0; stage < 4; stage++) {
                double dp = stage == 0 ? 0 : stage == 3 ? h : h / 2;
                for (int j = 0; j < 2; j++) yt[j] = y[j] + (stage == 0 ? 0 : dp * k[stage - 1][j]);
                double sp = sin(psi + dp), cp = cos(psi + dp);
                double rhs = g / 2 * (th * (0.25 + 2 * mu * sp / 3 + mu * mu * sp * sp / 2) - lam * (1.0 / 3 + mu * sp / 2));
                k[stage][0] = yt[1];
                k[stage][1] = rhs - g / 2 * (0.25 + mu * sp / 3) * yt[1] - (1 + g / 2 * mu * cp * (1.0 / 3 + mu * sp / 2)) * yt[0];
            }
            for (int j = 0; j < 2; j++) y[j] += h / 6 * (k[0][j] + 2 * k[1][j] + 2 * k[2][j] + k[3][j]);
        }
    }
    *b0 = a0 / n;
    *b1c = 2 * ac / n;
    *b1s = 2 * as / n;
}

/* The same linear flap equation solved by harmonic balance with H harmonics (Galerkin on
 * 1, cos n psi, sin n psi, n <= H; the equation is linear, so one dense solve). H = 1 is the
 * closed forms' derivation; large H converges to the exact periodic solution. */
static void classical_flap_balance(double g, double th, double lam, double mu, int H, double *b0, double *b1c, double *b1s)
{
    enum { HMAX = 8, M = 2 * HMAX + 1, NQ = 720 };
    double A[M][M + 1];
    int m = 2 * H + 1;
    memset(A, 0, sizeof A);
    for (int q = 0; q < NQ; q++) {
        double p = 2 * PI * q / NQ, sp = sin(p), cp = cos(p);
        double damp = g / 2 * (0.25 + mu * sp / 3), stiff = 1 + g / 2 * mu * cp * (1.0 / 3 + mu * sp / 2);
        double f = g / 2 * (th * (0.25 + 2 * mu * sp / 3 + mu * mu * sp * sp / 2) - lam * (1.0 / 3 + mu * sp / 2));
        double phi[M], dphi[M], ddphi[M];
        phi[0] = 1, dphi[0] = 0, ddphi[0] = 0;
        for (int n = 1; n <= H; n++) {
            double cn = cos(n * p), sn = sin(n * p);
            phi[2 * n - 1] = cn, dphi[2 * n - 1] = -n * sn, ddphi[2 * n - 1] = -n * n * cn;
            phi[2 * n] = sn, dphi[2 * n] = n * cn, ddphi[2 * n] = -n * n * sn;
        }
        for (int i = 0; i < m; i++) {
            for (int j = 0; j < m; j++) A[i][j] += phi[i] * (ddphi[j] + damp * dphi[j] + stiff * phi[j]);
            A[i][m] += phi[i] * f;
        }
    }
    for (int c = 0; c < m; c++) { /* Gauss-Jordan with partial pivoting */
        int pr = c;
        for (int r = c + 1; r < m; r++)
            if (fabs(A[r][c]) > fabs(A[pr][c])) pr = r;
        for (int k = 0; k <= m; k++) {
            double t = A[c][k];
            A[c][k] = A[pr][k];
            A[pr][k] = t;
        }
        for (int r = 0; r < m; r++) {
            if (r == c) continue;
            double fct = A[r][c] / A[c][c];
            for (int k = c; k <= m; k++) A[r][k] -= fct * A[c][k];
        }
    }
    *b0 = A[0][m] / A[0][0];
    *b1c = A[1][m] / A[1][1];
    *b1s = A[2][m] / A[2][2];
}

/* Rigid articulated blade, no hinge offset, uniform inflow, no losses: flapping against the
 * closed forms (Leishman, psi = 0 aft): beta0 = gamma/8 [theta0 (1 + mu^2) - 4/3 lambda],
 * beta1c = (-8/3 mu theta0 + 2 mu lambda) / (1 - mu^2/2), beta1s = -4/3 mu beta0 / (1 + mu^2/2). */
static void test_classical_flapping(void)
{
    qp_rotor rot;
    qp_hub hub;
    qp_diag d = {0};
    const double gamma = 8.0;
    classical_rotor(gamma, &rot, &hub);
    CHECK_REL(hub.lock_number_ref, gamma, 1e-3);
    qp_forward_op op = classical_op(NAZ, 4);
    op.tip_loss = false;
    op.shaft_angle_rad = (qp_real)(2 * D2R);
    qp_forward_ws ws;
    CHECK(qp_forward_ws_reset(&ws) == QP_OK);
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
        CHECK_REL(r.coning_rad, b0, 0.01);
        CHECK_REL(r.beta_1c_rad, b1c, 0.01);
        /* The closed form truncates the harmonic balance at the first harmonic: against the exact
         * periodic solution of its own linear equation its beta_1s is 0.4 / 1.5 / 3.2 % low at
         * mu 0.1 / 0.2 / 0.3. Against the closed form: the documented 0.7 / 2.0 / 3.8 %
         * (docs/forward-flight.md; measured 0.68 / 1.95 / 3.78 %); against the exact linear
         * solution: 1 % at every mu (what remains is the solver's exact trigonometry and
         * hinge-frame terms, and the AB2 step). */
        static const double b1s_tol[3] = {0.007, 0.020, 0.038};
        CHECK_REL(r.beta_1s_rad, b1s, b1s_tol[k - 1]);
        double e0, e1c, e1s;
        classical_flap_exact(gamma, th, lam, m, &e0, &e1c, &e1s);
        printf("         exact linear solution: beta0 %.4f beta1c %.4f beta1s %.4f deg (closed-form beta1s off by %.1f %%)\n",
               e0 / D2R, e1c / D2R, e1s / D2R, 100 * (b1s / e1s - 1));
        CHECK_REL(r.coning_rad, e0, 0.01);
        CHECK_REL(r.beta_1c_rad, e1c, 0.01);
        CHECK_REL(r.beta_1s_rad, e1s, 0.01);
        /* where the closed forms' beta_1s error comes from: they are exactly the one-harmonic
         * balance of this equation, and the balance with 8 harmonics is the exact solution (printed:
         * those are properties of the test's references, not of the project's code); the solver
         * is checked against the 8-harmonic balance, an independent solution of the same equation */
        double h0, h1c, h1s, g0, g1c, g1s;
        classical_flap_balance(gamma, th, lam, m, 1, &h0, &h1c, &h1s);
        classical_flap_balance(gamma, th, lam, m, 8, &g0, &g1c, &g1s);
        printf("         harmonic balance: 1 harmonic beta1s %.4f deg (closed form %+.1e rel.), 8 harmonics %.4f deg\n",
               h1s / D2R, b1s / h1s - 1, g1s / D2R);
        CHECK_REL(r.coning_rad, g0, 0.01);
        CHECK_REL(r.beta_1c_rad, g1c, 0.01);
        CHECK_REL(r.beta_1s_rad, g1s, 0.01);
        (void)h0;
        (void)h1c;
    }
}

/* The kinematics as documented (docs/forward-flight.md): mu_x = V cos(alpha_s) / (Omega R),
 * mu_z = V sin(alpha_s) / (Omega R), the total inflow lambda = mu_z + lambda_0, at shaft angles
 * that make cos(alpha_s) matter (relative 1e-5). */
static void test_advance_ratio(void)
{
    qp_rotor rot;
    qp_hub hub;
    qp_diag d = {0};
    classical_rotor(8.0, &rot, &hub);
    qp_forward_op op = classical_op(72, 6);
    op.speed_m_s = 20.0f;
    qp_forward_ws ws;
    CHECK(qp_forward_ws_reset(&ws) == QP_OK);
    const double shaft_deg[3] = {-12, 4, 15};
    for (int k = 0; k < 3; k++) {
        op.shaft_angle_rad = (qp_real)(shaft_deg[k] * D2R);
        qp_forward_result r;
        qp_status s = qp_forward_solve(&rot, &hub, &op, &ws, &r, &d);
        CHECK(!QP_IS_ERROR(s));
        double a = (double)op.shaft_angle_rad;
        CHECK_REL(r.mu, 20.0 * cos(a) / 100.0, 1e-5);
        CHECK_REL(r.lambda, 20.0 * sin(a) / 100.0 + r.lambda0, 1e-5);
    }
}

/* Profile power with a constant Cd = 0.01 at mu = 0 on the closed forms' rotor (no tip loss,
 * uniform inflow: U_P = lambda, U_T = r at every station and azimuth): CPo = sum sigma/2 U^2 Cd
 * cos(phi) r dr with U^2 = r^2 + lambda^2, cos(phi) = r / U, within 1e-4 (the same quadrature);
 * the form without cos(phi) is 0.26 % away here, 26 times the tolerance. */
static void test_profile_power(void)
{
    qp_rotor rot;
    qp_hub hub;
    qp_diag d = {0};
    classical_rotor(8.0, &rot, &hub);
    for (int k = 0; k < QP_TABLE_N_ALPHA; k++) s_cd[k] = 0.01f; /* after sine_table() has filled it */
    qp_forward_op op = classical_op(72, 8);
    qp_forward_ws ws;
    CHECK(qp_forward_ws_reset(&ws) == QP_OK);
    qp_forward_result r;
    qp_status s = qp_forward_solve(&rot, &hub, &op, &ws, &r, &d);
    CHECK(!QP_IS_ERROR(s) && !(s & QP_WARN_NOT_CONVERGED));
    double lam = r.lambda, cpo = 0, cpo_nocos = 0;
    for (unsigned i = 0; i < rot.n; i++) {
        double x = rot.r[i], u = sqrt(x * x + lam * lam);
        cpo += 0.5 * rot.sigma[i] * u * u * 0.01 * (x / u) * x * rot.dr[i];
        cpo_nocos += 0.5 * rot.sigma[i] * u * u * 0.01 * x * rot.dr[i];
    }
    double pref = (double)op.air.density_kg_m3 * PI * 100.0 * 100.0 * 100.0; /* rho A V_T^3, R = 1 m */
    printf("  profile power %.3f W (with cos(phi) %.3f W, without %.3f W), lambda %.4f\n", (double)r.power_profile_w,
           cpo * pref, cpo_nocos * pref, lam);
    CHECK_REL(r.power_profile_w, cpo * pref, 1e-4);
    CHECK(fabs(cpo_nocos / cpo - 1) > 1e-3);
    for (int k = 0; k < QP_TABLE_N_ALPHA; k++) s_cd[k] = 1e-5f;
}

/* Flap frequency and inertia of an articulated blade with hinge offset e and uniform mass m per
 * unit length (Leishman 4.x): I_b = m R^3 (1 - e)^3 / 3 and nu^2 = 1 + 3 e / (2 (1 - e)); with a
 * linear mass m0 + m1 r the same integrals in closed form (relative 1e-5). */
static void test_flap_frequency(void)
{
    qp_rotor rot;
    qp_hub hub;
    qp_diag d = {0};
    classical_rotor(8.0, &rot, &hub);
    const double es[3] = {0.0, 0.04, 0.1}, m0 = 0.5, m1 = 0.3, R = 1.0;
    for (int k = 0; k < 3; k++) {
        double e = es[k];
        qp_hub_def hd = hub.def;
        hd.flap_hinge_r = (qp_real)e;
        hd.lag_hinge_r = (qp_real)e;
        hd.mass_m0_kg_m = (qp_real)m0;
        hd.mass_m1_kg_m = 0;
        qp_hub h;
        CHECK(qp_hub_init(&hd, &rot, &h, &d) == QP_OK);
        CHECK_REL(h.i_b_kg_m2, m0 * R * R * R * pow(1 - e, 3) / 3, 1e-5);
        CHECK_REL(h.nu_b2, 1 + 1.5 * e / (1 - e), 1e-5);
        hd.mass_m1_kg_m = (qp_real)m1;
        CHECK(qp_hub_init(&hd, &rot, &h, &d) == QP_OK);
        /* int_e^1 (m0 + m1 r)(r - e)^k dr, k = 1, 2 */
        double x = 1 - e, s1 = m0 * x * x / 2 + m1 * (x * x * x / 3 + e * x * x / 2);
        double s2 = m0 * x * x * x / 3 + m1 * (x * x * x * x / 4 + e * x * x * x / 3);
        CHECK_REL(h.i_b_kg_m2, s2, 1e-5);
        CHECK_REL(h.nu_b2, 1 + e * s1 / s2, 1e-5);
    }
}

/* Hub moments against the flap equation: a centrally hinged blade with a flap spring K moves as
 * I (beta'' + nu^2 beta) = M_aero with nu^2 = 1 + K / (I Omega^2), so the first harmonics of the
 * aerodynamic flap moment are K beta_1c and K beta_1s, whatever the aerodynamics: the hub moments
 * of N blades are CMy rho A V_T^2 R = N/2 K beta_1c (more lift aft) and CMx rho A V_T^2 R = N/2 K
 * beta_1s (more lift on the advancing side), within 1 % of the larger moment, here with a stiff
 * spring (nu^2 = 1.6). Measured 0.9 % at most with 144 azimuth steps. What does not fit the 1 %:
 * without a spring the hub moments should vanish but come out at 0.1 to 0.3 N m here (about 2 %
 * of the moments with a spring of 0.3 I Omega^2), and that residual changes with the number
 * of azimuth steps but does not shrink steadily as it grows (see docs/testing.md). */
static void test_hub_moments_spring(void)
{
    qp_rotor rot;
    qp_hub hub;
    qp_diag d = {0};
    classical_rotor(8.0, &rot, &hub);
    const double omega = 100.0, K = 0.6 * hub.i_b_kg_m2 * omega * omega;
    qp_hub_def hd = hub.def;
    hd.flap_spring_nm_rad = (qp_real)K;
    CHECK(qp_hub_init(&hd, &rot, &hub, &d) == QP_OK);
    qp_forward_op op;
    memset(&op, 0, sizeof op);
    op.rotor_speed_rpm = (qp_real)(60.0 / (2 * PI) * omega); /* Omega R = 100 m/s */
    CHECK(qp_atmosphere_isa(0, 0, &op.air, &d) == QP_OK);
    op.inflow = QP_INFLOW_UNIFORM;
    op.n_azimuth = NAZ;
    op.collective_rad = (qp_real)(6 * D2R);
    op.cyclic_1c_rad = (qp_real)(1 * D2R);
    op.cyclic_1s_rad = (qp_real)(-2 * D2R);
    op.shaft_angle_rad = (qp_real)(3 * D2R);
    qp_forward_ws ws;
    CHECK(qp_forward_ws_reset(&ws) == QP_OK);
    for (int k = 1; k <= 3; k++) {
        op.speed_m_s = (qp_real)(10.0 * k);
        qp_forward_result r;
        qp_status s = qp_forward_solve(&rot, &hub, &op, &ws, &r, &d);
        CHECK(!QP_IS_ERROR(s) && !(s & QP_WARN_NOT_CONVERGED));
        double qmr = (double)op.air.density_kg_m3 * PI * 100.0 * 100.0; /* rho A V_T^2 R, R = 1 m */
        double my = r.cmy * qmr, mx = r.cmx * qmr, ey = 2 * K * r.beta_1c_rad, ex = 2 * K * r.beta_1s_rad;
        printf("  flap spring, mu %.2f: hub moments pitch %.3f (N/2 K beta1c %.3f), roll %.3f (N/2 K beta1s %.3f) N m\n",
               (double)r.mu, my, ey, mx, ex);
        CHECK_NEAR(my, ey, 0.01 * fmax(fabs(ey), fabs(ex)));
        CHECK_NEAR(mx, ex, 0.01 * fmax(fabs(ey), fabs(ex)));
    }
}

/* Blade root pitching moment with a constant section Cm: the mean over azimuth is
 * q c^2 R Cm int (r^2 + mu^2/2) dr (U_P^2 adds lambda^2 and flapping terms, below 1 %), and the
 * extremes sit on the advancing and retreating sides: q c^2 R Cm int (r +- mu)^2 dr. */
static void test_pitch_moment(void)
{
    qp_rotor rot;
    qp_hub hub;
    qp_diag d = {0};
    classical_rotor(8.0, &rot, &hub);
    for (int k = 0; k < QP_TABLE_N_ALPHA; k++) s_cm[k] = -0.02f; /* after sine_table() has filled it */
    qp_forward_op op = classical_op(72, 4);
    qp_forward_ws ws;
    CHECK(qp_forward_ws_reset(&ws) == QP_OK);
    for (int k = 0; k <= 2; k++) {
        double mu = 0.15 * k;
        op.speed_m_s = (qp_real)(mu * 100.0);
        qp_forward_result r;
        qp_status s = qp_forward_solve(&rot, &hub, &op, &ws, &r, &d);
        CHECK(!QP_IS_ERROR(s) && !(s & QP_WARN_NOT_CONVERGED));
        double qc2 = 0.5 * (double)op.air.density_kg_m3 * 100.0 * 100.0 * 0.06 * 0.06 * -0.02;
        double mean = qc2 * (1.0 / 3 + mu * mu / 2), adv = qc2 * (1.0 / 3 + mu + mu * mu), ret = qc2 * (1.0 / 3 - mu + mu * mu);
        printf("  mu %.2f: pitching moment mean %.5f (%.5f), min %.5f (%.5f), max %.5f (%.5f) N m\n", mu,
               (double)r.pitch_moment_mean_nm, mean, (double)r.pitch_moment_min_nm, adv, (double)r.pitch_moment_max_nm, ret);
        CHECK_REL(r.pitch_moment_mean_nm, mean, 0.01);
        CHECK_REL(r.pitch_moment_min_nm, adv, 0.01);
        CHECK_REL(r.pitch_moment_max_nm, ret, 0.01);
        CHECK_REL(ws.pitch_moment_hist_nm[op.n_azimuth / 4], adv, 0.01); /* psi = 90 deg: advancing */
    }
    for (int k = 0; k < QP_TABLE_N_ALPHA; k++) s_cm[k] = 0.0f;
}

/* Glauert's mean inflow tends to CT / (2 mu) at high speed. */
static void test_glauert_high_speed(void)
{
    fx_rotor rf = fixture(fx_ch47_model);
    qp_rotor rot;
    qp_hub hub;
    qp_diag d = {0};
    init_rotor(&rf, &rot, &hub);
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
    fx_rotor rf = fixture(fx_ch47_model);
    qp_rotor rot;
    qp_hub hub;
    qp_diag d = {0};
    init_rotor(&rf, &rot, &hub);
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
    fx_rotor rf = fixture(fx_ch47_model);
    rf.hub.lag_damper_nms_rad = 0.0f;
    qp_rotor rot;
    qp_hub hub;
    qp_diag d = {0};
    init_rotor(&rf, &rot, &hub);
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

/* Propulsive trim of the 700 rotor (teetering soft in-plane) at 12 m/s from a poor start on the
 * stalled side (12 deg collective): converges at every azimuth resolution to nearly the same power
 * (the stall guard steps the collective down where Newton would climb the stalled branch), and a
 * retrim at a nearby speed reuses the kept Jacobians: fewer solves, the same answer as cold. */
static void test_trim_robust_and_warm(void)
{
    fx_rotor rf = fixture(fx_baseline_700);
    qp_rotor rot;
    qp_hub hub;
    qp_diag d = {0};
    init_rotor(&rf, &rot, &hub);
    double drag = 0.5 * rf.op.air.density_kg_m3 * 144.0 * 0.04, w = 82.42;
    qp_real t = (qp_real)sqrt(w * w + drag * drag), a = (qp_real)atan2(drag, w);
    const int naz[] = {24, 32, 36, 40, 48};
    double p_lo = 1e9, p_hi = 0;
    for (size_t k = 0; k < sizeof naz / sizeof naz[0]; k++) {
        qp_forward_op op = op_from(&rf);
        op.n_azimuth = (uint8_t)naz[k];
        op.speed_m_s = 12.0f;
        op.collective_rad = (qp_real)(12 * D2R);
        qp_forward_ws ws;
        CHECK(qp_forward_ws_reset(&ws) == QP_OK);
        qp_forward_result r;
        qp_status s = qp_forward_trim(&rot, &hub, &op, QP_TRIM_THRUST, t, a, &ws, &r, &d);
        CHECK(!QP_IS_ERROR(s) && !(s & QP_WARN_NOT_CONVERGED));
        CHECK_REL(r.thrust_n, t, 1e-3);
        p_lo = fmin(p_lo, r.power_w);
        p_hi = fmax(p_hi, r.power_w);
    }
    printf("  700 rotor at 12 m/s from 12 deg: %.1f .. %.1f W over 24..48 azimuth steps\n", p_lo, p_hi);
    CHECK(p_hi / p_lo - 1 < 0.02);
    qp_forward_op op = op_from(&rf);
    op.speed_m_s = 12.0f;
    qp_forward_ws ws, cold;
    qp_forward_result r, c;
    CHECK(qp_forward_ws_reset(&ws) == QP_OK);
    CHECK(!QP_IS_ERROR(qp_forward_trim(&rot, &hub, &op, QP_TRIM_THRUST, t, a, &ws, &r, &d)));
    unsigned cold_solves = r.trim_solves;
    op.speed_m_s = 12.5f;
    qp_forward_op oc = op;
    CHECK(!QP_IS_ERROR(qp_forward_trim(&rot, &hub, &op, QP_TRIM_THRUST, t, a, &ws, &r, &d)));
    CHECK(qp_forward_ws_reset(&cold) == QP_OK);
    CHECK(!QP_IS_ERROR(qp_forward_trim(&rot, &hub, &oc, QP_TRIM_THRUST, t, a, &cold, &c, &d)));
    printf("  retrim at 12.5 m/s: %u solves, %u revolutions (cold: %u solves, %u revolutions; first trim %u solves)\n",
           (unsigned)r.trim_solves, (unsigned)r.trim_revolutions, (unsigned)c.trim_solves, (unsigned)c.trim_revolutions,
           cold_solves);
    CHECK(r.trim_revolutions < c.trim_revolutions);
    CHECK_REL(r.power_w, c.power_w, 2e-3);
    CHECK_NEAR(op.collective_rad, oc.collective_rad, 1e-3); /* rad */
}

static void test_forward_robustness(void)
{
    fx_rotor rf = fixture(fx_baseline_700);
    qp_rotor rot;
    qp_hub hub;
    qp_diag d = {0};
    init_rotor(&rf, &rot, &hub);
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

/* The coupled trim's answer is a trim: re-solving at its controls from a cold workspace gives
 * the target thrust and the asked flapping (thrust and wind-tunnel trims, articulated and
 * teetering hubs). The bench case (CH-47, 36 x 40, 20 m/s) takes one coupled solve. */
static void test_trim_consistent(void)
{
    struct {
        void (*file)(fx_rotor *);
        const char *name;
        qp_trim_mode mode;
        double speed, thrust, alpha;
        int n_psi;
    } cases[] = {
        {fx_ch47_model, "ch47_model.ini", QP_TRIM_THRUST, 20.0, 354.0, 0.03, 36},
        {fx_ch47_model, "ch47_model.ini", QP_TRIM_WINDTUNNEL, 20.0, 354.0, 0.0, 36},
        {fx_baseline_700, "baseline_700.ini", QP_TRIM_THRUST, 12.0, 82.5, 0.05, 24},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        fx_rotor rf = fixture(cases[k].file);
        qp_rotor rot;
        qp_hub hub;
        qp_diag d;
        init_rotor(&rf, &rot, &hub);
        qp_forward_op op = op_from(&rf);
        op.n_azimuth = (uint8_t)cases[k].n_psi;
        op.speed_m_s = (qp_real)cases[k].speed;
        op.collective_rad = (qp_real)(8 * D2R);
        qp_forward_ws ws, cold;
        qp_forward_result r, c;
        CHECK(qp_forward_ws_reset(&ws) == QP_OK && qp_forward_ws_reset(&cold) == QP_OK);
        qp_status s = qp_forward_trim(&rot, &hub, &op, cases[k].mode, (qp_real)cases[k].thrust, (qp_real)cases[k].alpha,
                                      &ws, &r, &d);
        CHECK(!QP_IS_ERROR(s) && !(s & QP_WARN_NOT_CONVERGED));
        CHECK(qp_forward_solve(&rot, &hub, &op, &cold, &c, &d) >= 0);
        printf("  %s %s: %u solves, %u revolutions; re-solved thrust %.3f N, power %.2f (trim %.2f) W\n",
               cases[k].name, cases[k].mode == QP_TRIM_THRUST ? "thrust" : "wind tunnel", (unsigned)r.trim_solves,
               (unsigned)r.trim_revolutions, (double)c.thrust_n, (double)c.power_w, (double)r.power_w);
        CHECK_REL(c.thrust_n, cases[k].thrust, 1e-3);
        CHECK_REL(c.power_w, r.power_w, 1e-3);
        if (cases[k].mode == QP_TRIM_THRUST) {
            CHECK_NEAR(op.shaft_angle_rad + c.beta_1c_rad, cases[k].alpha, 5e-4);
        } else {
            CHECK_NEAR(c.beta_1c_rad, 0.0, 5e-4);
            CHECK_NEAR(c.beta_1s_rad, 0.0, 5e-4);
        }
        if (k == 0) {
            CHECK(r.trim_solves == 1);
            CHECK(r.trim_revolutions <= 20); /* 15 measured (float and double) */
        }
    }
}

/* Beyond stall (2000 N on the 700 rotor, whose hover maximum is about 350 N) the forward trim
 * returns the first thrust maximum with QP_WARN_STALL, as the hover trim does: finite, positive
 * power, and half a degree less collective gives less thrust; half a degree more gives less
 * thrust or leaves the blade model (negative power or a mean lag beyond 30 deg). */
/* Beyond stall the outcome must not hang on the last bit of a hub parameter: the rotor file's
 * reader computes lag_hinge_r in float (1 ulp from the fixture's), and a trim that took one
 * Newton step past stall onto a post-stall branch once returned -4,667 W at 103 deg mean lag,
 * not converged, no stall bit. Over neighbouring hubs (-1..+2 ulp), speeds and thrusts past the
 * maximum, every trim ends at the maximum-thrust state with the stall warning (and no
 * not-converged bit: the trim found that state, it did not run out of iterations), at
 * non-negative power, its mean lag within the model's 30 deg. */
static void test_stall_perturbed_hubs(void)
{
    int bad = 0, n = 0;
    for (int ulp = -1; ulp <= 2; ulp++)
        for (int k = 0; k < 3; k++)
            for (int j = 0; j < 3; j++) {
                fx_rotor rf = fixture(fx_baseline_700);
                for (int u = 0; u < (ulp < 0 ? -ulp : ulp); u++)
#ifdef QP_REAL_DOUBLE
                    rf.hub.lag_hinge_r = nextafter(rf.hub.lag_hinge_r, ulp > 0 ? 1.0 : 0.0);
#else
                    rf.hub.lag_hinge_r = nextafterf(rf.hub.lag_hinge_r, ulp > 0 ? 1.0f : 0.0f);
#endif
                qp_rotor rot;
                qp_hub hub;
                qp_diag d = {0};
                init_rotor(&rf, &rot, &hub);
                qp_forward_op op = op_from(&rf);
                op.speed_m_s = k == 0 ? 4.0f : k == 1 ? 12.0f : 20.0f;
                const qp_real thrust_n = (qp_real)(600 * (j + 1));
                qp_forward_ws ws;
                CHECK(qp_forward_ws_reset(&ws) == QP_OK);
                qp_forward_result r;
                qp_status s = qp_forward_trim(&rot, &hub, &op, QP_TRIM_THRUST, thrust_n, 0.0f, &ws, &r, &d);
                bool ok = s > 0 && (s & QP_WARN_STALL) && !(s & QP_WARN_NOT_CONVERGED) && isfinite(r.power_w) && r.power_w >= 0 &&
                          fabs(r.lag_mean_rad) <= 30 * D2R && r.thrust_n < thrust_n;
                if (!ok)
                    printf("  %+d ulp, %.0f m/s, %.0f N: status %d, %.1f N, %.1f W, mean lag %.1f deg\n", ulp,
                           (double)op.speed_m_s, (double)thrust_n, (int)s, (double)r.thrust_n, (double)r.power_w,
                           r.lag_mean_rad / D2R);
                bad += !ok;
                n++;
            }
    printf("  %d of %d trims beyond stall outside the rule\n", bad, n);
    CHECK(bad == 0);
}

static void test_stall_beyond_maximum(void)
{
    fx_rotor rf = fixture(fx_baseline_700);
    qp_rotor rot;
    qp_hub hub;
    qp_diag d = {0};
    init_rotor(&rf, &rot, &hub);
    const double speeds[] = {0.0, 12.0};
    for (int k = 0; k < 2; k++) {
        qp_forward_op op = op_from(&rf);
        op.speed_m_s = (qp_real)speeds[k];
        qp_forward_ws ws;
        CHECK(qp_forward_ws_reset(&ws) == QP_OK);
        qp_forward_result r;
        qp_status s = qp_forward_trim(&rot, &hub, &op, QP_TRIM_THRUST, 2000.0f, 0.0f, &ws, &r, &d);
        printf("  %.0f m/s, 2000 N asked: status %d, %.2f N, %.1f W at %.3f deg collective, mean lag %.1f deg (%u solves)\n",
               speeds[k], (int)s, (double)r.thrust_n, (double)r.power_w, op.collective_rad / D2R, r.lag_mean_rad / D2R,
               (unsigned)r.trim_solves);
        CHECK(s > 0 && (s & QP_WARN_STALL) && !(s & QP_WARN_NOT_CONVERGED));
        CHECK(isfinite(r.power_w) && r.power_w >= 0 && r.thrust_n > 150 && r.thrust_n < 2000);
        for (int side = -1; side <= 1; side += 2) {
            qp_forward_op o2 = op;
            o2.collective_rad += (qp_real)(side * 0.5 * D2R);
            qp_forward_ws w2; /* cold, as the search's solves */
            CHECK(qp_forward_ws_reset(&w2) == QP_OK);
            qp_forward_result r2;
            CHECK(qp_forward_solve(&rot, &hub, &o2, &w2, &r2, &d) >= 0);
            bool outside = r2.power_w < 0 || fabs(r2.lag_mean_rad) > 30 * D2R;
            printf("    %+.1f deg: %.2f N, %.1f W, mean lag %.1f deg\n", side * 0.5, (double)r2.thrust_n, (double)r2.power_w, r2.lag_mean_rad / D2R);
            CHECK(r2.thrust_n <= r.thrust_n * 1.0005 || (side > 0 && outside));
        }
    }
}

/* A thrust trim to 82.42 N (it must converge) at the given inflow model and speed, then a
 * periodic solve from a cold workspace at the trimmed controls; returns the cold solve's status. */
static qp_status trim_then_cold_solve(const fx_rotor *rf, const qp_rotor *rot, const qp_hub *hub, qp_inflow_model m,
                                      double speed_m_s, qp_forward_result *r, qp_forward_result *c)
{
    qp_diag d = {0};
    qp_forward_op op = op_from(rf);
    op.inflow = m;
    op.speed_m_s = (qp_real)speed_m_s;
    qp_forward_ws ws, cold;
    CHECK(qp_forward_ws_reset(&ws) == QP_OK && qp_forward_ws_reset(&cold) == QP_OK);
    qp_status s = qp_forward_trim(rot, hub, &op, QP_TRIM_THRUST, 82.42f, 0.0f, &ws, r, &d);
    CHECK(!QP_IS_ERROR(s) && !(s & QP_WARN_NOT_CONVERGED));
    return qp_forward_solve(rot, hub, &op, &cold, c, &d);
}

/* At low speed the wake skew X = tan(chi/2) is small and Pitt-Peters' moment harmonics weigh
 * fully ((1 - X^2) near 1): the coupled trim's lagged hub moments must be the moments its blade
 * loads give, each in its own place. A cold periodic solve at the trimmed controls, which iterates
 * its own loads, lands on the trim's flapping within 1e-3 deg. */
static void test_pitt_peters_moments_low_speed(void)
{
    fx_rotor rf = fixture(fx_baseline_700);
    qp_rotor rot;
    qp_hub hub;
    init_rotor(&rf, &rot, &hub);
    const double speeds[] = {1.0, 2.0, 4.0};
    for (int k = 0; k < 3; k++) {
        qp_forward_result r, c;
        qp_status s = trim_then_cold_solve(&rf, &rot, &hub, QP_INFLOW_PITT_PETERS_MOMENTS, speeds[k], &r, &c);
        /* the coupled Newton converges on its own (a wrong lagged moment makes it fail over to
         * the nested trim, which gets the right answer at several times the cost) */
        CHECK(r.trim_solves == 1);
#ifdef QP_REAL_DOUBLE
        /* below about 1.5 m/s double's tolerances are out of reach of the lagged tip loss
         * (docs/forward-flight.md): the best state, said to be unconverged */
        if (k == 0) CHECK(!QP_IS_ERROR(s) && (s & QP_WARN_NOT_CONVERGED) && isfinite(c.power_w));
        else
#endif
        CHECK(!QP_IS_ERROR(s) && !(s & QP_WARN_NOT_CONVERGED));
        printf("  %.0f m/s: trim beta1c %.5f, beta1s %.5f deg (%u solves); cold solve beta1c %.5f, beta1s %.5f deg\n",
               speeds[k], r.beta_1c_rad / D2R, r.beta_1s_rad / D2R, (unsigned)r.trim_solves, c.beta_1c_rad / D2R,
               c.beta_1s_rad / D2R);
        CHECK_NEAR(c.beta_1c_rad, r.beta_1c_rad, 1e-3 * D2R);
        CHECK_NEAR(c.beta_1s_rad, r.beta_1s_rad, 1e-3 * D2R);
        CHECK_REL(c.thrust_n, r.thrust_n, 1e-3);
    }
    /* static Pitt-Peters near hover: a cold solve at trimmed controls converges in both builds
     * (double's tighter tolerances once ran out of iterations at 0.5, 2 and 3 m/s) */
    const double slow[] = {0.5, 2.0, 3.0};
    for (int k = 0; k < 3; k++) {
        qp_forward_result r, c;
        qp_status s = trim_then_cold_solve(&rf, &rot, &hub, QP_INFLOW_PITT_PETERS, slow[k], &r, &c);
        printf("  static Pitt-Peters %.1f m/s: cold solve status %d, %u revolutions\n", slow[k], (int)s, (unsigned)c.revolutions);
        CHECK(!QP_IS_ERROR(s) && !(s & QP_WARN_NOT_CONVERGED));
        CHECK_REL(c.thrust_n, r.thrust_n, 1e-3);
    }
}

/* Pitt-Peters with moments: the trim converges, and a re-solve at the trimmed controls takes one
 * revolution warm; cold it converges to the trim's thrust in about as many revolutions as
 * static Pitt-Peters does cold (at most 1.5 times: float 21 against 15, double 28 against 20). */
static void test_pitt_peters_moments_resolve(void)
{
    fx_rotor rf = fixture(fx_baseline_700);
    qp_rotor rot;
    qp_hub hub;
    qp_diag d = {0};
    init_rotor(&rf, &rot, &hub);
    unsigned cold_revs[2] = {0, 0};
    const qp_inflow_model m[2] = {QP_INFLOW_PITT_PETERS, QP_INFLOW_PITT_PETERS_MOMENTS};
    for (int k = 0; k < 2; k++) {
        qp_forward_op op = op_from(&rf);
        op.inflow = m[k];
        op.speed_m_s = 12.0f;
        qp_forward_ws ws, cold;
        qp_forward_result r, w, c;
        CHECK(qp_forward_ws_reset(&ws) == QP_OK && qp_forward_ws_reset(&cold) == QP_OK);
        qp_status s = qp_forward_trim(&rot, &hub, &op, QP_TRIM_THRUST, 82.42f, 0.0f, &ws, &r, &d);
        CHECK(!QP_IS_ERROR(s) && !(s & QP_WARN_NOT_CONVERGED));
        s = qp_forward_solve(&rot, &hub, &op, &ws, &w, &d);
        CHECK(!QP_IS_ERROR(s) && !(s & QP_WARN_NOT_CONVERGED));
        CHECK(w.revolutions <= 2);
        s = qp_forward_solve(&rot, &hub, &op, &cold, &c, &d);
        CHECK(!QP_IS_ERROR(s) && !(s & QP_WARN_NOT_CONVERGED));
        CHECK_REL(c.thrust_n, 82.42, 1e-3);
        /* the cold solve's own lagged-load iteration lands on the trim's coupled solution */
        printf("    trim: %.3f W, beta1c %.5f, beta1s %.5f deg; cold solve: %.3f W, beta1c %.5f, beta1s %.5f deg\n",
               (double)r.power_w, r.beta_1c_rad / D2R, r.beta_1s_rad / D2R, (double)c.power_w, c.beta_1c_rad / D2R,
               c.beta_1s_rad / D2R);
        CHECK_REL(c.power_w, r.power_w, 1e-3);
        CHECK_NEAR(c.beta_1c_rad, r.beta_1c_rad, 1e-3 * D2R);
        CHECK_NEAR(c.beta_1s_rad, r.beta_1s_rad, 1e-3 * D2R);
        cold_revs[k] = c.revolutions;
        printf("  %s: trim %u revolutions, warm re-solve %u, cold solve %u\n", k ? "Pitt-Peters with moments" : "Pitt-Peters",
               (unsigned)r.trim_revolutions, (unsigned)w.revolutions, (unsigned)c.revolutions);
    }
    CHECK(2 * cold_revs[1] <= 3 * cold_revs[0]);
}

int main(void)
{
    QT_RUN(test_hover_continuity);
    QT_RUN(test_mangler_squire_mean);
    QT_RUN(test_mangler_squire_harmonics);
    QT_RUN(test_hub_moments_spring);
    QT_RUN(test_advance_ratio);
    QT_RUN(test_profile_power);
    QT_RUN(test_flap_frequency);
    QT_RUN(test_classical_flapping);
    QT_RUN(test_pitch_moment);
    QT_RUN(test_glauert_high_speed);
    QT_RUN(test_ch47_lateral_flapping);
    QT_RUN(test_zero_lag_damping);
    QT_RUN(test_trim_robust_and_warm);
    QT_RUN(test_trim_consistent);
    QT_RUN(test_forward_robustness);
    QT_RUN(test_stall_beyond_maximum);
    QT_RUN(test_stall_perturbed_hubs);
    QT_RUN(test_pitt_peters_moments_resolve);
    QT_RUN(test_pitt_peters_moments_low_speed);
    return qt_done();
}
