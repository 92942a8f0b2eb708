/* Forward flight: trim (coupled Newton first; the nested trim over converged solves as the
 * fallback, with the stall guard and the maximum-thrust search). */
#include "fwd_internal.h"

#define NESTED_IT_MAX 20
#define STALL_MARCH_MAX 20 /* 2 deg steps up looking for the first thrust maximum (to 52 deg) */
#define STALL_GOLDEN_MAX 14 /* golden-section steps on the 4 deg bracket: to 0.01 deg */
#define STALL_LAG_MAX (QP_C(30.0) * QP_DEG) /* mean lag angle beyond which the blade model does not go */

/* Trim residuals at shaft angle shaft_rad with thrust coefficient ct and flapping b1c, b1s:
 * CT - target, then for a thrust trim the tip-path plane angle error, for a wind-tunnel trim the
 * one-per-rev flapping (unused entries zero). */
void fwd_trim_residuals(qp_trim_mode mode, qp_real shaft_rad, qp_real ct, qp_real b1c, qp_real b1s, qp_real ct_t,
                        qp_real alpha_tpp_rad, qp_real res[3])
{
    res[0] = ct - ct_t;
    res[1] = res[2] = QP_C(0.0);
    if (mode == QP_TRIM_THRUST) {
        res[1] = shaft_rad + b1c - alpha_tpp_rad;
    } else if (mode == QP_TRIM_WINDTUNNEL) {
        res[1] = b1c;
        res[2] = b1s;
    }
}

/* A nested trim: Newton on the controls over converged periodic solves. */
typedef struct {
    const qp_rotor *rotor;
    const qp_hub *hub;
    const trim_spec *t;
    qp_forward_ws *ws;
    qp_diag *diag;
    qp_forward_op o;            /* the controls being trimmed */
    qp_real start_collective_rad;
    qp_real J[3][3];            /* control Jacobian (finite differences, then Broyden) */
    unsigned n_solves;
    uint32_t n_revs;
} ntrim;

static qp_real *nt_control(ntrim *n, unsigned j) { return (qp_real *)((char *)&n->o + n->t->off[j]); }

/* One periodic solve at the controls p (workspace w) and its trim residuals. */
static qp_status nt_solve(ntrim *n, const qp_forward_op *p, qp_forward_ws *w, qp_forward_result *r, qp_real res[3])
{
    qp_status s = qp_forward_solve(n->rotor, n->hub, p, w, r, n->diag);
    if (QP_IS_ERROR(s)) return s;
    n->n_solves++;
    n->n_revs += r->revolutions;
    fwd_trim_residuals(n->t->mode, p->shaft_angle_rad, r->ct, r->beta_1c_rad, r->beta_1s_rad, n->t->ct_t,
                       n->t->alpha_tpp_rad, res);
    return s;
}

/* Finite-difference Jacobian of the residuals res in the controls (warm-started solves on a
 * copy of the workspace). */
static qp_status nt_jacobian(ntrim *n, const qp_real res[3])
{
    for (unsigned j = 0; j < n->t->nu; j++) {
        qp_forward_op p = n->o;
        qp_real h = QP_C(0.2) * QP_DEG;
        *(qp_real *)((char *)&p + n->t->off[j]) += h;
        qp_forward_ws w2 = *n->ws;
        qp_forward_result rp;
        qp_real rr[3];
        qp_status s = nt_solve(n, &p, &w2, &rp, rr);
        if (QP_IS_ERROR(s)) return s;
        for (unsigned m = 0; m < n->t->nu; m++) n->J[m][j] = (rr[m] - res[m]) / h;
    }
    return QP_OK;
}

/* A state beyond stall with negative shaft power or a mean lag angle beyond STALL_LAG_MAX is
 * outside the blade model (the blades lag past any stop, the in-plane forces turn over): no trim
 * may end there. */
static bool nt_outside(const qp_forward_result *r)
{
    return !(r->power_w >= QP_C(0.0)) || !(qp_fabs(r->lag_mean_rad) <= STALL_LAG_MAX);
}

/* Thrust coefficient at collective x, the other controls as in n->o (cold solve in n->ws); a
 * state outside the blade model counts as no thrust. */
static qp_status nt_ct_at(ntrim *n, qp_real x, qp_forward_result *r, qp_real *ct)
{
    qp_forward_op p = n->o;
    p.collective_rad = x;
    qp_real res[3];
    /* cold: beyond stall the blade motion can have more than one periodic state, and a warm
     * start would make thrust depend on the path of the search */
    qp_status s = qp_forward_ws_reset(n->ws);
    if (QP_IS_ERROR(s)) return s;
    s = nt_solve(n, &p, n->ws, r, res);
    if (QP_IS_ERROR(s)) return s;
    *ct = nt_outside(r) ? -QP_HUGE : r->ct;
    return s;
}

/*
 * Past blade stall below the target (thrust falls with collective and is short of it): the
 * first maximum of thrust over collective, the other controls held, approached from below as
 * hover does (beyond it the blade motion may follow other, post-stall branches). March up in
 * 2 deg steps from x_lo until thrust falls, then golden-section search on the last 4 deg. Leaves
 * the collective of the maximum in n->o, its solution in *r and n->ws; *ct_max its CT. Worst
 * case STALL_MARCH_MAX + STALL_GOLDEN_MAX + 3 solves.
 */
static qp_status nt_max_thrust(ntrim *n, qp_real x_lo, qp_forward_result *r, qp_real *ct_max)
{
    qp_real x = x_lo, f, f_prev;
    qp_status s = nt_ct_at(n, x, r, &f_prev);
    if (QP_IS_ERROR(s)) return s;
    qp_real a = x - QP_C(2.0) * QP_DEG, b = x + QP_C(2.0) * QP_DEG;
    for (unsigned k = 0; k < STALL_MARCH_MAX; k++) {
        x += QP_C(2.0) * QP_DEG;
        s = nt_ct_at(n, x, r, &f);
        if (QP_IS_ERROR(s)) return s;
        a = x - QP_C(4.0) * QP_DEG;
        b = x;
        if (f < f_prev) break;
        f_prev = f;
    }
    const qp_real gr = QP_C(0.6180339887);
    qp_real c1 = b - gr * (b - a), c2 = a + gr * (b - a), f1, f2;
    s = nt_ct_at(n, c1, r, &f1);
    if (QP_IS_ERROR(s)) return s;
    s = nt_ct_at(n, c2, r, &f2);
    if (QP_IS_ERROR(s)) return s;
    for (unsigned k = 0; k < STALL_GOLDEN_MAX; k++) {
        if (f1 > f2) {
            b = c2;
            c2 = c1;
            f2 = f1;
            c1 = b - gr * (b - a);
            s = nt_ct_at(n, c1, r, &f1);
        } else {
            a = c1;
            c1 = c2;
            f1 = f2;
            c2 = a + gr * (b - a);
            s = nt_ct_at(n, c2, r, &f2);
        }
        if (QP_IS_ERROR(s)) return s;
    }
    n->o.collective_rad = f1 > f2 ? c1 : c2;
    return nt_ct_at(n, n->o.collective_rad, r, ct_max);
}

/*
 * Past blade stall (thrust falls with collective) or outside the blade model at the current
 * controls. Short of the target, or outside: the maximum thrust over collective, searched once;
 * when it falls short of the target the trim ends there with QP_WARN_STALL (returns true, status
 * in *st). Otherwise the collective steps back (1 deg below a reachable maximum, else 3 deg) and
 * the trim goes on (returns false).
 */
static bool nt_stalled(ntrim *n, const qp_real res[3], bool outside, bool *searched, qp_forward_result *r,
                       qp_status *st)
{
    n->ws->trim_jac_mode = 0;
    if ((res[0] < QP_C(0.0) || outside) && !*searched) {
        qp_real ct_max;
        *searched = true;
        qp_status s = nt_max_thrust(n, qp_min(n->start_collective_rad, QP_C(12.0) * QP_DEG), r, &ct_max);
        *st = s;
        if (QP_IS_ERROR(s)) return true;
        if (ct_max - n->t->ct_t <= -n->t->tol_ct) {
            /* no state of the search within the model: say so */
            *st = ct_max <= -QP_HUGE ? s | QP_WARN_STALL | QP_WARN_NOT_CONVERGED : (s & ~QP_WARN_NOT_CONVERGED) | QP_WARN_STALL;
            return true;
        }
        /* the maximum reaches the target after all: trim on its rising side */
        n->o.collective_rad -= QP_C(1.0) * QP_DEG;
        return false;
    }
    n->o.collective_rad -= QP_C(3.0) * QP_DEG;
    return false;
}

/*
 * Nested trim from the controls in n->o: Newton on the controls over converged periodic solves
 * (finite differences, then Broyden; steps bounded to 3 deg), at most NESTED_IT_MAX iterations.
 * On the stalled side of the thrust curve above the target the collective steps down 3 deg;
 * below it the maximum thrust is searched once, and returned with QP_WARN_STALL when it falls
 * short of the target. A rarely taken path with the Broyden bookkeeping in one place: longer
 * than a screen.
 */
static qp_status nt_iterate(ntrim *n, qp_forward_result *r, unsigned *iters)
{
    const trim_spec *t = n->t;
    qp_forward_ws *ws = n->ws;
    unsigned nu = t->nu, it;
    qp_real res_prev[3] = {0}, u_prev[3] = {0}, nrm_prev = QP_HUGE;
    uint8_t tag = (uint8_t)(1u + (unsigned)t->mode);
    bool have_j = ws->warm && ws->trim_jac_mode == tag, first = true, searched = false;
    if (have_j) /* a retrim starts from the previous trim's Jacobian (Broyden-updated below) */
        for (unsigned m = 0; m < nu; m++)
            for (unsigned j = 0; j < nu; j++) n->J[m][j] = ws->trim_jac[m][j];
    qp_status s, best_st = QP_OK;
    for (it = 0; it < NESTED_IT_MAX; it++) {
        qp_real res[3];
        s = nt_solve(n, &n->o, ws, r, res);
        if (QP_IS_ERROR(s)) return s;
        best_st = s;
        bool outside = nt_outside(r);
        if (!outside && qp_fabs(res[0]) < t->tol_ct && qp_fabs(res[1]) < t->tol_b && qp_fabs(res[2]) < t->tol_b) {
            *iters = it;
            return s;
        }
        if (outside) { /* a step went past stall onto a branch the blade model does not cover */
            *iters = it;
            if (nt_stalled(n, res, true, &searched, r, &s)) return s;
            have_j = false;
            first = true;
            continue;
        }
        qp_real nrm = qp_fabs(res[0]) / t->tol_ct + qp_fabs(res[1]) / t->tol_b + qp_fabs(res[2]) / t->tol_b;
        if (have_j && !first) {
            qp_real un[3] = {*nt_control(n, 0), *nt_control(n, 1), *nt_control(n, 2)};
            qp_broyden_update(nu, &n->J[0][0], 3, un, u_prev, res, res_prev);
            if (!(nrm < QP_C(0.5) * nrm_prev) || !qp_finite(nrm)) have_j = false;
        }
        /* a Broyden-updated Jacobian that says thrust falls with collective is recomputed first */
        for (unsigned pass = 0; pass < 2; pass++) {
            bool fd = !have_j;
            if (!have_j) {
                s = nt_jacobian(n, res);
                if (QP_IS_ERROR(s)) return s;
                have_j = true;
            }
            if (fd || n->J[0][0] > QP_C(0.0)) break;
            have_j = false;
        }
        for (unsigned j = 0; j < nu; j++) {
            u_prev[j] = *nt_control(n, j);
            res_prev[j] = res[j];
        }
        nrm_prev = nrm;
        first = false;
        for (unsigned m = 0; m < nu; m++)
            for (unsigned j = 0; j < nu; j++) ws->trim_jac[m][j] = n->J[m][j];
        ws->trim_jac_mode = tag;
        if (!(n->J[0][0] > QP_C(0.0))) {
            /* thrust does not rise with collective: past blade stall (Newton would climb further
             * up the stalled branch) */
            *iters = it;
            if (nt_stalled(n, res, false, &searched, r, &s)) return s;
            have_j = false;
            continue;
        }
        qp_real dx[3] = {-res[0], -res[1], -res[2]};
        if (!qp_solve_dense(nu, &n->J[0][0], 3, dx)) {
            ws->trim_jac_mode = 0;
            break;
        }
        for (unsigned m = 0; m < nu; m++) /* the solve overwrote J: the kept copy is in ws */
            for (unsigned j = 0; j < nu; j++) n->J[m][j] = ws->trim_jac[m][j];
        for (unsigned j = 0; j < nu; j++) *nt_control(n, j) += qp_clamp(dx[j], QP_C(-3.0) * QP_DEG, QP_C(3.0) * QP_DEG);
        if (qp_fabs(n->o.collective_rad) > QP_C(0.7) || qp_fabs(n->o.shaft_angle_rad) > QP_C(0.7)) break;
    }
    *iters = it;
    if (nt_outside(r)) { /* never end outside the blade model: the maximum-thrust state instead */
        qp_real ct_max;
        s = nt_max_thrust(n, qp_min(n->start_collective_rad, QP_C(12.0) * QP_DEG), r, &ct_max);
        if (QP_IS_ERROR(s)) return s;
        if (ct_max - t->ct_t <= -t->tol_ct) return s | QP_WARN_STALL | QP_WARN_NOT_CONVERGED;
    }
    return best_st | QP_WARN_NOT_CONVERGED;
}

/* The trim's request checked and its unknowns set up; *o gets the controls the trim starts from. */
static qp_status trim_setup(const qp_rotor *rotor, qp_forward_op *o, qp_trim_mode mode, qp_real thrust_n,
                            qp_real alpha_tpp_rad, const qp_forward_ws *ws, trim_spec *spec, qp_diag *diag)
{
    if (mode != QP_TRIM_THRUST && mode != QP_TRIM_WINDTUNNEL && mode != QP_TRIM_COLLECTIVE)
        return fwd_fail(diag, "mode", QP_ERR_RANGE);
    if (!qp_finite(thrust_n)) return fwd_fail(diag, "thrust_n", QP_ERR_NONFINITE);
    if (thrust_n <= QP_C(0.0) || thrust_n > QP_C(1e7)) return fwd_fail(diag, "thrust_n", QP_ERR_RANGE);
    if (!qp_finite(alpha_tpp_rad)) return fwd_fail(diag, "alpha_tpp_rad", QP_ERR_NONFINITE);
    if (qp_fabs(alpha_tpp_rad) > QP_C(0.5)) return fwd_fail(diag, "alpha_tpp_rad", QP_ERR_RANGE);
    qp_real vt = o->rotor_speed_rpm * QP_PI / QP_C(30.0) * rotor->radius_m;
    qp_real ct_t = thrust_n / (o->air.density_kg_m3 * QP_PI * rotor->radius_m * rotor->radius_m * vt * vt);
    /* unknowns and residuals: thrust trim (collective, shaft angle) -> (CT - target,
     * shaft + beta_1c - alpha_TPP); wind tunnel (collective, cyclics) -> (CT - target, beta_1c, beta_1s);
     * collective only (a tail rotor: shaft fixed, no cyclic) -> CT - target */
    unsigned nu = mode == QP_TRIM_THRUST ? 2u : mode == QP_TRIM_COLLECTIVE ? 1u : 3u;
    qp_real *u[3] = {&o->collective_rad, mode == QP_TRIM_THRUST ? &o->shaft_angle_rad : &o->cyclic_1c_rad,
                     &o->cyclic_1s_rad};
    spec->mode = mode;
    spec->nu = nu;
    for (unsigned j = 0; j < 3; j++) spec->off[j] = (size_t)((char *)u[j] - (char *)o);
    spec->ct_t = ct_t;
    spec->alpha_tpp_rad = alpha_tpp_rad;
    spec->tol_ct = QP_C(2e-4) * ct_t;
    spec->tol_b = QP_C(2e-4);
    /* a retrim starts from the shaft angle that gave the previous solution's flapping */
    if (mode == QP_TRIM_THRUST) o->shaft_angle_rad = alpha_tpp_rad - (ws->warm ? ws->beta_1c_rad : QP_C(0.0));
    return QP_OK;
}

qp_status qp_forward_trim(const qp_rotor *rotor, const qp_hub *hub, qp_forward_op *op, qp_trim_mode mode,
                          qp_real thrust_n, qp_real alpha_tpp_rad, qp_forward_ws *ws, qp_forward_result *out,
                          qp_diag *diag)
{
    if (rotor == NULL || hub == NULL || op == NULL || ws == NULL || out == NULL) return QP_ERR_NULL;
    if (mode == QP_TRIM_PRESCRIBED) return qp_forward_solve(rotor, hub, op, ws, out, diag);
    qp_status s = fwd_check_inputs(rotor, hub, op, ws, diag);
    if (s != QP_OK) return s;
    qp_forward_op o = *op;
    trim_spec spec;
    s = trim_setup(rotor, &o, mode, thrust_n, alpha_tpp_rad, ws, &spec, diag);
    if (s != QP_OK) return s;
    qp_forward_result r;
    unsigned c_revs = 0, c_iters = 0;
    bool c_done = false;
    /* A collective-only trim (the tail rotor) stays nested: one control and a two-state teeter
     * make it cheap, and the nested stall guard keeps it on the first rising branch of the thrust
     * curve, where low-Reynolds-number post-stall table data can make thrust rise again at a
     * much higher collective (a coupled step can jump the dip between the two) */
    if (mode != QP_TRIM_COLLECTIVE) s = fwd_trim_coupled(rotor, hub, &o, &spec, ws, &r, diag, &c_revs, &c_iters, &c_done);
    if (QP_IS_ERROR(s)) return s;
    if (c_done && !nt_outside(&r)) {
        r.trim_iterations = (uint16_t)c_iters;
        r.trim_solves = 1;
        r.trim_revolutions = c_revs;
        *op = o;
        *out = r;
        return s;
    }
    ntrim n;
    memset(&n, 0, sizeof n);
    n.rotor = rotor;
    n.hub = hub;
    n.t = &spec;
    n.ws = ws;
    n.diag = diag;
    n.o = *op; /* the nested trim starts again from the given controls */
    if (mode == QP_TRIM_THRUST) n.o.shaft_angle_rad = alpha_tpp_rad;
    n.start_collective_rad = n.o.collective_rad;
    n.n_revs = c_revs;
    unsigned it = 0;
    s = nt_iterate(&n, &r, &it);
    if (QP_IS_ERROR(s)) return s;
    r.trim_iterations = (uint16_t)it;
    r.trim_solves = (uint16_t)n.n_solves;
    r.trim_revolutions = n.n_revs;
    *op = n.o;
    *out = r;
    return s;
}
