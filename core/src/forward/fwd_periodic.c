/* Forward flight: the periodic solve (Newton shooting on the one-revolution map with the mean inflow). */
#include "fwd_internal.h"

qp_status qp_forward_ws_reset(qp_forward_ws *ws)
{
    if (ws == NULL) return QP_ERR_NULL;
    memset(ws, 0, sizeof *ws);
    return QP_OK;
}

/* Dense solve for the Newton steps of the periodic state (n <= NZ_MAX). */
static bool solve_dense(unsigned n, qp_real a[NZ_MAX][NZ_MAX], qp_real *b)
{
    return qp_solve_dense(n, &a[0][0], NZ_MAX, b);
}

qp_status fwd_check_op(const qp_forward_op *op, qp_diag *d)
{
    if (!qp_finite(op->rotor_speed_rpm)) return fwd_fail(d, "rotor_speed_rpm", QP_ERR_NONFINITE);
    if (op->rotor_speed_rpm < QP_C(1.0) || op->rotor_speed_rpm > QP_C(100000.0)) return fwd_fail(d, "rotor_speed_rpm", QP_ERR_RANGE);
    if (!qp_finite(op->speed_m_s)) return fwd_fail(d, "speed_m_s", QP_ERR_NONFINITE);
    if (op->speed_m_s < QP_C(0.0)) return fwd_fail(d, "speed_m_s", QP_ERR_RANGE);
    /* advance ratio above 1: beyond what this blade model (no radial flow, rigid blade) covers */
    if (op->speed_m_s > op->rotor_speed_rpm * QP_PI / QP_C(30.0) * QP_C(20.0)) return fwd_fail(d, "speed_m_s", QP_ERR_RANGE);
    const qp_real *a[4] = {&op->shaft_angle_rad, &op->collective_rad, &op->cyclic_1c_rad, &op->cyclic_1s_rad};
    const char *n[4] = {"shaft_angle_rad", "collective_rad", "cyclic_1c_rad", "cyclic_1s_rad"};
    for (int i = 0; i < 4; i++) {
        if (!qp_finite(*a[i])) return fwd_fail(d, n[i], QP_ERR_NONFINITE);
        if (qp_fabs(*a[i]) > QP_C(0.8)) return fwd_fail(d, n[i], QP_ERR_RANGE);
    }
    if ((unsigned)op->inflow >= QP_INFLOW_COUNT) return fwd_fail(d, "inflow", QP_ERR_RANGE);
    if (op->n_azimuth < 12 || op->n_azimuth > QP_MAX_AZIMUTH || op->n_azimuth % 4) return fwd_fail(d, "n_azimuth", QP_ERR_RANGE);
    /* the air state: every field finite (temperature and pressure are not used, but a
     * non-finite input is never accepted silently), the used ones in range */
    const qp_real *air[5] = {&op->air.density_kg_m3, &op->air.viscosity_pa_s, &op->air.speed_of_sound_m_s,
                             &op->air.temperature_k, &op->air.pressure_pa};
    const char *an[5] = {"air.density_kg_m3", "air.viscosity_pa_s", "air.speed_of_sound_m_s", "air.temperature_k",
                         "air.pressure_pa"};
    for (int i = 0; i < 5; i++)
        if (!qp_finite(*air[i])) return fwd_fail(d, an[i], QP_ERR_NONFINITE);
    if (op->air.density_kg_m3 < QP_C(0.01) || op->air.density_kg_m3 > QP_C(5.0))
        return fwd_fail(d, "air.density_kg_m3", QP_ERR_RANGE);
    if (op->air.viscosity_pa_s < QP_C(1e-6) || op->air.viscosity_pa_s > QP_C(1e-4))
        return fwd_fail(d, "air.viscosity_pa_s", QP_ERR_RANGE);
    if (op->air.speed_of_sound_m_s < QP_C(150.0) || op->air.speed_of_sound_m_s > QP_C(500.0))
        return fwd_fail(d, "air.speed_of_sound_m_s", QP_ERR_RANGE);
    if (op->aero.compressibility != QP_COMPRESS_NONE && op->aero.compressibility != QP_COMPRESS_PRANDTL_GLAUERT &&
        op->aero.compressibility != QP_COMPRESS_KAPLAN)
        return fwd_fail(d, "aero.compressibility", QP_ERR_RANGE);
    return QP_OK;
}

/* The rotor and hub as their inits left them, the operating state; a warm workspace whose state
 * is not finite (written over by the caller) starts cold. */
qp_status fwd_check_inputs(const qp_rotor *rotor, const qp_hub *hub, const qp_forward_op *op, qp_forward_ws *ws,
                           qp_diag *d)
{
    if (rotor->n < 4 || rotor->n > QP_MAX_STATIONS || !qp_finite(rotor->radius_m) || !(rotor->radius_m > QP_C(0.0)))
        return fwd_fail(d, "rotor", QP_ERR_CONFIG);
    if (hub->def.kind != QP_HUB_ARTICULATED && hub->def.kind != QP_HUB_TEETER_SOFT && hub->def.kind != QP_HUB_TEETER_STIFF)
        return fwd_fail(d, "hub", QP_ERR_CONFIG);
    qp_status s = fwd_check_op(op, d);
    if (s != QP_OK) return s;
    if (ws->warm) {
        bool ok = qp_finite(ws->lambda0) && qp_finite(ws->ms_w1) && qp_finite(ws->beta_1c_rad);
        for (unsigned j = 0; j < MAX_STATE; j++) ok = ok && qp_finite(ws->x[j]);
        for (unsigned j = 0; j < 3; j++) ok = ok && qp_finite(ws->lag_loads[j]);
        for (unsigned i = 0; i < QP_MAX_STATIONS; i++) ok = ok && qp_finite(ws->phi_avg[i]);
        if (!ok || ws->jac_n > NZ_MAX || ws->coupled_n > NUNK) ws->warm = false;
    }
    return QP_OK;
}

/* Keep the recorded revolution's loads: they shape the next inflow (CT, moments, thrust
 * distribution) and the tip-loss angles. */
void fwd_keep_loads(const fctx *c, qp_forward_ws *ws, qp_real *lag, qp_real *dct)
{
    lag[0] = c->ct;
    lag[1] = c->cmx;
    lag[2] = c->cmy;
    for (unsigned i = 0; i < c->rot->n; i++) {
        dct[i] = c->dct_r[i];
        ws->phi_avg[i] = c->phi_sum[i];
    }
}

/* Whether the loads that lag by one revolution (the tip-loss angles; CT and the hub moments for
 * Pitt-Peters with moments; the thrust distribution for Mangler-Squire) have settled: the
 * recorded revolution's values against those it was evaluated with. A solution is only
 * converged once they have, or it would depend on the path that led to it. */
bool fwd_loads_settled(const fctx *c, const qp_forward_ws *ws, const qp_real *lag, const qp_real *dct, bool have_dct)
{
    const qp_forward_op *op = c->op;
    qp_real ct = qp_max(qp_fabs(c->ct), QP_C(1e-5));
    if (op->inflow == QP_INFLOW_PITT_PETERS_MOMENTS) {
        if (qp_fabs(c->ct - lag[0]) > LAG_TOL * ct || qp_fabs(c->cmx - lag[1]) > LAG_TOL * ct ||
            qp_fabs(c->cmy - lag[2]) > LAG_TOL * ct)
            return false;
    }
    if (op->inflow == QP_INFLOW_MANGLER_SQUIRE) {
        if (!have_dct) return false;
        qp_real m = QP_C(0.0), d = QP_C(0.0);
        for (unsigned i = 0; i < c->rot->n; i++) {
            m = qp_max(m, qp_fabs(c->dct_r[i]));
            d = qp_max(d, qp_fabs(c->dct_r[i] - dct[i]));
        }
        if (d > LAG_TOL * qp_max(m, QP_C(1e-9))) return false;
    }
    if (op->tip_loss)
        for (unsigned i = 0; i < c->rot->n; i++)
            if (qp_fabs(c->phi_sum[i] - ws->phi_avg[i]) > LAG_TOL * qp_max(qp_fabs(ws->phi_avg[i]), QP_C(0.01))) return false;
    return true;
}

/* One recorded revolution from x0 at mean inflow l0: inflow parameters set from l0 and the
 * lagged loads (ct, cmx, cmy, dct), accumulators reset. Returns the momentum residual. */
qp_status fwd_eval_rev(fctx *c, const qp_real *x0, qp_real l0, const qp_real *lag, const qp_real *dct, qp_real *x1,
                          qp_real *g_momentum, qp_real *w1)
{
    c->lambda0 = l0;
    qp_status s = fwd_set_inflow(c, lag[0], lag[1], lag[2], dct, w1);
    if (QP_IS_ERROR(s)) return s;
    if (c->op->tip_loss && c->rot->physics.tip_loss_far_wake) fwd_far_wake_tip_loss(c); /* F follows l0 */
    c->ct = c->ch = c->cy = c->cq = c->cmx = c->cmy = c->cpi_ind = c->cpo = c->zeta_sum = QP_C(0.0);
    for (unsigned i = 0; i < c->rot->n; i++) c->phi_sum[i] = c->dct_r[i] = QP_C(0.0);
    c->st = QP_OK;
    fwd_revolution(c, x0, x1, true);
    if (QP_IS_ERROR(c->st)) return c->st;
    qp_real v = qp_sqrt(c->mu_x * c->mu_x + (c->mu_z + l0) * (c->mu_z + l0));
    *g_momentum = l0 - c->ct / (QP_C(2.0) * qp_max(v, QP_C(1e-4)));
    return s | c->st;
}

/* Context of a solve: the rotor, hub and operating state (controls set by ctx_controls). */
qp_status fwd_ctx_init(fctx *c, const qp_rotor *rotor, const qp_hub *hub, const qp_forward_op *op, qp_diag *diag)
{
    if (op->speed_m_s > op->rotor_speed_rpm * QP_PI / QP_C(30.0) * rotor->radius_m)
        return fwd_fail(diag, "speed_m_s", QP_ERR_RANGE); /* mu > 1 */
    memset(c, 0, sizeof *c);
    c->rot = rotor;
    c->hub = hub;
    c->omega = op->rotor_speed_rpm * QP_PI / QP_C(30.0);
    c->vt = c->omega * rotor->radius_m;
    c->rho = op->air.density_kg_m3;
    c->n_psi = op->n_azimuth;
    c->n_state = hub->def.kind == QP_HUB_ARTICULATED ? (hub->def.no_lag ? 2u : 4u)
                 : hub->def.kind == QP_HUB_TEETER_SOFT ? 6u : 2u;
    qp_real w2 = c->omega * c->omega;
    c->nu_b2 = hub->nu_b2 + hub->def.flap_spring_nm_rad / (hub->i_b_kg_m2 * w2);
    c->nu_bt2 = hub->nu_bt2 + (hub->i_bt_kg_m2 > QP_C(0.0) ? hub->def.flap_spring_nm_rad / (hub->i_bt_kg_m2 * w2) : QP_C(0.0));
    if (hub->def.lag_damper_nms_rad == QP_C(0.0) && hub->nu_z2 == QP_C(0.0) && c->n_state > 2) {
        /* no lag restoring moment at all: the lag angle is undetermined (free rotation) */
        return fwd_fail(diag, "hub.lag_hinge_r", QP_ERR_CONFIG);
    }
    for (unsigned k = 0; k < c->n_psi; k++) {
        qp_real psi = QP_C(2.0) * QP_PI * (qp_real)k / (qp_real)c->n_psi;
        c->cos_psi[k] = qp_cos(psi);
        c->sin_psi[k] = qp_sin(psi);
    }
    return QP_OK;
}

/* Controls and shaft angle of the next revolutions (op must outlive their use). */
void fwd_ctx_controls(fctx *c, const qp_forward_op *op)
{
    const qp_rotor *rot = c->rot;
    c->op = op;
    c->mu_x = op->speed_m_s * qp_cos(op->shaft_angle_rad) / c->vt;
    c->mu_z = op->speed_m_s * qp_sin(op->shaft_angle_rad) / c->vt;
    /* the blade element's constants (the air state may differ between calls) */
    qp_real q = QP_C(0.5) * c->rho * c->vt * c->vt;
    c->mach_per_u = c->vt / op->air.speed_of_sound_m_s;
    c->sg_per_fq = (qp_real)rot->n_blades / (QP_C(2.0) * QP_PI * rot->radius_m * q);
    for (unsigned i = 0; i < rot->n; i++) {
        c->re_per_u[i] = c->rho * c->vt * rot->chord_m[i] / op->air.viscosity_pa_s;
        c->fq_per_u2[i] = q * rot->chord_m[i] * rot->dr[i];
        c->inv_dr[i] = QP_C(1.0) / rot->dr[i];
        c->plain[i] = qp_airfoil_is_plain(rot->airfoil[i], &op->aero);
    }
}

/* A cold workspace gets a hover-like guess of the mean inflow and inflow angles; then the tip
 * loss follows from the workspace's inflow angles. */
void fwd_ctx_attach(fctx *c, qp_forward_ws *ws)
{
    const qp_rotor *rotor = c->rot;
    if (!ws->warm) {
        memset(ws, 0, sizeof *ws);
        ws->x[0] = QP_C(0.05);
        qp_real ct_guess = QP_C(0.5) * rotor->sigma_e * QP_C(5.7) * (c->op->collective_rad / QP_C(3.0));
        ct_guess = qp_max(ct_guess, QP_C(1e-4));
        qp_real v = qp_sqrt(c->mu_x * c->mu_x + c->mu_z * c->mu_z);
        ws->lambda0 = qp_sqrt(ct_guess / QP_C(2.0));
        if (v > ws->lambda0) ws->lambda0 = ct_guess / (QP_C(2.0) * v);
        for (unsigned i = 0; i < rotor->n; i++) ws->phi_avg[i] = (c->mu_z + ws->lambda0) / rotor->r[i];
        ws->ms_w1 = QP_C(0.5);
    }
    c->ms_w1 = ws->ms_w1;
    c->lambda0 = ws->lambda0; /* the far-wake tip loss reads it before the first revolution */
    fwd_update_tip_loss(c, ws);
}

/* Cold start: march a few revolutions (relaxing lambda0 toward momentum) to enter the basin of
 * the Newton iteration; the flap motion settles within them (aerodynamic damping). z holds the
 * state and lambda0; the recorded loads go to lag and dct. */
qp_status fwd_march_cold(fctx *c, qp_forward_ws *ws, qp_real *z, qp_real *lag, qp_real *dct, qp_real *w1,
                            unsigned *revs)
{
    unsigned ns = c->n_state;
    qp_real x1[MAX_STATE], gm;
    for (unsigned k = 0; k < COLD_MARCH; k++) {
        qp_status s = fwd_eval_rev(c, z, z[ns], lag, k > 0 ? dct : NULL, x1, &gm, w1);
        (*revs)++;
        if (QP_IS_ERROR(s)) return s;
        for (unsigned j = 0; j < ns; j++) z[j] = qp_finite(x1[j]) ? qp_clamp(x1[j], QP_C(-0.5), QP_C(0.5)) : QP_C(0.0);
        if (qp_finite(gm)) z[ns] -= QP_C(0.5) * qp_clamp(gm, QP_C(-0.05), QP_C(0.05));
        fwd_keep_loads(c, ws, lag, dct);
        fwd_update_tip_loss(c, ws);
    }
    return QP_OK;
}

/* One-per-rev flapping of the recorded revolution by least squares on the uniform azimuth grid,
 * (1 - e) beta(psi) ~ beta_0 + beta_long cos psi + beta_lat sin psi. */
void fwd_flap_fit(const fctx *c, qp_real *b0_out, qp_real *b1c_out, qp_real *b1s_out)
{
    qp_real b0 = QP_C(0.0), b1c = QP_C(0.0), b1s = QP_C(0.0);
    for (unsigned k = 0; k < c->n_psi; k++) {
        b0 += c->beta_h[k];
        b1c += c->beta_h[k] * c->cos_psi[k];
        b1s += c->beta_h[k] * c->sin_psi[k];
    }
    qp_real n = (qp_real)c->n_psi;
    qp_real e = c->hub->def.kind == QP_HUB_ARTICULATED ? c->hub->def.flap_hinge_r : QP_C(0.0);
    *b0_out = (QP_C(1.0) - e) * b0 / n;
    *b1c_out = (QP_C(1.0) - e) * b1c * QP_C(2.0) / n;
    *b1s_out = (QP_C(1.0) - e) * b1s * QP_C(2.0) / n;
}

/* Results of the recorded revolution at state z into the workspace (warm start) and out. */
qp_status fwd_finish(const fctx *c, qp_forward_ws *ws, const qp_real *z, unsigned revs, unsigned iters,
                        qp_forward_result *out, qp_diag *diag)
{
    const qp_rotor *rotor = c->rot;
    const qp_forward_op *op = c->op;
    for (unsigned j = 0; j < c->n_state; j++) ws->x[j] = z[j];
    ws->lambda0 = c->lambda0;
    ws->ms_w1 = c->ms_w1;
    ws->lag_loads[0] = c->ct;
    ws->lag_loads[1] = c->cmx;
    ws->lag_loads[2] = c->cmy;
    ws->warm = true;
    ws->revolutions = (uint16_t)revs;
    for (unsigned k = 0; k < c->n_psi; k++) {
        ws->beta_hist[k] = c->beta_h[k];
        ws->lag_moment_hist_nm[k] = c->lag_moment_h[k];
        ws->pitch_moment_hist_nm[k] = c->pitch_moment_h[k];
    }
    qp_forward_result o;
    memset(&o, 0, sizeof o);
    o.mu = c->mu_x;
    o.lambda0 = c->lambda0;
    o.lambda = c->mu_z + c->lambda0;
    o.chi_rad = qp_atan2(c->mu_x, o.lambda);
    o.ct = c->ct;
    o.ch = c->ch;
    o.cy = c->cy;
    o.cq = c->cq;
    o.cp = c->cq;
    o.cmx = c->cmx;
    o.cmy = c->cmy;
    qp_real area = QP_PI * rotor->radius_m * rotor->radius_m, pref = c->rho * area * c->vt * c->vt * c->vt;
    o.power_w = o.cp * pref;
    o.power_induced_w = c->cpi_ind * pref;
    o.power_profile_w = c->cpo * pref;
    o.thrust_n = o.ct * c->rho * area * c->vt * c->vt;
    fwd_flap_fit(c, &o.coning_rad, &o.beta_1c_rad, &o.beta_1s_rad);
    ws->beta_1c_rad = o.beta_1c_rad;
    o.alpha_tpp_rad = op->shaft_angle_rad + o.beta_1c_rad;
    qp_real cb = qp_cos(o.beta_1c_rad), sb = qp_sin(o.beta_1c_rad);
    o.ct_tpp = o.ct * cb - o.ch * sb;
    o.ch_tpp = o.ch * cb + o.ct * sb;
    o.lag_mean_rad = c->zeta_sum;
    o.pitch_moment_min_nm = o.pitch_moment_max_nm = c->pitch_moment_h[0];
    for (unsigned k = 0; k < c->n_psi; k++) {
        o.pitch_moment_mean_nm += c->pitch_moment_h[k] / (qp_real)c->n_psi;
        o.pitch_moment_min_nm = qp_min(o.pitch_moment_min_nm, c->pitch_moment_h[k]);
        o.pitch_moment_max_nm = qp_max(o.pitch_moment_max_nm, c->pitch_moment_h[k]);
    }
    o.ms_weight_type1 = op->inflow == QP_INFLOW_MANGLER_SQUIRE ? c->ms_w1 : QP_C(0.0);
    o.revolutions = (uint16_t)revs;
    o.inflow_iterations = (uint16_t)iters;
    const qp_real *chk[] = {&o.mu, &o.lambda, &o.lambda0, &o.chi_rad, &o.ct, &o.ch, &o.cy, &o.cq, &o.cp, &o.cmx,
                            &o.cmy, &o.power_w, &o.power_induced_w, &o.power_profile_w, &o.thrust_n, &o.coning_rad,
                            &o.beta_1c_rad, &o.beta_1s_rad, &o.alpha_tpp_rad, &o.ct_tpp, &o.ch_tpp, &o.lag_mean_rad,
                            &o.pitch_moment_mean_nm, &o.pitch_moment_min_nm, &o.pitch_moment_max_nm, &o.ms_weight_type1};
    for (size_t i = 0; i < sizeof chk / sizeof chk[0]; i++)
        if (!qp_finite(*chk[i])) {
            ws->warm = false;
            return fwd_fail(diag, "solution", QP_ERR_NO_SOLUTION);
        }
    *out = o;
    return QP_OK;
}

/* The periodic solve's Newton iteration: unknowns z = (blade state at psi = 0, lambda0[, the
 * lagged loads CT, CMx, CMy with Pitt-Peters with moments]) and their residuals (one-revolution
 * map minus state, momentum balance[, recorded loads minus lagged loads]). */
typedef struct {
    fctx c;
    qp_forward_ws *ws;
    unsigned ns, nl, nz;
    qp_real z[NZ_MAX], g[NZ_MAX], x1[MAX_STATE], gm, gnorm;
    qp_real lag[3], dct[QP_MAX_STATIONS], w1;
    bool have_dct;
    unsigned revs;
} psolve;

/* The lagged loads a revolution at z is evaluated with: unknowns when they are part of z. */
static const qp_real *ps_lag(const psolve *p, const qp_real *z) { return p->nl ? z + p->ns + 1 : p->lag; }

/* Merit of residuals g: largest periodicity residual plus the momentum residual, plus the lagged
 * loads' residuals relative to CT, weighed so that their tolerance counts as SHOOT_TOL. */
static qp_real ps_merit(const psolve *p, const qp_real *g)
{
    qp_real gmax = QP_C(0.0), lmax = QP_C(0.0);
    for (unsigned j = 0; j < p->ns; j++) gmax = qp_max(gmax, qp_fabs(g[j]));
    for (unsigned j = 0; j < p->nl; j++) lmax = qp_max(lmax, qp_fabs(g[p->ns + 1 + j]));
    qp_real ct = qp_max(qp_fabs(p->c.ct), QP_C(1e-5));
    return gmax + QP_C(10.0) * qp_fabs(g[p->ns]) + lmax / ct * (SHOOT_TOL / LAG_TOL);
}

/* One recorded revolution at z (lagged loads from z or p->lag): residuals into g, state after
 * one revolution into x1 and the momentum residual into *gm. w1: Mangler-Squire weight. */
static qp_status ps_eval(psolve *p, const qp_real *z, const qp_real *dct, qp_real *w1, qp_real *x1, qp_real *g)
{
    qp_real gm;
    qp_status s = fwd_eval_rev(&p->c, z, z[p->ns], ps_lag(p, z), dct, x1, &gm, w1);
    p->revs++;
    if (QP_IS_ERROR(s)) return s;
    for (unsigned j = 0; j < p->ns; j++) g[j] = x1[j] - z[j];
    g[p->ns] = gm;
    const qp_real loads[3] = {p->c.ct, p->c.cmx, p->c.cmy};
    for (unsigned j = 0; j < p->nl; j++) g[p->ns + 1 + j] = loads[j] - z[p->ns + 1 + j];
    return s;
}

/* Finite-difference step of unknown j. */
static qp_real ps_fd_step(const psolve *p, const qp_real *z, unsigned j)
{
    if (j < p->ns) return QP_C(1e-3) * qp_max(QP_C(1.0), qp_fabs(z[j]));
    if (j == p->ns) return QP_C(1e-3) * qp_max(QP_C(0.01), qp_fabs(z[j]));
    return QP_C(1e-3) * qp_max(QP_C(1e-3), qp_fabs(z[p->ns + 1])); /* lagged loads: on the scale of CT */
}

/* Newton step bound of unknown j: 0.2 rad of state, 0.05 of lambda0, 0.01 of a load coefficient. */
static qp_real ps_step_bound(const psolve *p, unsigned j)
{
    return j < p->ns ? QP_C(0.2) : j == p->ns ? QP_C(0.05) : QP_C(0.01);
}

/* Finite-difference Jacobian at z (residuals g there) into ws->jac. */
static qp_status ps_jacobian(psolve *p)
{
    qp_forward_ws *ws = p->ws;
    for (unsigned j = 0; j < p->nz; j++) {
        qp_real zp[NZ_MAX], xp[MAX_STATE], gp[NZ_MAX];
        for (unsigned m = 0; m < p->nz; m++) zp[m] = p->z[m];
        qp_real h = ps_fd_step(p, p->z, j);
        zp[j] += h;
        qp_real wtmp = p->w1;
        qp_status s = ps_eval(p, zp, p->dct, &wtmp, xp, gp);
        if (QP_IS_ERROR(s)) return s;
        for (unsigned m = 0; m < p->nz; m++) ws->jac[m][j] = (gp[m] - p->g[m]) / h;
    }
    return QP_OK;
}

/* Damped Newton step from z along bvec: halve until the merit decreases (at most 3 halvings;
 * a kept Jacobian gets one try). Leaves the trial point in zt, its residuals in gt and the
 * revolution's state in p->x1. */
static qp_status ps_line_search(psolve *p, const qp_real *bvec, bool reuse, qp_real *zt, qp_real *gt, qp_real *mt)
{
    qp_real t = QP_C(1.0);
    qp_status s = QP_OK;
    for (unsigned ls = 0; ls < 4; ls++, t *= QP_C(0.5)) {
        for (unsigned j = 0; j < p->nz; j++) {
            qp_real b = ps_step_bound(p, j);
            zt[j] = p->z[j] + t * qp_clamp(bvec[j], -b, b);
        }
        if (p->c.mu_z + zt[p->ns] < QP_C(-0.5)) zt[p->ns] = QP_C(-0.5) - p->c.mu_z;
        s = ps_eval(p, zt, p->dct, &p->w1, p->x1, gt);
        if (QP_IS_ERROR(s)) return s;
        *mt = ps_merit(p, gt);
        if (qp_finite(*mt) && *mt < p->gnorm) break;
        if (reuse) break; /* a kept Jacobian that does not reduce the residual: refresh it */
    }
    return s;
}

/* Whether the residuals g are within the tolerances (the lagged loads' own check follows). */
static bool ps_converged(const psolve *p, const qp_real *g)
{
    qp_real gmax = QP_C(0.0);
    for (unsigned j = 0; j < p->ns; j++) gmax = qp_max(gmax, qp_fabs(g[j]));
    qp_real lmax = QP_C(0.0), ct = qp_max(qp_fabs(p->c.ct), QP_C(1e-5));
    for (unsigned j = 0; j < p->nl; j++) lmax = qp_max(lmax, qp_fabs(g[p->ns + 1 + j]));
    return gmax < SHOOT_TOL && qp_fabs(g[p->ns]) < INFLOW_TOL && lmax <= LAG_TOL * ct;
}

/* The solve's start: cold march or the workspace's last solution. */
static qp_status ps_start(psolve *p, bool cold)
{
    qp_forward_ws *ws = p->ws;
    for (unsigned j = 0; j < p->ns; j++) p->z[j] = ws->x[j];
    p->z[p->ns] = ws->lambda0;
    p->lag[0] = cold ? QP_C(2.0) * ws->lambda0 * ws->lambda0 : ws->lag_loads[0];
    p->lag[1] = cold ? QP_C(0.0) : ws->lag_loads[1];
    p->lag[2] = cold ? QP_C(0.0) : ws->lag_loads[2];
    p->w1 = ws->ms_w1;
    p->have_dct = false;
    if (cold) {
        qp_status s = fwd_march_cold(&p->c, ws, p->z, p->lag, p->dct, &p->w1, &p->revs);
        if (QP_IS_ERROR(s)) return s;
        p->have_dct = true;
    }
    for (unsigned j = 0; j < p->nl; j++) p->z[p->ns + 1 + j] = p->lag[j];
    return QP_OK;
}

qp_status qp_forward_solve(const qp_rotor *rotor, const qp_hub *hub, const qp_forward_op *op, qp_forward_ws *ws,
                           qp_forward_result *out, qp_diag *diag)
{
    if (rotor == NULL || hub == NULL || op == NULL || ws == NULL || out == NULL) return QP_ERR_NULL;
    qp_status s = fwd_check_inputs(rotor, hub, op, ws, diag);
    if (s != QP_OK) return s;
    psolve p;
    memset(&p, 0, sizeof p); /* not a static zero object: it would cost its size in flash */
    s = fwd_ctx_init(&p.c, rotor, hub, op, diag);
    if (s != QP_OK) return s;
    fwd_ctx_controls(&p.c, op);
    bool cold = !ws->warm;
    fwd_ctx_attach(&p.c, ws);
    p.ws = ws;
    p.ns = p.c.n_state;
    p.nl = fwd_n_lag(op);
    p.nz = p.ns + 1 + p.nl;
    /* The tip-loss angles lag by one iteration and converge linearly: a factor of about 3 per
     * iteration in cruise, but only 0.7 to 0.9 near hover with Pitt-Peters' moment harmonics
     * (which need up to 41 iterations at 0.5 m/s in float), and double precision's tolerances
     * are 100 times tighter (static Pitt-Peters needs up to 13 iterations below 4 m/s there);
     * the far-wake tip loss, steeper in the lagged inflow angles, 4 more. The extra iterations
     * are spent only where the loads have not settled. */
    bool far_wake = op->tip_loss && rotor->physics.tip_loss_far_wake;
#ifdef QP_REAL_DOUBLE
    const unsigned it_max = SHOOT_MAX + 4 + (p.nl ? 50u : 6u) + (far_wake ? 4u : 0u);
#else
    const unsigned it_max = SHOOT_MAX + 4 + (p.nl ? 36u : 0u) + (far_wake ? 4u : 0u);
#endif
    unsigned it;
    qp_status warn = QP_OK;
    /*
     * Newton on z with a finite-difference Jacobian (nz extra revolutions per iteration), kept
     * in the workspace and Broyden-updated: the periodic orbit, the mean inflow and (Pitt-Peters
     * with moments) the inflow's load harmonics converge together. Works with zero lag damping,
     * where marching revolutions would never settle. The thrust distribution (Mangler-Squire's
     * fit) and the tip-loss angles lag by one iteration. Worst case it_max iterations of nz + 5
     * revolutions.
     */
    s = ps_start(&p, cold);
    if (QP_IS_ERROR(s)) {
        ws->warm = false;
        return fwd_fail(diag, "airfoil", s);
    }
    bool have_eval = false, fresh = false, done = false;
    for (it = 0; it < it_max && !done; it++) {
        if (!have_eval) {
            s = ps_eval(&p, p.z, p.have_dct ? p.dct : NULL, &p.w1, p.x1, p.g);
            if (QP_IS_ERROR(s)) {
                ws->warm = false;
                return fwd_fail(diag, "airfoil", s);
            }
        }
        have_eval = false;
        p.gnorm = ps_merit(&p, p.g);
        if (!qp_finite(p.gnorm)) {
            ws->warm = false;
            return fwd_fail(diag, "solution", QP_ERR_NO_SOLUTION);
        }
        bool conv = ps_converged(&p, p.g);
        bool settled = conv && fwd_loads_settled(&p.c, ws, ps_lag(&p, p.z), p.dct, p.have_dct);
        /* the recorded revolution's loads shape the next inflow and tip loss */
        fwd_keep_loads(&p.c, ws, p.lag, p.dct);
        p.have_dct = true;
        if (settled) {
            warn |= s;
            done = true;
            break;
        }
        if (conv && it + 1 < it_max) {
            /* converged with loads that have moved since: once more with the new ones */
            fwd_update_tip_loss(&p.c, ws);
            continue;
        }
        if (it + 1 == it_max) break;
        fwd_update_tip_loss(&p.c, ws);
        bool reuse = ws->jac_n == p.nz && !fresh;
        if (!reuse) {
            s = ps_jacobian(&p);
            if (QP_IS_ERROR(s)) {
                ws->warm = false;
                return fwd_fail(diag, "airfoil", s);
            }
        }
        ws->jac_n = (uint8_t)p.nz;
        qp_real A[NZ_MAX][NZ_MAX], bvec[NZ_MAX];
        for (unsigned m = 0; m < p.nz; m++) {
            bvec[m] = -p.g[m];
            for (unsigned j = 0; j < p.nz; j++) A[m][j] = ws->jac[m][j];
        }
        if (!solve_dense(p.nz, A, bvec)) {
            if (reuse) { /* the kept Jacobian went singular: compute a fresh one */
                fresh = true;
                ws->jac_n = 0;
                continue;
            }
            warn |= QP_WARN_NOT_CONVERGED;
            break;
        }
        qp_real zt[NZ_MAX], gt[NZ_MAX], mt = QP_HUGE;
        s = ps_line_search(&p, bvec, reuse, zt, gt, &mt);
        if (QP_IS_ERROR(s)) {
            ws->warm = false;
            return fwd_fail(diag, "airfoil", s);
        }
        fresh = reuse && !(qp_finite(mt) && mt < p.gnorm);
        /* Broyden's update of the kept Jacobian with the step just taken */
        if (!fresh && qp_finite(mt))
            qp_broyden_update(p.nz, &ws->jac[0][0], (unsigned)(sizeof ws->jac[0] / sizeof ws->jac[0][0]), zt, p.z, gt, p.g);
        if (fresh) {
            /* keep z; the next iteration evaluates there again with a fresh Jacobian */
            ws->jac_n = 0;
            continue;
        }
        for (unsigned j = 0; j < p.nz; j++) {
            p.z[j] = zt[j];
            p.g[j] = gt[j];
        }
        have_eval = true;
    }
    if (!done) warn |= QP_WARN_NOT_CONVERGED;
    s = fwd_finish(&p.c, ws, p.z, p.revs, it + 1, out, diag);
    return s != QP_OK ? s : warn;
}
