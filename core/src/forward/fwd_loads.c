/* Forward flight: blade section loads, the blade equations of motion and the azimuth integrator. */
#include "fwd_internal.h"

/* Mangler-Squire's inflow at station i for the azimuth whose cos(n psi) are in cn[0..MS_HARMONICS]. */
static qp_real inflow_mangler(const fctx *c, unsigned i, const qp_real *cn)
{
    qp_real s = c->ms_even[i][0];
    /* odd terms: n = 1 (both types) and n = 3 (type III), (-1)^n c_n cos(n psi) */
    s += -c->ms_c1[i] * cn[1];
    s += -c->ms_c3[i] * cn[3];
    for (unsigned m = 1; m <= MS_HARMONICS / 2; m++) s += c->ms_even[i][m] * cn[2 * m]; /* (-1)^n = +1 */
    return c->ms_scale * s;
}

/* Spanwise force integrals of one blade: R int F dr and R^2 int F r dr (N, N m). */
typedef struct {
    qp_real fz, fzr, fr, frr, fx, fxr;
    qp_real mp; /* aerodynamic pitching moment about the quarter-chord line (N m, nose up +) */
} blade_int;

/* The blade-1 section grid of a recorded step (qp_forward_sections_eval). */
static void record_section(fctx *c, unsigned k, unsigned i, qp_real lam, qp_real ut, qp_real up, qp_real alpha,
                           qp_real u, qp_real u2, const qp_coeffs *co, qp_real cfz)
{
    qp_forward_section *g = &c->grid->s[k][i];
    g->lambda_i = lam;
    g->ut = ut;
    g->up = up;
    g->alpha_rad = alpha;
    g->mach = c->mach_per_u * u;
    g->cl = co->cl;
    g->cd = co->cd;
    g->thrust_n_m = c->fq_per_u2[i] / c->rot->dr[i] * u2 * cfz;
}

/*
 * Blade loads at azimuth index k (cos/sin of the blade's azimuth given) for flap angle beta
 * (total), flap rate, lag angle and rate. e_fl: hinge of the flap rate term. Records hub loads
 * (weight per azimuth step) when rec. The inner loop runs once per blade element and azimuth
 * step, the solver's unit of work: everything that does not change along the span is taken out
 * of it (the inflow and U_P, U_T are linear in r for the linear inflow models), and the recorded
 * hub coefficients follow from the span integrals, since sigma_i / (2 q c_i) = Nb / (2 pi R q)
 * is the same at every station (qp_rotor_init's sigma): CT = Nb w / (2 pi R q) sum fq C_Fz, etc.
 * Longer than a screen: the loop reads best whole, and pieces of it called from it would cost
 * the registers its sums live in.
 */
static void blade_loads(fctx *c, qp_real cp, qp_real sp, unsigned k, qp_real beta, qp_real dbeta, qp_real zeta,
                        qp_real dzeta, qp_real e_fl, blade_int *bi, bool rec, qp_real weight)
{
    const qp_rotor *rot = c->rot;
    const qp_forward_op *op = c->op;
    const qp_airfoil_options *aero = &op->aero;
    const unsigned n = rot->n;
    const qp_real e_ll = c->hub->def.lag_hinge_r, R = rot->radius_m;
    qp_real cb = qp_cos(beta), sb = qp_sin(beta), cz = qp_cos(zeta), sz = qp_sin(zeta);
    qp_real czcb = cz * cb, sbsz = sb * sz, szcb = sz * cb, sbcz = sb * cz;
    qp_real theta_c = op->collective_rad + op->cyclic_1c_rad * cp + op->cyclic_1s_rad * sp;
    /* U_P = up0 + lam + dbeta r, U_T = ut0 + ut1 r. Linear inflow models: lam = lam0 + lam1 r,
     * folded into U_P; Mangler-Squire: lam from lam_ms (lam0 = lam1 = 0). */
    const bool ms = c->mangler;
    qp_real lam0 = ms ? QP_C(0.0) : c->lambda0;
    qp_real lam1 = ms ? QP_C(0.0) : c->lambda0 * (c->kx * cp + c->ky * sp) + c->l1s * sp + c->l1c * cp;
    qp_real upa = c->mu_z + c->mu_x * beta * cp - e_fl * dbeta + lam0, upb = dbeta + lam1;
    qp_real ut0 = c->mu_x * sp + e_ll * dzeta, ut1 = QP_C(1.0) - dzeta;
    qp_real lam_ms[QP_MAX_STATIONS];
    if (ms) {
        qp_real cn[MS_HARMONICS + 1]; /* cos(n psi) by the Chebyshev recurrence, once per azimuth */
        cn[0] = QP_C(1.0);
        cn[1] = cp;
        for (unsigned m = 2; m <= MS_HARMONICS; m++) cn[m] = QP_C(2.0) * cp * cn[m - 1] - cn[m - 2];
        for (unsigned i = 0; i < n; i++) lam_ms[i] = inflow_mangler(c, i, cn);
    }
    const qp_real mpu = c->mach_per_u;
    /* The flap and lag rotation of (C_x, C_z) is the same at every station: sum fq C_x and
     * fq C_z (and their moments in r) along the span, rotate once after. */
    qp_real sx = 0, sz_ = 0, sxr = 0, szr = 0, mp = 0, s_ind = 0, s_po = 0;
    qp_status warn = QP_OK, err = QP_OK;
    const qp_real kw = c->sg_per_fq * weight; /* sigma/2 U^2 dr per step = kw fq */
    const qp_real kwcb = kw * cb;
    for (unsigned i = 0; i < n; i++) {
        qp_real r = rot->r[i];
        qp_real up = upa + upb * r;
        if (ms) up += lam_ms[i];
        qp_real ut = ut0 + ut1 * r;
        qp_real phi = qp_atan2_fast_finite(up, ut);
        qp_real u2 = up * up + ut * ut, u = qp_sqrt(u2);
        qp_real alpha = theta_c + rot->twist_rad[i] - phi;
        qp_coeffs co;
        const qp_airfoil_table *tab = rot->airfoil[i];
        qp_real re = c->re_per_u[i] * u, mach = mpu * u;
        qp_real lre = qp_airfoil_ln_re_fast(re);
        qp_status s = c->plain[i] ? qp_airfoil_lookup_plain(tab, alpha, re, lre, mach, aero, &c->hint[i], &co)
                                  : qp_airfoil_coeffs_general(tab, alpha, re, lre, mach, aero, &c->hint[i], &co);
        if (s != QP_OK) {
            if (QP_IS_ERROR(s)) {
                err = s;
                co.cl = co.cd = co.cm = QP_C(0.0);
            } else {
                warn |= s;
            }
        }
        /* sin and cos of phi = atan2(U_P, U_T) without trigonometry (at U = 0 every load below
         * is zero, whatever they are) */
        qp_real iu = QP_C(1.0) / qp_max(u, QP_C(1e-30));
        qp_real sph = up * iu, cph = ut * iu;
        qp_real dc = co.cd * cph; /* profile drag's in-plane part: also the profile power's */
        qp_real cx = co.cl * sph + dc, czz = (co.cl * cph - co.cd * sph) * c->ftip[i];
        qp_real fq = c->fq_per_u2[i] * u2; /* N per unit coefficient over the annulus / R */
        qp_real fqx = fq * cx, fqz = fq * czz;
        sx += fqx;
        sz_ += fqz;
        sxr += fqx * r;
        szr += fqz * r;
        mp += fq * rot->chord_m[i] * co.cm;
        if (rec) {
            s_po += fq * dc * r;
            c->phi_sum[i] += phi * weight;
            if (ms) { /* only Mangler-Squire reads the thrust distribution */
                s_ind += fqz * lam_ms[i];
                c->dct_r[i] += kwcb * fqz * c->inv_dr[i];
            }
            if (c->grid_blade)
                record_section(c, k, i, lam0 + lam1 * r + (ms ? lam_ms[i] : QP_C(0.0)), ut, up, alpha, u, u2, &co, cb * czz);
        }
    }
    qp_real fz = cb * sz_, fzr = cb * szr;
    qp_real fx = czcb * sx - sbsz * sz_, fxr = czcb * sxr - sbsz * szr;
    qp_real fr = -szcb * sx - sbcz * sz_, frr = -szcb * sxr - sbcz * szr;
    if (err != QP_OK) c->st = err;
    else if (rec && !QP_IS_ERROR(c->st)) c->st |= warn;
    if (rec) {
        c->ct += kw * fz;
        c->ch += kw * (fx * sp + fr * cp);
        c->cy += kw * (-fx * cp + fr * sp);
        c->cq += kw * fxr;
        c->cmx += kw * fzr * sp;
        c->cmy += kw * fzr * cp;
        c->cpi_ind += kw * (cb * s_ind + lam0 * fz + lam1 * fzr); /* sum fq C_Fz lam */
        c->cpo += kw * s_po;
    }
    bi->fz = fz * R;
    bi->fr = fr * R;
    bi->fx = fx * R;
    bi->fzr = fzr * R * R;
    bi->frr = frr * R * R;
    bi->fxr = fxr * R * R;
    bi->mp = mp * R;
}

/* dx/dpsi for the hub kind. x: articulated {b, b*, z, z*}; teeter stiff {bT, bT*};
 * teeter soft {bT, bT*, z1, z1*, z2, z2*}. */
static void derivs(fctx *c, unsigned k, qp_real cp, qp_real sp, const qp_real *x, qp_real *dx, bool rec)
{
    const qp_hub *h = c->hub;
    const qp_hub_def *hd = &h->def;
    qp_real w2 = c->omega * c->omega, R = c->rot->radius_m;
    qp_real wgt = QP_C(1.0) / (qp_real)c->n_psi;
    qp_real el = hd->lag_hinge_r;
    blade_int b1, b2;
    if (hd->kind == QP_HUB_ARTICULATED) {
        /* one blade stands for all: the blades are identical and equally spaced */
        qp_real e = hd->flap_hinge_r;
        qp_real zl = hd->no_lag ? QP_C(0.0) : x[2], dzl = hd->no_lag ? QP_C(0.0) : x[3];
        c->grid_blade = rec && c->grid != NULL;
        blade_loads(c, cp, sp, k, x[0], x[1], zl, dzl, e, &b1, rec, wgt);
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
    blade_loads(c, cp, sp, k, bp + bt, dbt, z1, dz1, QP_C(0.0), &b1, rec, QP_C(0.5) * wgt);
    c->grid_blade = false;
    blade_loads(c, -cp, -sp, k2, bp - bt, -dbt, z2, dz2, QP_C(0.0), &b2, rec, QP_C(0.5) * wgt);
    qp_real eR = eus * R;
    qp_real mt = (b1.fzr - (bp * b1.fzr - eR * b1.fz) * bt) - (b2.fzr + (bp * b2.fzr - eR * b2.fz) * bt) -
                 ((bt + bp) * b1.frr - eR * b1.fr) + ((bt - bp) * b2.frr + eR * b2.fr);
    dx[0] = dbt;
    dx[1] = -c->nu_bt2 * bt + QP_C(2.0) * (h->i_cor1_kg_m2 / h->i_bt_kg_m2) * bt * (dz1 + dz2) +
            QP_C(2.0) * (h->i_cor2_kg_m2 / h->i_bt_kg_m2) * (dz1 - dz2) + mt / (h->i_bt_kg_m2 * w2);
    if (soft) {
        for (int b = 0; b < 2; b++) {
            const blade_int *bb = b ? &b2 : &b1;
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
void fwd_revolution(fctx *c, const qp_real *x0, qp_real *x1, bool rec)
{
    unsigned n = c->n_psi, ns = c->n_state;
    qp_real dpsi = QP_C(2.0) * QP_PI / (qp_real)n;
    qp_real x[MAX_STATE], f0[MAX_STATE], fprev[MAX_STATE], xp[MAX_STATE], fp[MAX_STATE];
    for (unsigned j = 0; j < ns; j++) x[j] = x0[j];
    c->record = rec;
    for (unsigned k = 0; k < n; k++) {
        derivs(c, k, c->cos_psi[k], c->sin_psi[k], x, f0, rec);
        if (k == 0) {
            for (unsigned j = 0; j < ns; j++) xp[j] = x[j] + dpsi * f0[j];
            derivs(c, 1 % n, c->cos_psi[1 % n], c->sin_psi[1 % n], xp, fp, false);
            for (unsigned j = 0; j < ns; j++) x[j] += QP_C(0.5) * dpsi * (f0[j] + fp[j]);
        } else {
            for (unsigned j = 0; j < ns; j++) x[j] += dpsi * (QP_C(1.5) * f0[j] - QP_C(0.5) * fprev[j]);
        }
        for (unsigned j = 0; j < ns; j++) fprev[j] = f0[j];
    }
    for (unsigned j = 0; j < ns; j++) x1[j] = x[j];
}
