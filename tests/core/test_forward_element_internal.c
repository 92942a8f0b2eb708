/* The forward blade element (white-box: fwd_revolution) against the element as it was before the
 * work on its cost (fwd_loads.c at 64cacd2, copied below): per station and azimuth step, then
 * rotated and scaled in a different order, with a cheaper ln Re and atan2, the recorded loads of
 * one revolution must stay what they were, to rounding. Hubs: articulated with and without lag
 * (CH-47 model), soft and stiff teeter (baseline 700); inflow: Drees, Pitt-Peters with moments,
 * Mangler-Squire. */
#include "qp_test.h"
#include "fwd_internal.h"
#include "fixtures.h"

#define PI_ 3.14159265358979323846

#ifdef QP_REAL_DOUBLE
#define TOL 1e-11
#else
#define TOL 1e-5 /* of each load's scale: rounding of float sums over 40 x 36 elements */
#endif

/* ---- the reference: fwd_loads.c at 64cacd2 ---- */
static qp_real ref_inflow_at(const fctx *c, unsigned i, unsigned k)
{
    qp_real r = c->rot->r[i];
    if (c->mangler) {
        qp_real s = c->ms_even[i][0];
        /* odd terms: n = 1 (both types) and n = 3 (type III), (-1)^n c_n cos(n psi) */
        qp_real cp = c->cos_psi[k];
        s += -c->ms_c1[i] * cp;
        qp_real c3 = cp * (QP_C(4.0) * cp * cp - QP_C(3.0));
        s += -c->ms_c3[i] * c3;
        /* even terms via the Chebyshev recurrence cos(n psi) */
        qp_real cnm1 = cp, cn = QP_C(2.0) * cp * cp - QP_C(1.0); /* cos psi, cos 2 psi */
        for (unsigned m = 1; m <= MS_HARMONICS / 2; m++) {
            s += c->ms_even[i][m] * cn; /* (-1)^n = +1 for even n */
            qp_real n1 = QP_C(2.0) * cp * cn - cnm1;
            qp_real n2 = QP_C(2.0) * cp * n1 - cn;
            cnm1 = n1;
            cn = n2;
        }
        return c->ms_scale * s;
    }
    return c->lambda0 * (QP_C(1.0) + c->kx * r * c->cos_psi[k] + c->ky * r * c->sin_psi[k]) +
           r * (c->l1s * c->sin_psi[k] + c->l1c * c->cos_psi[k]);
}

/* Spanwise force integrals of one blade: R int F dr and R^2 int F r dr (N, N m). */
typedef struct {
    qp_real fz, fzr, fr, frr, fx, fxr;
    qp_real mp; /* aerodynamic pitching moment about the quarter-chord line (N m, nose up +) */
} ref_blade_int;

/* Blade loads at azimuth index k (cos/sin of the blade's azimuth given) for flap angle beta
 * (total), flap rate, lag angle and rate. e_fl: hinge of the flap rate term. Records hub loads
 * (weight per azimuth step) when rec. */
static void ref_blade_loads(fctx *c, qp_real cp, qp_real sp, unsigned k, qp_real beta, qp_real dbeta, qp_real zeta,
                        qp_real dzeta, qp_real e_fl, ref_blade_int *bi, bool rec, qp_real weight)
{
    const qp_rotor *rot = c->rot;
    const qp_forward_op *op = c->op;
    qp_real e_ll = c->hub->def.lag_hinge_r;
    qp_real R = rot->radius_m, q = QP_C(0.5) * c->rho * c->vt * c->vt;
    qp_real cb = qp_cos(beta), sb = qp_sin(beta), cz = qp_cos(zeta), sz = qp_sin(zeta);
    qp_real theta_c = op->collective_rad + op->cyclic_1c_rad * cp + op->cyclic_1s_rad * sp;
    ref_blade_int t = {0, 0, 0, 0, 0, 0, 0};
    for (unsigned i = 0; i < rot->n; i++) {
        qp_real r = rot->r[i], dr = rot->dr[i], ch = rot->chord_m[i];
        qp_real lam = ref_inflow_at(c, i, k);
        qp_real up = c->mu_z + lam + (r - e_fl) * dbeta + c->mu_x * beta * cp;
        qp_real ut = r + c->mu_x * sp - (r - e_ll) * dzeta;
        qp_real phi = qp_atan2_fast(up, ut);
        qp_real u2 = up * up + ut * ut, u = qp_sqrt(u2);
        qp_coeffs co;
        qp_status s = qp_airfoil_coeffs(rot->airfoil[i], theta_c + rot->twist_rad[i] - phi,
                                        c->rho * c->vt * u * ch / op->air.viscosity_pa_s,
                                        c->vt * u / op->air.speed_of_sound_m_s, &op->aero, &co);
        if (QP_IS_ERROR(s)) {
            c->st = s;
            co.cl = QP_C(0.0);
            co.cd = QP_C(0.0);
            co.cm = QP_C(0.0);
        } else if (rec) {
            c->st |= s;
        }
        /* sin and cos of phi = atan2(U_P, U_T) without trigonometry */
        qp_real sph = u > QP_C(0.0) ? up / u : QP_C(0.0), cph = u > QP_C(0.0) ? ut / u : QP_C(1.0);
        qp_real cx = co.cl * sph + co.cd * cph, czz = (co.cl * cph - co.cd * sph) * c->ftip[i];
        qp_real cfx = cz * cb * cx - sb * sz * czz;
        qp_real cfr = -sz * cb * cx - sb * cz * czz;
        qp_real cfz = cb * czz;
        qp_real fq = q * u2 * ch * dr; /* N per unit coefficient over the annulus / R */
        if (c->grid_blade) {
            qp_forward_section *g = &c->grid->s[k][i];
            g->lambda_i = lam;
            g->ut = ut;
            g->up = up;
            g->alpha_rad = theta_c + rot->twist_rad[i] - phi;
            g->mach = c->vt * u / op->air.speed_of_sound_m_s;
            g->cl = co.cl;
            g->cd = co.cd;
            g->thrust_n_m = q * u2 * ch * cfz;
        }
        t.fz += fq * cfz;
        t.fzr += fq * cfz * r;
        t.fr += fq * cfr;
        t.frr += fq * cfr * r;
        t.fx += fq * cfx;
        t.fxr += fq * cfx * r;
        t.mp += fq * ch * co.cm;
        if (rec) {
            qp_real sg = rot->sigma[i] * QP_C(0.5) * u2 * dr * weight; /* sigma/2 U^2 dr per step */
            c->ct += sg * cfz;
            c->ch += sg * (cfx * sp + cfr * cp);
            c->cy += sg * (-cfx * cp + cfr * sp);
            c->cq += sg * cfx * r;
            c->cmx += sg * cfz * r * sp;
            c->cmy += sg * cfz * r * cp;
            c->cpi_ind += sg * cfz * lam;
            c->cpo += sg * co.cd * cph * r;
            c->phi_sum[i] += phi * weight;
            c->dct_r[i] += sg * cfz / dr;
        }
    }
    bi->fz = t.fz * R;
    bi->fr = t.fr * R;
    bi->fx = t.fx * R;
    bi->fzr = t.fzr * R * R;
    bi->frr = t.frr * R * R;
    bi->fxr = t.fxr * R * R;
    bi->mp = t.mp * R;
}

/* dx/dpsi for the hub kind. x: articulated {b, b*, z, z*}; teeter stiff {bT, bT*};
 * teeter soft {bT, bT*, z1, z1*, z2, z2*}. */
static void ref_derivs(fctx *c, unsigned k, qp_real cp, qp_real sp, const qp_real *x, qp_real *dx, bool rec)
{
    const qp_hub *h = c->hub;
    const qp_hub_def *hd = &h->def;
    qp_real w2 = c->omega * c->omega, R = c->rot->radius_m;
    qp_real wgt = QP_C(1.0) / (qp_real)c->n_psi;
    qp_real el = hd->lag_hinge_r;
    ref_blade_int b1, b2;
    if (hd->kind == QP_HUB_ARTICULATED) {
        /* one blade stands for all: the blades are identical and equally spaced */
        qp_real e = hd->flap_hinge_r;
        qp_real zl = hd->no_lag ? QP_C(0.0) : x[2], dzl = hd->no_lag ? QP_C(0.0) : x[3];
        c->grid_blade = rec && c->grid != NULL;
        ref_blade_loads(c, cp, sp, k, x[0], x[1], zl, dzl, e, &b1, rec, wgt);
        c->grid_blade = false;
        qp_real mf = (b1.fzr - e * R * b1.fz) - x[0] * (b1.frr - e * R * b1.fr);
        qp_real ml = (b1.fxr - el * R * b1.fx) - zl * (b1.frr - el * R * b1.fr);
        dx[0] = x[1];
        dx[1] = -c->nu_b2 * x[0] + QP_C(2.0) * (h->i_cor_kg_m2 / h->i_b_kg_m2) * x[0] * dzl +
                hd->flap_spring_nm_rad / (h->i_b_kg_m2 * w2) * hd->precone_rad + mf / (h->i_b_kg_m2 * w2);
        if (!hd->no_lag) {
            dx[2] = x[3];
            dx[3] = -h->nu_z2 * x[2] - QP_C(2.0) * (h->i_cor_kg_m2 / h->i_z_kg_m2) * x[0] * x[1] -
                    hd->lag_damper_nms_rad / (h->i_z_kg_m2 * c->omega) * x[3] + ml / (h->i_z_kg_m2 * w2);
        }
        if (rec) {
            c->beta_h[k] = x[0];
            c->zeta_sum += zl * wgt;
            c->lag_moment_h[k] = ml;
            c->pitch_moment_h[k] = b1.mp;
        }
        return;
    }
    /* teetering: blade 1 at psi, blade 2 at psi + pi; beta_1 = beta_p + bT, beta_2 = beta_p - bT */
    bool soft = hd->kind == QP_HUB_TEETER_SOFT;
    qp_real bp = hd->precone_rad, eus = hd->undersling_r, bt = x[0], dbt = x[1];
    qp_real z1 = soft ? x[2] : QP_C(0.0), dz1 = soft ? x[3] : QP_C(0.0);
    qp_real z2 = soft ? x[4] : QP_C(0.0), dz2 = soft ? x[5] : QP_C(0.0);
    unsigned k2 = (k + c->n_psi / 2) % c->n_psi;
    c->grid_blade = rec && c->grid != NULL;
    ref_blade_loads(c, cp, sp, k, bp + bt, dbt, z1, dz1, QP_C(0.0), &b1, rec, QP_C(0.5) * wgt);
    c->grid_blade = false;
    ref_blade_loads(c, -cp, -sp, k2, bp - bt, -dbt, z2, dz2, QP_C(0.0), &b2, rec, QP_C(0.5) * wgt);
    qp_real eR = eus * R;
    qp_real mt = (b1.fzr - (bp * b1.fzr - eR * b1.fz) * bt) - (b2.fzr + (bp * b2.fzr - eR * b2.fz) * bt) -
                 ((bt + bp) * b1.frr - eR * b1.fr) + ((bt - bp) * b2.frr + eR * b2.fr);
    dx[0] = dbt;
    dx[1] = -c->nu_bt2 * bt + QP_C(2.0) * (h->i_cor1_kg_m2 / h->i_bt_kg_m2) * bt * (dz1 + dz2) +
            QP_C(2.0) * (h->i_cor2_kg_m2 / h->i_bt_kg_m2) * (dz1 - dz2) + mt / (h->i_bt_kg_m2 * w2);
    if (soft) {
        for (int b = 0; b < 2; b++) {
            const ref_blade_int *bb = b ? &b2 : &b1;
            qp_real z = b ? z2 : z1, dz = b ? dz2 : dz1, btb = b ? -bt : bt, dbtb = b ? -dbt : dbt;
            qp_real ml = (bb->fxr - el * R * bb->fx) - z * (bb->frr - el * R * bb->fr);
            /* nu_z^2 = (1/I_z)[e_ll S - int m (r - e_ll)(2 bp r - e_us) bT]: the second part is of
             * second order in the small angles and is dropped. */
            dx[2 + 2 * b] = dz;
            dx[3 + 2 * b] = -h->nu_z2 * z - QP_C(2.0) * ((h->i_cor1_kg_m2 * btb + h->i_cor2_kg_m2) / h->i_z_kg_m2) * dbtb -
                            hd->lag_damper_nms_rad / (h->i_z_kg_m2 * c->omega) * dz + ml / (h->i_z_kg_m2 * w2);
            if (rec && b == 0) c->lag_moment_h[k] = ml;
        }
    }
    if (rec) {
        c->beta_h[k] = bp + bt;
        c->zeta_sum += z1 * wgt;
        c->pitch_moment_h[k] = b1.mp;
        if (!soft) c->lag_moment_h[k] = QP_C(0.0);
    }
}

/* One revolution from x0 (psi = 0 to 2 pi): Heun start, then second-order Adams-Bashforth. */
static void ref_revolution(fctx *c, const qp_real *x0, qp_real *x1, bool rec)
{
    unsigned n = c->n_psi, ns = c->n_state;
    qp_real dpsi = QP_C(2.0) * QP_PI / (qp_real)n;
    qp_real x[MAX_STATE], f0[MAX_STATE], fprev[MAX_STATE], xp[MAX_STATE], fp[MAX_STATE];
    for (unsigned j = 0; j < ns; j++) x[j] = x0[j];
    c->record = rec;
    for (unsigned k = 0; k < n; k++) {
        ref_derivs(c, k, c->cos_psi[k], c->sin_psi[k], x, f0, rec);
        if (k == 0) {
            for (unsigned j = 0; j < ns; j++) xp[j] = x[j] + dpsi * f0[j];
            ref_derivs(c, 1 % n, c->cos_psi[1 % n], c->sin_psi[1 % n], xp, fp, false);
            for (unsigned j = 0; j < ns; j++) x[j] += QP_C(0.5) * dpsi * (f0[j] + fp[j]);
        } else {
            for (unsigned j = 0; j < ns; j++) x[j] += dpsi * (QP_C(1.5) * f0[j] - QP_C(0.5) * fprev[j]);
        }
        for (unsigned j = 0; j < ns; j++) fprev[j] = f0[j];
    }
    for (unsigned j = 0; j < ns; j++) x1[j] = x[j];
}

/* ---- the comparison ---- */

/* One recorded revolution of c from x0 at mean inflow l0, by fwd or by the reference. */
static void one_rev(fctx *c, const qp_real *x0, qp_real l0, bool ref, qp_real *x1)
{
    qp_real w1 = 0.5f;
    c->lambda0 = l0;
    CHECK(!QP_IS_ERROR(fwd_set_inflow(c, QP_C(0.008), QP_C(0.0002), QP_C(-0.0001), c->mangler ? c->dct_r : NULL, &w1)));
    c->ct = c->ch = c->cy = c->cq = c->cmx = c->cmy = c->cpi_ind = c->cpo = c->zeta_sum = QP_C(0.0);
    for (unsigned i = 0; i < c->rot->n; i++) c->phi_sum[i] = QP_C(0.0);
    c->st = QP_OK;
    if (ref) ref_revolution(c, x0, x1, true);
    else fwd_revolution(c, x0, x1, true);
}

static double rel(double a, double b, double scale) { return fabs(a - b) / fmax(fabs(scale), 1e-30); }

static double compare_case(const fx_rotor *rf, qp_hub_kind kind, bool no_lag, qp_inflow_model inflow, double v)
{
    qp_rotor rot;
    qp_hub hub;
    qp_diag d = {0};
    qp_hub_def hd = rf->hub;
    hd.kind = kind;
    hd.no_lag = no_lag;
    CHECK(qp_rotor_init(&rf->def, &rot, &d) == QP_OK);
    CHECK(qp_hub_init(&hd, &rot, &hub, &d) == QP_OK);
    qp_forward_op op;
    memset(&op, 0, sizeof op);
    op.rotor_speed_rpm = rf->op.rotor_speed_rpm;
    op.air = rf->op.air;
    op.tip_loss = true;
    op.inflow = inflow;
    op.n_azimuth = 36;
    op.speed_m_s = (qp_real)v;
    op.shaft_angle_rad = QP_C(-0.05);
    op.collective_rad = QP_C(0.14);
    op.cyclic_1c_rad = QP_C(0.01);
    op.cyclic_1s_rad = QP_C(-0.03);
    static fctx a, b; /* large: not on the stack */
    static qp_forward_ws ws;
    CHECK(qp_forward_ws_reset(&ws) == QP_OK);
    CHECK(fwd_ctx_init(&a, &rot, &hub, &op, &d) == QP_OK);
    fwd_ctx_controls(&a, &op);
    fwd_ctx_attach(&a, &ws);
    for (unsigned i = 0; i < rot.n; i++) a.dct_r[i] = QP_C(0.01) * rot.r[i]; /* Mangler-Squire's fit reads it */
    b = a;
    const qp_real x0[MAX_STATE] = {QP_C(0.05), QP_C(0.01), QP_C(0.02), QP_C(-0.003), QP_C(0.01), QP_C(0.002)};
    qp_real xa[MAX_STATE], xb[MAX_STATE];
    one_rev(&a, x0, QP_C(0.03), false, xa);
    one_rev(&b, x0, QP_C(0.03), true, xb);
    CHECK(a.st == b.st && !QP_IS_ERROR(a.st));
    double ct = fabs((double)b.ct), w = 0;
    const qp_real ga[8] = {a.ct, a.ch, a.cy, a.cq, a.cmx, a.cmy, a.cpi_ind, a.cpo};
    const qp_real gb[8] = {b.ct, b.ch, b.cy, b.cq, b.cmx, b.cmy, b.cpi_ind, b.cpo};
    for (int j = 0; j < 8; j++) w = fmax(w, rel(ga[j], gb[j], j < 6 ? ct : fabs((double)gb[j])));
    for (unsigned j = 0; j < a.n_state; j++) w = fmax(w, rel(xa[j], xb[j], 1.0));
    double mmax = 0, lmax = 0, pmax = 0;
    for (unsigned k = 0; k < a.n_psi; k++) {
        mmax = fmax(mmax, fabs((double)b.beta_h[k]));
        lmax = fmax(lmax, fabs((double)b.lag_moment_h[k]));
        pmax = fmax(pmax, fabs((double)b.pitch_moment_h[k]));
    }
    for (unsigned k = 0; k < a.n_psi; k++) {
        w = fmax(w, rel(a.beta_h[k], b.beta_h[k], mmax));
        w = fmax(w, rel(a.lag_moment_h[k], b.lag_moment_h[k], lmax));
        w = fmax(w, rel(a.pitch_moment_h[k], b.pitch_moment_h[k], pmax));
    }
    for (unsigned i = 0; i < rot.n; i++) {
        w = fmax(w, rel(a.phi_sum[i], b.phi_sum[i], fmax(fabs((double)b.phi_sum[i]), 0.01))); /* the settled-loads scale */
        if (inflow == QP_INFLOW_MANGLER_SQUIRE) w = fmax(w, rel(a.dct_r[i], b.dct_r[i], ct));
    }
    w = fmax(w, rel(a.zeta_sum, b.zeta_sum, fmax(fabs((double)b.zeta_sum), 1e-3)));
    return w;
}

static void test_revolution_equals_reference(void)
{
    fx_rotor ch, bl;
    fx_ch47_model(&ch);
    fx_baseline_700(&bl);
    const qp_inflow_model inflows[3] = {QP_INFLOW_DREES, QP_INFLOW_PITT_PETERS_MOMENTS, QP_INFLOW_MANGLER_SQUIRE};
    double worst = 0;
    int n = 0;
    for (int m = 0; m < 3; m++)
        for (int s = 0; s < 2; s++) {
            double v = s ? 30.0 : 10.0;
            worst = fmax(worst, compare_case(&ch, QP_HUB_ARTICULATED, false, inflows[m], v));
            worst = fmax(worst, compare_case(&ch, QP_HUB_ARTICULATED, true, inflows[m], v));
            worst = fmax(worst, compare_case(&bl, QP_HUB_TEETER_SOFT, false, inflows[m], v));
            worst = fmax(worst, compare_case(&bl, QP_HUB_TEETER_STIFF, false, inflows[m], v));
            n += 4;
        }
    printf("  %d revolutions: largest difference %.2e of each load's scale (tolerance %.0e)\n", n, worst, TOL);
    CHECK(worst <= TOL);
}

/* The element's atan2 without special-case tests against double-precision atan2 (the bound of
 * test_math_internal's qp_atan2_fast, 3e-7 rad): every octant, magnitudes 1e-30 to 1e30; and
 * (+-0, +-0) gives +-0 (float builds) where the checked form would call atan2f. */
static void test_atan2_finite(void)
{
    double worst = 0;
    for (int k = 0; k < 20000; k++) {
        double a = -PI_ + 2 * PI_ * (k + 0.37) / 20000;
        for (int e = -30; e <= 30; e += 10) {
            double m = pow(10.0, e);
            qp_real y = (qp_real)(m * sin(a)), x = (qp_real)(m * cos(a));
            double d = fabs((double)qp_atan2_fast_finite(y, x) - atan2((double)y, (double)x));
            if (d > PI_) d = fabs(d - 2 * PI_); /* +-pi seam */
            worst = fmax(worst, d);
        }
    }
    printf("  atan2 without the tests: largest error %.2e rad\n", worst);
    CHECK(worst < 3e-7);
    CHECK(qp_atan2_fast_finite(QP_C(0.0), QP_C(0.0)) == QP_C(0.0));
#ifndef QP_REAL_DOUBLE
    CHECK(qp_atan2_fast_finite(QP_C(0.0), -QP_C(0.0)) == QP_C(0.0)); /* double builds: atan2, pi */
#endif
}

int main(void)
{
    QT_RUN(test_revolution_equals_reference);
    QT_RUN(test_atan2_finite);
    return qt_done();
}
