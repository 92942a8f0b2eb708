/* Forward flight: blade element theory in azimuth with rigid flap/lag blade dynamics. */
#include "qp_forward.h"
#include "qp_math.h"
#include "qp_root.h"

#include <string.h>

#define MAX_STATE 6
#define SHOOT_MAX 6      /* Newton shooting iterations per inflow iteration */
#define INFLOW_MAX 12    /* secant iterations on the momentum residual */
#define MS_HARMONICS 14  /* Mangler-Squire: even harmonics up to n = 14 (truncation below 0.6 % of the mean inflow to r = 0.95) */

#ifdef QP_REAL_DOUBLE
#define SHOOT_TOL QP_C(1e-8)
#define INFLOW_TOL QP_C(1e-9)
#else
#define SHOOT_TOL QP_C(2e-5)
#define INFLOW_TOL QP_C(5e-6)
#endif

static qp_status fail(qp_diag *d, const char *field, qp_status s)
{
    if (d) d->field = field;
    return s;
}

/* int_{a}^{1} m(r) g(r) dr by Simpson (128 intervals), m = m0 + m1 r. */
typedef qp_real (*weight_fn)(qp_real r, const qp_real *p);

static qp_real integrate(const qp_hub_def *h, qp_real a, weight_fn g, const qp_real *p)
{
    const unsigned n = 128;
    qp_real s = QP_C(0.0), dr = (QP_C(1.0) - a) / (qp_real)n;
    for (unsigned k = 0; k <= n; k++) {
        qp_real r = a + dr * (qp_real)k;
        qp_real w = (k == 0 || k == n) ? QP_C(1.0) : ((k & 1u) ? QP_C(4.0) : QP_C(2.0));
        s += w * (h->mass_m0_kg_m + h->mass_m1_kg_m * r) * g(r, p);
    }
    return s * dr / QP_C(3.0);
}

static qp_real g_one(qp_real r, const qp_real *p) { (void)r; (void)p; return QP_C(1.0); }
static qp_real g_lin(qp_real r, const qp_real *p) { return r - p[0]; }
static qp_real g_sq(qp_real r, const qp_real *p) { return (r - p[0]) * (r - p[0]); }
static qp_real g_prod(qp_real r, const qp_real *p) { return (r - p[0]) * (r - p[1]); }
static qp_real g_teeter(qp_real r, const qp_real *p)
{
    return r * r + p[0] * p[0] - QP_C(2.0) * p[1] * p[0] * r; /* r^2 + e_us^2 - 2 beta_p e_us r */
}
static qp_real g_teeter_nu(qp_real r, const qp_real *p)
{
    return QP_C(-2.0) * p[0] * p[0] + QP_C(4.0) * p[1] * p[0] * r;
}
static qp_real g_cor1(qp_real r, const qp_real *p) { return r * (r - p[0]); }
static qp_real g_cor2(qp_real r, const qp_real *p) { return (r - p[0]) * (p[1] * r - p[2]); }

qp_status qp_hub_init(const qp_hub_def *def, const qp_rotor *rotor, qp_hub *hub, qp_diag *d)
{
    if (def == NULL || rotor == NULL || hub == NULL) return QP_ERR_NULL;
    if (def->kind != QP_HUB_ARTICULATED && def->kind != QP_HUB_TEETER_SOFT && def->kind != QP_HUB_TEETER_STIFF)
        return fail(d, "hub.kind", QP_ERR_CONFIG);
    const qp_real *f[8] = {&def->flap_hinge_r, &def->lag_hinge_r, &def->mass_m0_kg_m, &def->mass_m1_kg_m,
                           &def->flap_spring_nm_rad, &def->lag_damper_nms_rad, &def->precone_rad, &def->undersling_r};
    const char *names[8] = {"hub.flap_hinge_r", "hub.lag_hinge_r", "hub.mass_m0_kg_m", "hub.mass_m1_kg_m",
                            "hub.flap_spring_nm_rad", "hub.lag_damper_nms_rad", "hub.precone_rad", "hub.undersling_r"};
    for (int i = 0; i < 8; i++)
        if (!qp_finite(*f[i])) return fail(d, names[i], QP_ERR_NONFINITE);
    if (def->flap_hinge_r < QP_C(0.0) || def->flap_hinge_r > QP_C(0.3)) return fail(d, "hub.flap_hinge_r", QP_ERR_CONFIG);
    if (def->lag_hinge_r < QP_C(0.0) || def->lag_hinge_r > QP_C(0.3)) return fail(d, "hub.lag_hinge_r", QP_ERR_CONFIG);
    if (def->flap_spring_nm_rad < QP_C(0.0)) return fail(d, "hub.flap_spring_nm_rad", QP_ERR_CONFIG);
    if (def->lag_damper_nms_rad < QP_C(0.0)) return fail(d, "hub.lag_damper_nms_rad", QP_ERR_CONFIG);
    if (qp_fabs(def->precone_rad) > QP_C(0.2)) return fail(d, "hub.precone_rad", QP_ERR_CONFIG);
    if (qp_fabs(def->undersling_r) > QP_C(0.1)) return fail(d, "hub.undersling_r", QP_ERR_CONFIG);
    qp_hub h;
    memset(&h, 0, sizeof h);
    h.def = *def;
    qp_real R = rotor->radius_m, R3 = R * R * R;
    bool teeter = def->kind != QP_HUB_ARTICULATED;
    qp_real rm = teeter ? QP_C(0.0) : def->flap_hinge_r;
    /* mass per length must be positive along the blade */
    if (def->mass_m0_kg_m + def->mass_m1_kg_m * rm <= QP_C(0.0) || def->mass_m0_kg_m + def->mass_m1_kg_m <= QP_C(0.0))
        return fail(d, "hub.mass_m0_kg_m", QP_ERR_CONFIG);
    qp_real e = def->flap_hinge_r, el = def->lag_hinge_r;
    qp_real p1[1] = {teeter ? QP_C(0.0) : e}, pl[1] = {el};
    if (!teeter) {
        h.i_b_kg_m2 = R3 * integrate(def, e, g_sq, p1);
        qp_real pp[2] = {e, el};
        h.i_cor_kg_m2 = R3 * integrate(def, e, g_prod, pp);
        h.nu_b2 = QP_C(1.0) + e * R3 * integrate(def, e, g_lin, p1) / h.i_b_kg_m2;
    } else {
        qp_real pt[2] = {def->undersling_r, def->precone_rad};
        h.i_bt_kg_m2 = QP_C(2.0) * R3 * integrate(def, QP_C(0.0), g_teeter, pt);
        h.nu_bt2 = QP_C(1.0) + QP_C(2.0) * R3 / h.i_bt_kg_m2 * integrate(def, QP_C(0.0), g_teeter_nu, pt);
        h.i_b_kg_m2 = QP_C(0.5) * h.i_bt_kg_m2;
        qp_real pc[3] = {el, def->precone_rad, def->undersling_r};
        h.i_cor1_kg_m2 = R3 * integrate(def, el, g_cor1, pc);
        h.i_cor2_kg_m2 = R3 * integrate(def, el, g_cor2, pc);
    }
    h.i_z_kg_m2 = R3 * integrate(def, el, g_sq, pl);
    h.s_lag = R3 * integrate(def, el, g_lin, pl);
    h.nu_z2 = el * h.s_lag / h.i_z_kg_m2;
    if (!(h.i_b_kg_m2 > QP_C(0.0)) || !(h.i_z_kg_m2 > QP_C(0.0)) || !qp_finite(h.nu_b2 + h.nu_bt2))
        return fail(d, "hub.mass_m0_kg_m", QP_ERR_CONFIG);
    qp_real c75 = rotor->chord_m[rotor->n * 3 / 4];
    h.lock_number_ref = QP_C(1.225) * QP_C(2.0) * QP_PI * c75 * R * R * R * R / h.i_b_kg_m2;
    (void)g_one;
    *hub = h;
    return QP_OK;
}

qp_status qp_forward_ws_reset(qp_forward_ws *ws)
{
    if (ws == NULL) return QP_ERR_NULL;
    memset(ws, 0, sizeof *ws);
    return QP_OK;
}

/* ---- one solve context -------------------------------------------------------------------- */
typedef struct {
    const qp_rotor *rot;
    const qp_hub *hub;
    const qp_forward_op *op;
    qp_real omega, vt, rho, mu_x, mu_z, lambda0;
    qp_real kx, ky;                       /* linear inflow models */
    qp_real l1s, l1c;                     /* Pitt-Peters with moments: first harmonics */
    bool mangler;
    qp_real ms_scale, ms_w1;              /* 2 CT / V and type I weight */
    qp_real ms_c1[QP_MAX_STATIONS], ms_c3[QP_MAX_STATIONS];
    qp_real ms_even[QP_MAX_STATIONS][MS_HARMONICS / 2 + 1]; /* c0/2, then c2, c4, ... (mixed) */
    qp_real ftip[QP_MAX_STATIONS];
    qp_real cos_psi[QP_MAX_AZIMUTH], sin_psi[QP_MAX_AZIMUTH];
    unsigned n_psi, n_state;
    qp_real nu_b2, nu_bt2;                /* with spring terms */
    qp_status st;
    /* accumulators of a recorded revolution */
    bool record;
    qp_real ct, ch, cy, cq, cmx, cmy, cpi_ind, cpo, phi_sum[QP_MAX_STATIONS], dct_r[QP_MAX_STATIONS];
    qp_real beta_h[QP_MAX_AZIMUTH], zeta_sum;
    qp_real lag_moment_h[QP_MAX_AZIMUTH];
    qp_real pitch_moment_h[QP_MAX_AZIMUTH];
} fctx;

static qp_real inflow_at(const fctx *c, unsigned i, unsigned k)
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
} blade_int;

/* Blade loads at azimuth index k (cos/sin of the blade's azimuth given) for flap angle beta
 * (total), flap rate, lag angle and rate. e_fl: hinge of the flap rate term. Records hub loads
 * (weight per azimuth step) when rec. */
static void blade_loads(fctx *c, qp_real cp, qp_real sp, unsigned k, qp_real beta, qp_real dbeta, qp_real zeta,
                        qp_real dzeta, qp_real e_fl, blade_int *bi, bool rec, qp_real weight)
{
    const qp_rotor *rot = c->rot;
    const qp_forward_op *op = c->op;
    qp_real e_ll = c->hub->def.lag_hinge_r;
    qp_real R = rot->radius_m, q = QP_C(0.5) * c->rho * c->vt * c->vt;
    qp_real cb = qp_cos(beta), sb = qp_sin(beta), cz = qp_cos(zeta), sz = qp_sin(zeta);
    qp_real theta_c = op->collective_rad + op->cyclic_1c_rad * cp + op->cyclic_1s_rad * sp;
    blade_int t = {0, 0, 0, 0, 0, 0, 0};
    for (unsigned i = 0; i < rot->n; i++) {
        qp_real r = rot->r[i], dr = rot->dr[i], ch = rot->chord_m[i];
        qp_real lam = inflow_at(c, i, k);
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
        blade_loads(c, cp, sp, k, x[0], x[1], zl, dzl, e, &b1, rec, wgt);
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
    blade_loads(c, cp, sp, k, bp + bt, dbt, z1, dz1, QP_C(0.0), &b1, rec, QP_C(0.5) * wgt);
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
static void revolution(fctx *c, const qp_real *x0, qp_real *x1, bool rec)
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

/* Dense solve for the Newton steps of the trim and the periodic state (n <= 7). */
static bool solve_dense(unsigned n, qp_real a[MAX_STATE + 1][MAX_STATE + 1], qp_real *b)
{
    return qp_solve_dense(n, &a[0][0], MAX_STATE + 1, b);
}

/* Mangler-Squire coefficients at radius r for the mix w1 type I + (1 - w1) type III:
 * even[0] = c0/2, even[m] = (-1)^n c_n for n = 2m (m = 1..6), c1, c3 (odd, before (-1)^n). */
static void ms_coeffs(qp_real r, qp_real X, qp_real w1, qp_real *even, qp_real *c1, qp_real *c3)
{
    qp_real w3 = QP_C(1.0) - w1;
    qp_real nu = qp_sqrt(qp_max(QP_C(1.0) - r * r, QP_C(0.0)));
    qp_real q = (QP_C(1.0) - nu) / (QP_C(1.0) + nu), s1 = qp_sqrt(qp_max(QP_C(1.0) - nu * nu, QP_C(0.0)));
    qp_real c0_1 = QP_C(0.75) * nu, c0_3 = QP_C(15.0) / QP_C(8.0) * nu * (QP_C(1.0) - nu * nu);
    even[0] = QP_C(0.5) * (w1 * c0_1 + w3 * c0_3);
    *c1 = w1 * (-(QP_C(3.0) * QP_PI / QP_C(16.0)) * s1 * X) +
          w3 * (-(QP_C(15.0) * QP_PI / QP_C(256.0)) * (QP_C(5.0) - QP_C(9.0) * nu * nu) * s1 * X);
    *c3 = w3 * (QP_C(45.0) * QP_PI / QP_C(256.0)) * (QP_C(1.0) - nu * nu) * s1 * X * X * X;
    qp_real qn = QP_C(1.0), Xn = QP_C(1.0);
    for (unsigned m = 1; m <= MS_HARMONICS / 2; m++) {
        qp_real n = (qp_real)(2 * m);
        qn *= q;
        Xn *= X * X;
        qp_real sign = (m % 2 == 1) ? QP_C(1.0) : QP_C(-1.0); /* (-1)^((n-2)/2) */
        qp_real t1 = QP_C(0.75) * ((n + nu) / (n * n - QP_C(1.0))) * qn * Xn;
        qp_real t3 = QP_C(15.0) / QP_C(8.0) *
                     (((n + nu) / (n * n - QP_C(1.0))) * ((QP_C(9.0) * nu * nu + n * n - QP_C(6.0)) / (n * n - QP_C(9.0))) +
                      QP_C(3.0) * nu / (n * n - QP_C(9.0))) * qn * Xn;
        even[m] = sign * (w1 * t1 + w3 * t3);
    }
}

qp_status qp_mangler_squire_inflow(qp_real ct, qp_real v, qp_real disk_aoa_rad, qp_real w1, qp_real r, qp_real psi,
                                   qp_real *lambda_i)
{
    if (lambda_i == NULL) return QP_ERR_NULL;
    if (!qp_finite(ct) || !qp_finite(v) || !qp_finite(disk_aoa_rad) || !qp_finite(w1) || !qp_finite(r) || !qp_finite(psi))
        return QP_ERR_NONFINITE;
    if (v <= QP_C(0.0) || w1 < QP_C(0.0) || w1 > QP_C(1.0) || r < QP_C(0.0) || r > QP_C(1.0) ||
        qp_fabs(disk_aoa_rad) >= QP_C(1.5))
        return QP_ERR_RANGE;
    qp_real sa = qp_sin(disk_aoa_rad), X = qp_sqrt((QP_C(1.0) - sa) / (QP_C(1.0) + sa));
    qp_real even[MS_HARMONICS / 2 + 1], c1, c3;
    ms_coeffs(r, X, w1, even, &c1, &c3);
    qp_real s = even[0] - c1 * qp_cos(psi) - c3 * qp_cos(QP_C(3.0) * psi);
    for (unsigned m = 1; m <= MS_HARMONICS / 2; m++) s += even[m] * qp_cos((qp_real)(2 * m) * psi);
    *lambda_i = QP_C(2.0) * ct / v * s;
    return QP_OK;
}

/* Inflow distribution parameters from the current mean inflow and loads. */
static qp_status set_inflow(fctx *c, qp_real ct, qp_real cmx, qp_real cmy, const qp_real *dct_r, qp_real *w1_out)
{
    const qp_forward_op *op = c->op;
    qp_real mu = c->mu_x, lam = c->mu_z + c->lambda0;
    qp_real chi = qp_atan2(mu, lam);
    qp_real schi = qp_sin(chi), cchi = qp_cos(chi);
    c->kx = c->ky = c->l1s = c->l1c = QP_C(0.0);
    c->mangler = false;
    qp_status st = QP_OK;
    switch (op->inflow) {
    case QP_INFLOW_UNIFORM: break;
    case QP_INFLOW_GLAUERT: c->kx = QP_C(1.2); break;
    case QP_INFLOW_COLEMAN: c->kx = qp_tan(QP_C(0.5) * chi); break;
    case QP_INFLOW_DREES:
        c->kx = schi > QP_C(1e-6) ? QP_C(4.0) / QP_C(3.0) * (QP_C(1.0) - cchi - QP_C(1.8) * mu * mu) / schi : QP_C(0.0);
        c->ky = QP_C(-2.0) * mu;
        break;
    case QP_INFLOW_PAYNE: {
        qp_real ml = lam > QP_C(1e-6) ? mu / lam : QP_C(1e6);
        c->kx = QP_C(4.0) / QP_C(3.0) * ml / (QP_C(1.2) + ml);
        break;
    }
    case QP_INFLOW_WHITE_BLAKE: c->kx = qp_sqrt(QP_C(2.0)) * schi; break;
    case QP_INFLOW_PITT_PETERS: c->kx = QP_C(15.0) * QP_PI / QP_C(32.0) * qp_tan(QP_C(0.5) * chi); break;
    case QP_INFLOW_HOWLETT: c->kx = schi * schi; break;
    case QP_INFLOW_PITT_PETERS_MOMENTS: {
        /* {l0, l1s, l1c} = L diag(1/VT, 1/V, 1/V) {CT, -C_L, -C_M} with -C_L = CMx (more lift on
         * the advancing side), -C_M = CMy (more lift aft), in our psi = 0 aft convention. */
        qp_real X = qp_tan(QP_C(0.5) * chi), vt = qp_sqrt(mu * mu + lam * lam);
        qp_real v = vt > QP_C(1e-6) ? (mu * mu + lam * (lam + c->lambda0)) / vt : QP_C(1e-6);
        v = qp_max(v, QP_C(1e-4));
        qp_real k = QP_C(15.0) * QP_PI / QP_C(64.0) * X;
        /* lambda0 stays the momentum value; the moments add the first harmonics and the
         * lambda0-coupled skew term */
        c->l1s = QP_C(2.0) * (QP_C(1.0) + X * X) * cmx / v;
        c->l1c = k * ct / qp_max(vt, QP_C(1e-4)) + QP_C(2.0) * (QP_C(1.0) - X * X) * cmy / v;
        break;
    }
    case QP_INFLOW_MANGLER_SQUIRE: {
        c->mangler = true;
        qp_real V = qp_sqrt(mu * mu + c->mu_z * c->mu_z);
        if (mu < QP_C(0.1)) st |= QP_WARN_MODEL_RANGE;
        V = qp_max(V, QP_C(0.02));
        /* 2 CT / V scales the distribution; written as 4 lambda0 so its disk mean is the momentum
         * inflow being solved for (the two agree once converged, up to V against V_T). */
        c->ms_scale = QP_C(4.0) * c->lambda0;
        (void)ct;
        qp_real sa = qp_sin(op->shaft_angle_rad);
        qp_real X = qp_sqrt((QP_C(1.0) - sa) / (QP_C(1.0) + sa));
        /* fit w1 (type I) to the azimuthal mean thrust distribution of the last pass */
        qp_real w1 = c->ms_w1;
        if (dct_r != NULL) {
            qp_real saa = 0, sbb = 0, sab = 0, sya = 0, syb = 0;
            for (unsigned i = 0; i < c->rot->n; i++) {
                qp_real r = c->rot->r[i], nu = qp_sqrt(qp_max(QP_C(1.0) - r * r, QP_C(0.0)));
                qp_real a = QP_C(0.75) * nu, b = QP_C(15.0) / QP_C(8.0) * r * r * nu, y = dct_r[i] / qp_max(r, QP_C(1e-3));
                saa += a * a;
                sbb += b * b;
                sab += a * b;
                sya += y * a;
                syb += y * b;
            }
            qp_real det = saa * sbb - sab * sab;
            if (qp_fabs(det) > QP_C(1e-20)) {
                qp_real p = (sya * sbb - syb * sab) / det, qq = (syb * saa - sya * sab) / det;
                if (p + qq > QP_C(0.0)) w1 = qp_clamp(p / (p + qq), QP_C(0.0), QP_C(1.0));
            }
        }
        c->ms_w1 = w1;
        *w1_out = w1;
        for (unsigned i = 0; i < c->rot->n; i++)
            ms_coeffs(c->rot->r[i], X, w1, &c->ms_even[i][0], &c->ms_c1[i], &c->ms_c3[i]);
        break;
    }
    default: return QP_ERR_RANGE;
    }
    return st;
}

static qp_status check_op(const qp_forward_op *op, qp_diag *d)
{
    if (!qp_finite(op->rotor_speed_rpm)) return fail(d, "rotor_speed_rpm", QP_ERR_NONFINITE);
    if (op->rotor_speed_rpm < QP_C(1.0) || op->rotor_speed_rpm > QP_C(100000.0)) return fail(d, "rotor_speed_rpm", QP_ERR_RANGE);
    if (!qp_finite(op->speed_m_s)) return fail(d, "speed_m_s", QP_ERR_NONFINITE);
    if (op->speed_m_s < QP_C(0.0)) return fail(d, "speed_m_s", QP_ERR_RANGE);
    /* advance ratio above 1: beyond what this blade model (no radial flow, rigid blade) covers */
    if (op->speed_m_s > op->rotor_speed_rpm * QP_PI / QP_C(30.0) * QP_C(20.0)) return fail(d, "speed_m_s", QP_ERR_RANGE);
    const qp_real *a[4] = {&op->shaft_angle_rad, &op->collective_rad, &op->cyclic_1c_rad, &op->cyclic_1s_rad};
    const char *n[4] = {"shaft_angle_rad", "collective_rad", "cyclic_1c_rad", "cyclic_1s_rad"};
    for (int i = 0; i < 4; i++) {
        if (!qp_finite(*a[i])) return fail(d, n[i], QP_ERR_NONFINITE);
        if (qp_fabs(*a[i]) > QP_C(0.8)) return fail(d, n[i], QP_ERR_RANGE);
    }
    if ((unsigned)op->inflow >= QP_INFLOW_COUNT) return fail(d, "inflow", QP_ERR_RANGE);
    if (op->n_azimuth < 12 || op->n_azimuth > QP_MAX_AZIMUTH || op->n_azimuth % 4) return fail(d, "n_azimuth", QP_ERR_RANGE);
    if (!qp_finite(op->air.density_kg_m3) || op->air.density_kg_m3 < QP_C(0.01) || op->air.density_kg_m3 > QP_C(5.0))
        return fail(d, "air.density_kg_m3", QP_ERR_RANGE);
    if (!qp_finite(op->air.viscosity_pa_s) || op->air.viscosity_pa_s < QP_C(1e-6) || op->air.viscosity_pa_s > QP_C(1e-4))
        return fail(d, "air.viscosity_pa_s", QP_ERR_RANGE);
    if (!qp_finite(op->air.speed_of_sound_m_s) || op->air.speed_of_sound_m_s < QP_C(150.0) ||
        op->air.speed_of_sound_m_s > QP_C(500.0))
        return fail(d, "air.speed_of_sound_m_s", QP_ERR_RANGE);
    return QP_OK;
}

/* Keep the recorded revolution's loads: they shape the next inflow (CT, moments, thrust
 * distribution) and the tip-loss angles. */
static void keep_loads(const fctx *c, qp_forward_ws *ws, qp_real *lag, qp_real *dct)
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
#ifdef QP_REAL_DOUBLE
#define LAG_TOL QP_C(1e-6)
#else
#define LAG_TOL QP_C(2e-4)
#endif
static bool loads_settled(const fctx *c, const qp_forward_ws *ws, const qp_real *lag, const qp_real *dct, bool have_dct)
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
static qp_status eval_rev(fctx *c, const qp_real *x0, qp_real l0, const qp_real *lag, const qp_real *dct, qp_real *x1,
                          qp_real *g_momentum, qp_real *w1)
{
    c->lambda0 = l0;
    qp_status s = set_inflow(c, lag[0], lag[1], lag[2], dct, w1);
    if (QP_IS_ERROR(s)) return s;
    c->ct = c->ch = c->cy = c->cq = c->cmx = c->cmy = c->cpi_ind = c->cpo = c->zeta_sum = QP_C(0.0);
    for (unsigned i = 0; i < c->rot->n; i++) c->phi_sum[i] = c->dct_r[i] = QP_C(0.0);
    c->st = QP_OK;
    revolution(c, x0, x1, true);
    if (QP_IS_ERROR(c->st)) return c->st;
    qp_real v = qp_sqrt(c->mu_x * c->mu_x + (c->mu_z + l0) * (c->mu_z + l0));
    *g_momentum = l0 - c->ct / (QP_C(2.0) * qp_max(v, QP_C(1e-4)));
    return s | c->st;
}

static void update_tip_loss(fctx *c, qp_forward_ws *ws)
{
    for (unsigned i = 0; i < c->rot->n; i++) {
        qp_real r = c->rot->r[i];
        qp_real phi = qp_max(ws->phi_avg[i], QP_C(1e-3));
        if (!c->op->tip_loss) {
            c->ftip[i] = QP_C(1.0);
            continue;
        }
        qp_real x = QP_C(0.5) * (qp_real)c->rot->n_blades * (QP_C(1.0) - r) / (r * phi);
        c->ftip[i] = x > QP_C(40.0) ? QP_C(1.0) : QP_C(2.0) / QP_PI * qp_acos(qp_exp(-x));
    }
}

/* Context of a solve: the rotor, hub and operating state (controls set by ctx_controls). */
static qp_status ctx_init(fctx *c, const qp_rotor *rotor, const qp_hub *hub, const qp_forward_op *op, qp_diag *diag)
{
    if (op->speed_m_s > op->rotor_speed_rpm * QP_PI / QP_C(30.0) * rotor->radius_m)
        return fail(diag, "speed_m_s", QP_ERR_RANGE); /* mu > 1 */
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
        return fail(diag, "hub.lag_hinge_r", QP_ERR_CONFIG);
    }
    for (unsigned k = 0; k < c->n_psi; k++) {
        qp_real psi = QP_C(2.0) * QP_PI * (qp_real)k / (qp_real)c->n_psi;
        c->cos_psi[k] = qp_cos(psi);
        c->sin_psi[k] = qp_sin(psi);
    }
    return QP_OK;
}

/* Controls and shaft angle of the next revolutions (op must outlive their use). */
static void ctx_controls(fctx *c, const qp_forward_op *op)
{
    c->op = op;
    c->mu_x = op->speed_m_s * qp_cos(op->shaft_angle_rad) / c->vt;
    c->mu_z = op->speed_m_s * qp_sin(op->shaft_angle_rad) / c->vt;
}

/* A cold workspace gets a hover-like guess of the mean inflow and inflow angles; then the tip
 * loss follows from the workspace's inflow angles. */
static void ctx_attach(fctx *c, qp_forward_ws *ws)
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
    update_tip_loss(c, ws);
}

/* Cold start: march a few revolutions (relaxing lambda0 toward momentum) to enter the basin of
 * the Newton iteration; the flap motion settles within them (aerodynamic damping). z holds the
 * state and lambda0; the recorded loads go to lag and dct. */
#define COLD_MARCH 4
static qp_status march_cold(fctx *c, qp_forward_ws *ws, qp_real *z, qp_real *lag, qp_real *dct, qp_real *w1,
                            unsigned *revs)
{
    unsigned ns = c->n_state;
    qp_real x1[MAX_STATE], gm;
    for (unsigned k = 0; k < COLD_MARCH; k++) {
        qp_status s = eval_rev(c, z, z[ns], lag, k > 0 ? dct : NULL, x1, &gm, w1);
        (*revs)++;
        if (QP_IS_ERROR(s)) return s;
        for (unsigned j = 0; j < ns; j++) z[j] = qp_finite(x1[j]) ? qp_clamp(x1[j], QP_C(-0.5), QP_C(0.5)) : QP_C(0.0);
        if (qp_finite(gm)) z[ns] -= QP_C(0.5) * qp_clamp(gm, QP_C(-0.05), QP_C(0.05));
        keep_loads(c, ws, lag, dct);
        update_tip_loss(c, ws);
    }
    return QP_OK;
}

/* One-per-rev flapping of the recorded revolution by least squares on the uniform azimuth grid,
 * (1 - e) beta(psi) ~ beta_0 + beta_long cos psi + beta_lat sin psi. */
static void flap_fit(const fctx *c, qp_real *b0_out, qp_real *b1c_out, qp_real *b1s_out)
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
static qp_status finish(const fctx *c, qp_forward_ws *ws, const qp_real *z, unsigned revs, unsigned iters,
                        qp_forward_result *out, qp_diag *diag)
{
    const qp_rotor *rotor = c->rot;
    const qp_forward_op *op = c->op;
    for (unsigned j = 0; j < c->n_state; j++) ws->x[j] = z[j];
    ws->lambda0 = c->lambda0;
    ws->ms_w1 = c->ms_w1;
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
    flap_fit(c, &o.coning_rad, &o.beta_1c_rad, &o.beta_1s_rad);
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
    const qp_real *chk[13] = {&o.ct, &o.ch, &o.cy, &o.cq, &o.cmx, &o.cmy, &o.power_w, &o.power_induced_w,
                              &o.power_profile_w, &o.coning_rad, &o.beta_1c_rad, &o.beta_1s_rad, &o.pitch_moment_mean_nm};
    for (int i = 0; i < 13; i++)
        if (!qp_finite(*chk[i])) {
            ws->warm = false;
            return fail(diag, "solution", QP_ERR_NO_SOLUTION);
        }
    *out = o;
    return QP_OK;
}

qp_status qp_forward_solve(const qp_rotor *rotor, const qp_hub *hub, const qp_forward_op *op, qp_forward_ws *ws,
                           qp_forward_result *out, qp_diag *diag)
{
    if (rotor == NULL || hub == NULL || op == NULL || ws == NULL || out == NULL) return QP_ERR_NULL;
    qp_status s = check_op(op, diag);
    if (s != QP_OK) return s;
    fctx c;
    s = ctx_init(&c, rotor, hub, op, diag);
    if (s != QP_OK) return s;
    ctx_controls(&c, op);
    bool cold = !ws->warm;
    ctx_attach(&c, ws);
    unsigned revs = 0, it;
    qp_status warn = QP_OK;
    /*
     * Newton on z = (blade state at psi = 0, lambda0) with residuals (one-revolution map minus
     * state, momentum balance): the periodic orbit and the mean inflow converge together, with a
     * finite-difference Jacobian (n_state + 1 extra revolutions per iteration). Works with zero
     * lag damping, where marching revolutions would never settle. Loads that shape the inflow
     * (CT for Mangler-Squire's fit, moments for Pitt-Peters) and the tip-loss angles lag by one
     * iteration. Worst case SHOOT_MAX iterations of n_state + 2 revolutions.
     */
    unsigned ns = c.n_state, nz = ns + 1;
    qp_real z[MAX_STATE + 1], lag[3] = {QP_C(2.0) * ws->lambda0 * ws->lambda0, QP_C(0.0), QP_C(0.0)}, w1 = ws->ms_w1;
    qp_real dct[QP_MAX_STATIONS];
    for (unsigned j = 0; j < ns; j++) z[j] = ws->x[j];
    z[ns] = ws->lambda0;
    bool have_dct = false, done = false;
    qp_real x1[MAX_STATE], g[MAX_STATE + 1], gm, gnorm = QP_C(0.0);
    if (cold) {
        s = march_cold(&c, ws, z, lag, dct, &w1, &revs);
        if (QP_IS_ERROR(s)) {
            ws->warm = false;
            return fail(diag, "airfoil", s);
        }
        have_dct = true;
    }
    bool have_eval = false, fresh = false;
    for (it = 0; it < SHOOT_MAX + 4 && !done; it++) {
        if (!have_eval) {
            s = eval_rev(&c, z, z[ns], lag, have_dct ? dct : NULL, x1, &gm, &w1);
            revs++;
            if (QP_IS_ERROR(s)) {
                ws->warm = false;
                return fail(diag, "airfoil", s);
            }
        }
        have_eval = false;
        qp_real gmax = QP_C(0.0);
        for (unsigned j = 0; j < ns; j++) {
            g[j] = x1[j] - z[j];
            gmax = qp_max(gmax, qp_fabs(g[j]));
        }
        g[ns] = gm;
        if (!qp_finite(gmax) || !qp_finite(gm)) {
            ws->warm = false;
            return fail(diag, "solution", QP_ERR_NO_SOLUTION);
        }
        gnorm = gmax + QP_C(10.0) * qp_fabs(gm);
        bool conv = gmax < SHOOT_TOL && qp_fabs(gm) < INFLOW_TOL;
        bool settled = conv && loads_settled(&c, ws, lag, dct, have_dct);
        /* the recorded revolution's loads shape the next inflow and tip loss */
        keep_loads(&c, ws, lag, dct);
        have_dct = true;
        if (settled) {
            warn |= s;
            done = true;
            break;
        }
        if (conv && it < SHOOT_MAX + 3) {
            /* converged with loads that have moved since: once more with the new ones */
            update_tip_loss(&c, ws);
            continue;
        }
        if (it == SHOOT_MAX + 3) break;
        update_tip_loss(&c, ws);
        qp_real Jfull[MAX_STATE + 1][MAX_STATE + 1];
        bool reuse = ws->jac_n == nz && !fresh;
        if (reuse) {
            for (unsigned m = 0; m < nz; m++)
                for (unsigned j = 0; j < nz; j++) Jfull[m][j] = ws->jac[m][j];
        }
        for (unsigned j = 0; j < nz && !reuse; j++) {
            qp_real zp[MAX_STATE + 1], xp[MAX_STATE], gp;
            for (unsigned m = 0; m < nz; m++) zp[m] = z[m];
            qp_real h = j < ns ? QP_C(1e-3) * qp_max(QP_C(1.0), qp_fabs(z[j])) : QP_C(1e-3) * qp_max(QP_C(0.01), qp_fabs(z[j]));
            zp[j] += h;
            qp_real wtmp = w1;
            s = eval_rev(&c, zp, zp[ns], lag, dct, xp, &gp, &wtmp);
            revs++;
            if (QP_IS_ERROR(s)) {
                ws->warm = false;
                return fail(diag, "airfoil", s);
            }
            for (unsigned m = 0; m < ns; m++) Jfull[m][j] = ((xp[m] - zp[m]) - g[m]) / h;
            Jfull[ns][j] = (gp - g[ns]) / h;
        }
        for (unsigned m = 0; m < nz; m++)
            for (unsigned j = 0; j < nz; j++) ws->jac[m][j] = Jfull[m][j];
        ws->jac_n = (uint8_t)nz;
        qp_real bvec[MAX_STATE + 1];
        for (unsigned m = 0; m < nz; m++) bvec[m] = -g[m];
        if (!solve_dense(nz, Jfull, bvec)) {
            if (reuse) { /* the kept Jacobian went singular: compute a fresh one */
                fresh = true;
                ws->jac_n = 0;
                continue;
            }
            warn |= QP_WARN_NOT_CONVERGED;
            break;
        }
        /* damped step: halve until the residual decreases (at most 3 halvings) */
        qp_real t = QP_C(1.0), zt[MAX_STATE + 1];
        for (unsigned ls = 0; ls < 4; ls++, t *= QP_C(0.5)) {
            for (unsigned j = 0; j < ns; j++) zt[j] = z[j] + t * qp_clamp(bvec[j], QP_C(-0.2), QP_C(0.2));
            zt[ns] = z[ns] + t * qp_clamp(bvec[ns], QP_C(-0.05), QP_C(0.05));
            if (c.mu_z + zt[ns] < QP_C(-0.5)) zt[ns] = QP_C(-0.5) - c.mu_z;
            s = eval_rev(&c, zt, zt[ns], lag, dct, x1, &gm, &w1);
            revs++;
            if (QP_IS_ERROR(s)) {
                ws->warm = false;
                return fail(diag, "airfoil", s);
            }
            qp_real gt = QP_C(0.0);
            for (unsigned j = 0; j < ns; j++) gt = qp_max(gt, qp_fabs(x1[j] - zt[j]));
            gt += QP_C(10.0) * qp_fabs(gm);
            if (qp_finite(gt) && gt < gnorm) break;
            if (reuse) break; /* a kept Jacobian that does not reduce the residual: refresh it */
            if (ls == 3) break;
        }
        {
            qp_real gt = QP_C(0.0), gn[MAX_STATE + 1];
            for (unsigned j = 0; j < ns; j++) {
                gn[j] = x1[j] - zt[j];
                gt = qp_max(gt, qp_fabs(gn[j]));
            }
            gn[ns] = gm;
            gt += QP_C(10.0) * qp_fabs(gm);
            fresh = reuse && !(qp_finite(gt) && gt < gnorm);
            /* Broyden's update of the kept Jacobian with the step just taken */
            if (!fresh && qp_finite(gt))
                qp_broyden_update(nz, &ws->jac[0][0], (unsigned)(sizeof ws->jac[0] / sizeof ws->jac[0][0]), zt, z, gn, g);
            if (fresh) {
                /* keep z; the next iteration evaluates there again with a fresh Jacobian */
                ws->jac_n = 0;
                have_eval = false;
                continue;
            }
        }
        for (unsigned j = 0; j < nz; j++) z[j] = zt[j];
        have_eval = true;
    }
    if (!done) warn |= QP_WARN_NOT_CONVERGED;
    s = finish(&c, ws, z, revs, it + 1, out, diag);
    return s != QP_OK ? s : warn;
}

/* ---- trim ------------------------------------------------------------------------------------ */
/* Trim residuals at shaft angle shaft_rad with thrust coefficient ct and flapping b1c, b1s:
 * CT - target, then for a thrust trim the tip-path plane angle error, for a wind-tunnel trim the
 * one-per-rev flapping (unused entries zero). */
static void trim_residuals(qp_trim_mode mode, qp_real shaft_rad, qp_real ct, qp_real b1c, qp_real b1s, qp_real ct_t,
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

#define NUNK (MAX_STATE + 4)  /* blade state, lambda0, up to three controls */
#define COUPLED_IT_MAX 16
#define COUPLED_FD_MAX 3

typedef struct {
    qp_trim_mode mode;
    unsigned nu;
    size_t off[3];            /* the controls' offsets in qp_forward_op */
    qp_real ct_t, alpha_tpp_rad, tol_ct, tol_b;
} trim_spec;

/* One recorded revolution at y = (state, lambda0, controls): residuals F (periodicity,
 * momentum, trim), their largest value in units of its tolerance (conv: below 1 is converged)
 * and a merit for the line search, the root-sum-square in units of fixed scales (the float
 * build's tolerances, so that both builds weigh the residuals alike). p receives the controls. */
static qp_status coupled_eval(fctx *c, const trim_spec *t, qp_forward_op *p, const qp_real *y, const qp_real *lag,
                              const qp_real *dct, qp_real *w1, qp_real *F, qp_real *conv, qp_real *merit)
{
    unsigned ns = c->n_state, nz = ns + 1;
    for (unsigned j = 0; j < t->nu; j++) *(qp_real *)((char *)p + t->off[j]) = y[nz + j];
    ctx_controls(c, p);
    qp_real x1[MAX_STATE], gm;
    qp_status s = eval_rev(c, y, y[ns], lag, dct, x1, &gm, w1);
    if (QP_IS_ERROR(s)) return s;
    qp_real b0, b1c, b1s, res[3];
    flap_fit(c, &b0, &b1c, &b1s);
    trim_residuals(t->mode, p->shaft_angle_rad, c->ct, b1c, b1s, t->ct_t, t->alpha_tpp_rad, res);
    qp_real m = QP_C(0.0), q = QP_C(0.0);
    for (unsigned j = 0; j < ns; j++) {
        F[j] = x1[j] - y[j];
        m = qp_max(m, qp_fabs(F[j]) / SHOOT_TOL);
        q += (F[j] / QP_C(2e-5)) * (F[j] / QP_C(2e-5));
    }
    F[ns] = gm;
    m = qp_max(m, qp_fabs(gm) / INFLOW_TOL);
    q += (gm / QP_C(5e-6)) * (gm / QP_C(5e-6));
    for (unsigned j = 0; j < t->nu; j++) {
        qp_real tol = j == 0 ? t->tol_ct : t->tol_b;
        F[nz + j] = res[j];
        m = qp_max(m, qp_fabs(res[j]) / tol);
        q += (res[j] / tol) * (res[j] / tol);
    }
    *conv = qp_finite(m) ? m : QP_HUGE;
    *merit = qp_finite(q) ? qp_sqrt(q) : QP_HUGE;
    return s;
}

/* Thrust against collective once the blade state and inflow have followed (the state block
 * eliminated from the coupled Jacobian): the slope the nested trim's stall guard looks at. */
static qp_real thrust_slope(const qp_forward_ws *ws, unsigned nz)
{
    qp_real A[NUNK][NUNK], w[NUNK];
    for (unsigned m = 0; m < nz; m++) {
        w[m] = ws->jac[m][nz];
        for (unsigned j = 0; j < nz; j++) A[m][j] = ws->jac[m][j];
    }
    if (!qp_solve_dense(nz, &A[0][0], NUNK, w)) return QP_C(0.0);
    qp_real d = ws->jac[nz][nz];
    for (unsigned j = 0; j < nz; j++) d -= ws->jac[nz][j] * w[j];
    return d;
}

/*
 * Trim by Newton on the blade state at psi = 0, lambda0 and the controls together: one
 * revolution evaluates periodicity, momentum and trim residuals at once, so the periodic orbit
 * and the trim converge together instead of one inside the other. Finite-difference Jacobian
 * (n = n_state + 1 + controls revolutions; at most COUPLED_FD_MAX of them), Broyden updates in
 * between, the Jacobian kept for the next trim. Worst case COLD_MARCH + COUPLED_FD_MAX n +
 * 5 COUPLED_IT_MAX revolutions (n <= 10: 114). Returns with *done false (workspace state restored) where it
 * does not converge, stalls (thrust not rising with collective) or leaves the control range:
 * the caller then trims with nested solves, which has the stall safeguards.
 */
static QP_NOINLINE qp_status trim_coupled(const qp_rotor *rotor, const qp_hub *hub, qp_forward_op *o, const trim_spec *t,
                              qp_forward_ws *ws, qp_forward_result *out, qp_diag *diag, unsigned *revs_out,
                              unsigned *iters_out, bool *done)
{
    *done = false;
    *revs_out = 0;
    *iters_out = 0;
    fctx c;
    qp_status s = ctx_init(&c, rotor, hub, o, diag);
    if (s != QP_OK) return s;
    qp_forward_op p = *o;
    ctx_controls(&c, &p);
    /* what the fallback needs back if this does not converge */
    qp_real x_save[MAX_STATE], l0_save = ws->lambda0, w1_save = ws->ms_w1;
    bool warm_save = ws->warm;
    for (unsigned j = 0; j < MAX_STATE; j++) x_save[j] = ws->x[j];
    bool cold = !ws->warm;
    ctx_attach(&c, ws);
    unsigned ns = c.n_state, nz = ns + 1, n = nz + t->nu, revs = 0, it = 0;
    const unsigned ld = (unsigned)(sizeof ws->jac[0] / sizeof ws->jac[0][0]);
    uint8_t tag = (uint8_t)(1u + (unsigned)t->mode);
    qp_real y[NUNK], F[NUNK], conv = QP_HUGE, nrm = QP_HUGE, lag[3] = {QP_C(2.0) * ws->lambda0 * ws->lambda0, QP_C(0.0), QP_C(0.0)};
    qp_real dct[QP_MAX_STATIONS], w1 = ws->ms_w1;
    bool have_dct = false, ok = false, have_eval = false, fresh = false;
    qp_status st_y = QP_OK; /* warnings of the revolution at y */
    for (unsigned j = 0; j < ns; j++) y[j] = ws->x[j];
    y[ns] = ws->lambda0;
    for (unsigned j = 0; j < t->nu; j++) y[nz + j] = *(const qp_real *)((const char *)o + t->off[j]);
    if (cold) {
        s = march_cold(&c, ws, y, lag, dct, &w1, &revs);
        if (QP_IS_ERROR(s)) goto give_up;
        have_dct = true;
    }
    unsigned n_fd = 0, n_up = 0, n_slow = 0;
    bool have_j = warm_save && ws->coupled_mode == tag && ws->coupled_n == n;
    for (it = 0; it < COUPLED_IT_MAX; it++) {
        if (!have_eval) {
            s = coupled_eval(&c, t, &p, y, lag, have_dct ? dct : NULL, &w1, F, &conv, &nrm);
            revs++;
            if (QP_IS_ERROR(s)) goto give_up;
            st_y = s;
        }
        have_eval = false;
        if (conv < QP_C(1.0)) {
            bool settled = loads_settled(&c, ws, lag, dct, have_dct);
            keep_loads(&c, ws, lag, dct);
            have_dct = true;
            if (settled) {
                ok = true;
                break;
            }
            /* converged with loads that have moved since: once more with the new ones */
            update_tip_loss(&c, ws);
            continue;
        }
        if (nrm >= QP_HUGE) break;
        bool reuse = !fresh && have_j;
        if (reuse) {
            /* the revolution's loads shape the next inflow and tip loss */
            keep_loads(&c, ws, lag, dct);
            have_dct = true;
            update_tip_loss(&c, ws);
        } else {
            /* finite differences with the same tip loss and lagged loads as F was evaluated
             * with (they are updated after the next step): a change of those between F and
             * the columns would enter the columns divided by the step */
            if (n_fd == COUPLED_FD_MAX) break;
            n_fd++;
            for (unsigned j = 0; j < n; j++) {
                qp_real yp[NUNK], Fp[NUNK], cvp, np;
                for (unsigned m = 0; m < n; m++) yp[m] = y[m];
                qp_real h = j < ns ? QP_C(1e-3) * qp_max(QP_C(1.0), qp_fabs(y[j]))
                            : j == ns ? QP_C(1e-3) * qp_max(QP_C(0.01), qp_fabs(y[j]))
                                      : QP_C(0.2) * QP_DEG;
                yp[j] += h;
                qp_real wtmp = w1;
                s = coupled_eval(&c, t, &p, yp, lag, have_dct ? dct : NULL, &wtmp, Fp, &cvp, &np);
                revs++;
                if (QP_IS_ERROR(s)) goto give_up;
                for (unsigned m = 0; m < n; m++) ws->jac[m][j] = (Fp[m] - F[m]) / h;
            }
            ws->coupled_n = (uint8_t)n;
            ws->coupled_mode = tag;
            have_j = true;
        }
        /* thrust must rise with collective; otherwise (blade stall) the nested trim takes over */
        if (!(ws->jac[nz][nz] > QP_C(0.0)) || !(thrust_slope(ws, nz) > QP_C(0.0))) {
            if (reuse) { /* refresh at y, evaluated again with the loads just kept */
                fresh = true;
                have_j = false;
                continue;
            }
            break;
        }
        qp_real A[NUNK][NUNK], step[NUNK];
        for (unsigned m = 0; m < n; m++) {
            step[m] = -F[m];
            for (unsigned j = 0; j < n; j++) A[m][j] = ws->jac[m][j];
        }
        if (!qp_solve_dense(n, &A[0][0], NUNK, step)) {
            if (reuse) { /* refresh at y, evaluated again with the loads just kept */
                fresh = true;
                have_j = false;
                continue;
            }
            break;
        }
        /* bounded step (0.2 rad of state, 0.05 of lambda0, 3 deg of control), scaled as a whole:
         * clamping single components would leave the state's part of a coupled step inconsistent */
        qp_real scale = QP_C(1.0);
        for (unsigned j = 0; j < n; j++) {
            qp_real lim = j < ns ? QP_C(0.2) : j == ns ? QP_C(0.05) : QP_C(3.0) * QP_DEG;
            if (qp_fabs(step[j]) * scale > lim) scale = lim / qp_fabs(step[j]);
        }
        for (unsigned j = 0; j < n; j++) step[j] *= scale;
        /* damped step: halve until the residual decreases (at most 3 halvings; one try with a
         * kept Jacobian, which is refreshed instead) */
        qp_real yt[NUNK], Ft[NUNK], ct = QP_HUGE, nt = QP_HUGE, tt = QP_C(1.0);
        for (unsigned ls = 0; ls < 4; ls++, tt *= QP_C(0.5)) {
            for (unsigned j = 0; j < n; j++) yt[j] = y[j] + tt * step[j];
            if (c.mu_z + yt[ns] < QP_C(-0.5)) yt[ns] = QP_C(-0.5) - c.mu_z;
            bool inside = true;
            for (unsigned j = nz; j < n; j++) inside = inside && qp_fabs(yt[j]) <= QP_C(0.7);
            if (!inside) goto give_up;
            s = coupled_eval(&c, t, &p, yt, lag, have_dct ? dct : NULL, &w1, Ft, &ct, &nt);
            revs++;
            if (QP_IS_ERROR(s)) goto give_up;
            if (nt < nrm || reuse) break;
        }
        /* the lagged tip loss and loads move the residuals a little between revolutions, so a
         * kept Jacobian's step may raise the merit somewhat and still be sound: up to twice,
         * twice the merit is accepted (Broyden learns from the step) before a refresh */
        if (reuse && !(nt < nrm) && nt < QP_C(2.0) * nrm && n_up < 2) {
            n_up++;
        } else if (reuse && !(nt < nrm)) {
            fresh = true; /* evaluate at y again with a fresh Jacobian */
            have_j = false;
            continue;
        }
        if (nt < QP_HUGE)
            qp_broyden_update(n, &ws->jac[0][0], ld, yt, y, Ft, F);
        fresh = false;
        /* a kept Jacobian that twice in a row fails to halve the merit is refreshed at the new
         * point (F there is consistent with the columns: no load update in between); not within
         * a factor 20 of the tolerances, where rounding and the lagged loads set the pace */
        n_slow = reuse && nt > QP_C(0.5) * nrm && ct > QP_C(20.0) ? n_slow + 1 : 0;
        if (n_slow >= 2) {
            fresh = true;
            have_j = false;
            n_slow = 0;
        }
        for (unsigned j = 0; j < n; j++) {
            y[j] = yt[j];
            F[j] = Ft[j];
        }
        nrm = nt;
        conv = ct;
        st_y = s;
        have_eval = true;
    }
    if (!ok && have_eval && conv < QP_C(1.0) && loads_settled(&c, ws, lag, dct, have_dct)) { /* the last step converged */
        keep_loads(&c, ws, lag, dct);
        ok = true;
    }
    /* a solution on the stalled side of the thrust curve is not a trim (as in the nested trim) */
    if (!ok || !(thrust_slope(ws, nz) > QP_C(0.0)) || finish(&c, ws, y, revs, it + 1, out, NULL) != QP_OK) goto give_up;
    *revs_out = revs;
    *iters_out = it;
    ws->jac_n = (uint8_t)nz; /* its periodic block serves the next plain solve */
    *o = p;
    *done = true;
    return st_y;
give_up:
    *revs_out = revs;
    *iters_out = it;
    ws->coupled_mode = 0;
    ws->coupled_n = 0;
    ws->jac_n = 0;
    ws->warm = warm_save;
    ws->lambda0 = l0_save;
    ws->ms_w1 = w1_save;
    for (unsigned j = 0; j < MAX_STATE; j++) ws->x[j] = x_save[j];
    return QP_OK;
}

qp_status qp_forward_trim(const qp_rotor *rotor, const qp_hub *hub, qp_forward_op *op, qp_trim_mode mode,
                          qp_real thrust_n, qp_real alpha_tpp_rad, qp_forward_ws *ws, qp_forward_result *out,
                          qp_diag *diag)
{
    if (rotor == NULL || hub == NULL || op == NULL || ws == NULL || out == NULL) return QP_ERR_NULL;
    if (mode == QP_TRIM_PRESCRIBED) return qp_forward_solve(rotor, hub, op, ws, out, diag);
    if (mode != QP_TRIM_THRUST && mode != QP_TRIM_WINDTUNNEL && mode != QP_TRIM_COLLECTIVE)
        return fail(diag, "trim_mode", QP_ERR_RANGE);
    if (!qp_finite(thrust_n)) return fail(diag, "thrust_n", QP_ERR_NONFINITE);
    if (thrust_n <= QP_C(0.0) || thrust_n > QP_C(1e7)) return fail(diag, "thrust_n", QP_ERR_RANGE);
    if (!qp_finite(alpha_tpp_rad)) return fail(diag, "alpha_tpp_rad", QP_ERR_NONFINITE);
    if (qp_fabs(alpha_tpp_rad) > QP_C(0.5)) return fail(diag, "alpha_tpp_rad", QP_ERR_RANGE);
    qp_forward_op o = *op;
    qp_status s = check_op(&o, diag);
    if (s != QP_OK) return s;
    qp_real vt = o.rotor_speed_rpm * QP_PI / QP_C(30.0) * rotor->radius_m;
    qp_real ct_t = thrust_n / (o.air.density_kg_m3 * QP_PI * rotor->radius_m * rotor->radius_m * vt * vt);
    /* unknowns and residuals: thrust trim (collective, shaft angle) -> (CT - target,
     * shaft + beta_1c - alpha_TPP); wind tunnel (collective, cyclics) -> (CT - target, beta_1c, beta_1s);
     * collective only (a tail rotor: shaft fixed, no cyclic) -> CT - target */
    unsigned nu = mode == QP_TRIM_THRUST ? 2u : mode == QP_TRIM_COLLECTIVE ? 1u : 3u;
    qp_real *u[3] = {&o.collective_rad, mode == QP_TRIM_THRUST ? &o.shaft_angle_rad : &o.cyclic_1c_rad,
                     &o.cyclic_1s_rad};
    size_t off[3];
    for (unsigned j = 0; j < 3; j++) off[j] = (size_t)((char *)u[j] - (char *)&o);
    /* a retrim starts from the shaft angle that gave the previous solution's flapping */
    if (mode == QP_TRIM_THRUST) o.shaft_angle_rad = alpha_tpp_rad - (ws->warm ? ws->beta_1c_rad : QP_C(0.0));
    qp_forward_result r;
    qp_status best_st = QP_OK;
    const qp_real tol_ct = QP_C(2e-4) * ct_t, tol_b = QP_C(2e-4);
    trim_spec spec = {mode, nu, {off[0], off[1], off[2]}, ct_t, alpha_tpp_rad, tol_ct, tol_b};
    unsigned c_revs = 0, c_iters = 0;
    bool c_done = false;
    /* A collective-only trim (the tail rotor) stays nested: one control and a two-state teeter
     * make it cheap, and the nested stall guard keeps it on the first rising branch of the thrust
     * curve, where low-Reynolds-number post-stall table data can make thrust rise again at a
     * much higher collective (a coupled step can jump the dip between the two) */
    if (mode != QP_TRIM_COLLECTIVE) s = trim_coupled(rotor, hub, &o, &spec, ws, &r, diag, &c_revs, &c_iters, &c_done);
    if (QP_IS_ERROR(s)) return s;
    if (c_done) {
        r.trim_iterations = (uint16_t)c_iters;
        r.trim_solves = 1;
        r.trim_revolutions = c_revs;
        *op = o;
        *out = r;
        return s;
    }
    o = *op; /* the nested trim below starts again from the given controls */
    if (mode == QP_TRIM_THRUST) o.shaft_angle_rad = alpha_tpp_rad;
    /* Jacobian kept across iterations: finite differences once, then Broyden updates; a fresh
     * finite-difference Jacobian whenever an iteration fails to halve the (scaled) residual */
    qp_real J[MAX_STATE + 1][MAX_STATE + 1], res_prev[3] = {0}, u_prev[3] = {0}, nrm_prev = QP_HUGE;
    bool have_j = ws->warm && ws->trim_jac_mode == (uint8_t)(1u + (unsigned)mode);
    if (have_j) /* a retrim starts from the previous trim's Jacobian (Broyden-updated below) */
        for (unsigned m = 0; m < nu; m++)
            for (unsigned j = 0; j < nu; j++) J[m][j] = ws->trim_jac[m][j];
    bool first = true;
    unsigned n_solves = 0, it;
    uint32_t n_revs = c_revs;
    for (it = 0; it < 20; it++) {
        s = qp_forward_solve(rotor, hub, &o, ws, &r, diag);
        if (QP_IS_ERROR(s)) return s;
        n_solves++;
        n_revs += r.revolutions;
        best_st = s;
        qp_real res[3];
        trim_residuals(mode, o.shaft_angle_rad, r.ct, r.beta_1c_rad, r.beta_1s_rad, ct_t, alpha_tpp_rad, res);
        bool ok = qp_fabs(res[0]) < tol_ct && qp_fabs(res[1]) < tol_b && qp_fabs(res[2]) < tol_b;
        if (ok) {
            r.trim_iterations = (uint16_t)it;
            r.trim_solves = (uint16_t)n_solves;
            r.trim_revolutions = n_revs;
            *op = o;
            *out = r;
            return s;
        }
        qp_real nrm = qp_fabs(res[0]) / tol_ct + qp_fabs(res[1]) / tol_b + qp_fabs(res[2]) / tol_b;
        if (have_j && !first) {
            qp_real un[3] = {*u[0], *u[1], *u[2]};
            qp_broyden_update(nu, &J[0][0], MAX_STATE + 1, un, u_prev, res, res_prev);
            if (!(nrm < QP_C(0.5) * nrm_prev) || !qp_finite(nrm)) have_j = false;
        }
        /* finite-difference Jacobian of the residuals in the controls (warm-started solves); a
         * Broyden-updated one that says thrust falls with collective is recomputed first */
        for (unsigned pass = 0; pass < 2; pass++) {
            bool fd = !have_j;
            for (unsigned j = 0; j < nu && !have_j; j++) {
                qp_forward_op p = o;
                qp_real h = QP_C(0.2) * QP_DEG;
                *(qp_real *)((char *)&p + off[j]) += h;
                qp_forward_ws w2 = *ws;
                qp_forward_result rp;
                s = qp_forward_solve(rotor, hub, &p, &w2, &rp, diag);
                if (QP_IS_ERROR(s)) return s;
                n_solves++;
                n_revs += rp.revolutions;
                qp_real rr[3];
                trim_residuals(mode, p.shaft_angle_rad, rp.ct, rp.beta_1c_rad, rp.beta_1s_rad, ct_t, alpha_tpp_rad, rr);
                for (unsigned m = 0; m < nu; m++) J[m][j] = (rr[m] - res[m]) / h;
                if (j == nu - 1) have_j = true;
            }
            if (fd || J[0][0] > QP_C(0.0)) break;
            have_j = false;
        }
        qp_real dx[3] = {-res[0], -res[1], -res[2]}, A[MAX_STATE + 1][MAX_STATE + 1];
        for (unsigned m = 0; m < nu; m++)
            for (unsigned j = 0; j < nu; j++) A[m][j] = J[m][j];
        for (unsigned j = 0; j < nu; j++) {
            u_prev[j] = *u[j];
            res_prev[j] = res[j];
        }
        nrm_prev = nrm;
        first = false;
        for (unsigned m = 0; m < nu; m++)
            for (unsigned j = 0; j < nu; j++) ws->trim_jac[m][j] = J[m][j];
        ws->trim_jac_mode = (uint8_t)(1u + (unsigned)mode);
        if (!(J[0][0] > QP_C(0.0))) {
            /* thrust does not rise with collective: past blade stall. Newton would climb further
             * up the stalled branch; step the collective down instead and start afresh. */
            o.collective_rad -= QP_C(3.0) * QP_DEG;
            have_j = false;
            ws->trim_jac_mode = 0;
            continue;
        }
        if (!solve_dense(nu, A, dx)) {
            ws->trim_jac_mode = 0;
            break;
        }
        for (unsigned j = 0; j < nu; j++) *u[j] += qp_clamp(dx[j], QP_C(-3.0) * QP_DEG, QP_C(3.0) * QP_DEG);
        if (qp_fabs(o.collective_rad) > QP_C(0.7) || qp_fabs(o.shaft_angle_rad) > QP_C(0.7)) break;
    }
    r.trim_iterations = (uint16_t)it;
    r.trim_solves = (uint16_t)n_solves;
    r.trim_revolutions = n_revs;
    *op = o;
    *out = r;
    return best_st | QP_WARN_NOT_CONVERGED;
}
