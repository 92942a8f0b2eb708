/* Private to core: the airfoil lookup's common path, inlined into the solvers' inner loops (the
 * forward blade element, the hover annulus residual), with a per-station Reynolds hint. The
 * general path (angle wrap, clamping, C81 tables, compressibility) is qp_airfoil_coeffs_general
 * in qp_airfoil.c; both share the helpers below, so a hinted lookup equals an unhinted one bit
 * for bit, whatever the hint held. */
#ifndef QP_AIRFOIL_LOOKUP_H
#define QP_AIRFOIL_LOOKUP_H

#include "qp_airfoil.h"
#include "qp_math.h"

#include <string.h>

/* Where the last lookup at a station found its Reynolds number (the lower grid index): Re moves
 * slowly along azimuth and within an annulus solve, so the search starts there. Any value is
 * valid (it is only where the search starts); zero-initialised is the cold start. */
typedef struct {
    uint8_t i_re;
} qp_airfoil_hint;

/* ln Re as the lookup has always taken it (libm), for the bit-identical path. */
static inline qp_real qp_airfoil_ln_re(qp_real reynolds)
{
    return reynolds > QP_C(0.0) ? qp_log(reynolds) : -QP_HUGE; /* ln(0) is -inf: below every grid */
}

/*
 * A cheaper ln Re for the forward blade element (once per element and azimuth step). Float
 * builds: x = 2^e m with m in [sqrt(1/2), sqrt(2)), ln m = 2 atanh(s), s = (m - 1) / (m + 1),
 * |s| <= 0.1716, by its series to s^7 (the next term, 2 s^9 / 9, is below 2.6e-8), ln 2 split
 * so that one rounding remains: within 1.1e-6 of double-precision log over [1, 1e9], as libm's
 * logf (0.96e-6; tests/core/test_airfoil_internal.c). A first version without the split (2e-6)
 * sent four of 75 trims at 45 m/s to the nested fallback, one to a stalled answer
 * (docs/profile.md). It reads any bit pattern: NaN, infinite, zero, negative and subnormal inputs
 * give values below -87 or above 88, outside every Reynolds grid, so they reach the general
 * path's checks. Double builds: log.
 */
#ifdef QP_REAL_DOUBLE
static inline qp_real qp_airfoil_ln_re_fast(qp_real x) { return qp_airfoil_ln_re(x); }
#else
static inline float qp_airfoil_ln_re_fast(float x)
{
    uint32_t b;
    memcpy(&b, &x, sizeof b);
    int e = (int)(b >> 23) - 127;
    b = (b & 0x007fffffu) | 0x3f800000u;
    float m;
    memcpy(&m, &b, sizeof m); /* [1, 2) */
    if (m > 1.41421356f) {
        m *= 0.5f;
        e++;
    }
    float s = (m - 1.0f) / (m + 1.0f), s2 = s * s;
    float p = s2 * (0.333333333f + s2 * (0.2f + s2 * 0.142857143f));
    /* ln 2 split so that e ln2_hi is exact: one rounding, at the end */
    float fe = (float)e;
    return fe * 0.693145752f + (fe * 1.42860677e-06f + (2.0f * s + 2.0f * s * p));
}
#endif

/* Alpha (degrees, in [-180, 180)) on the piecewise-uniform grid: lower index, weight, step (rad). */
static inline void qp_airfoil_alpha_index(qp_real a_deg, unsigned *idx, qp_real *frac, qp_real *step_rad)
{
    const qp_real in_deg = (qp_real)QP_TABLE_ALPHA_IN_DEG;
    const qp_real s_in = (qp_real)QP_TABLE_STEP_IN_DEG;
    const qp_real s_out = (qp_real)QP_TABLE_STEP_OUT_DEG;
    qp_real s;
    unsigned base, nseg;
    if (a_deg < -in_deg) {
        s = (a_deg + QP_C(180.0)) / s_out;
        base = 0;
        nseg = QP_TABLE_N_OUT;
        *step_rad = s_out * QP_DEG;
    } else if (a_deg <= in_deg) {
        s = (a_deg + in_deg) / s_in;
        base = QP_TABLE_N_OUT;
        nseg = QP_TABLE_N_IN - 1;
        *step_rad = s_in * QP_DEG;
    } else {
        s = (a_deg - in_deg) / s_out;
        base = QP_TABLE_N_OUT + QP_TABLE_N_IN - 1;
        nseg = QP_TABLE_N_OUT;
        *step_rad = s_out * QP_DEG;
    }
    /* s >= 0 up to rounding: truncation is the floor once clamped (no floorf call) */
    int i = s > QP_C(0.0) ? (int)s : 0;
    if (i > (int)nseg - 1) i = (int)nseg - 1;
    *idx = base + (unsigned)i;
    *frac = qp_clamp(s - (qp_real)i, QP_C(0.0), QP_C(1.0));
}

/* Locate x on an ascending axis of n >= 1 points, starting from *hint (updated): lower index and
 * weight; true when x lies outside by more than 1e-6 (the axes are float, so a double build
 * would otherwise warn at a grid point such as Re = 50000 exactly). Outside, the end clamps. */
static inline bool qp_airfoil_axis_locate(const float *ax, unsigned n, qp_real x, uint8_t *hint, unsigned *i0,
                                          qp_real *w)
{
    const qp_real tol = QP_C(1e-6);
    if (n == 1) {
        *i0 = 0;
        *w = QP_C(0.0);
        return false;
    }
    if (!(x > (qp_real)ax[0])) {
        *i0 = 0;
        *w = QP_C(0.0);
        return x < (qp_real)ax[0] - tol;
    }
    if (!(x < (qp_real)ax[n - 1])) {
        *i0 = n - 2;
        *w = QP_C(1.0);
        return x > (qp_real)ax[n - 1] + tol;
    }
    /* ax[0] < x < ax[n-1]: both walks stop inside [0, n-2] */
    unsigned i = *hint <= n - 2 ? *hint : n - 2;
    while (x < (qp_real)ax[i]) i--;
    while (x >= (qp_real)ax[i + 1]) i++;
    *hint = (uint8_t)i;
    *i0 = i;
    *w = (x - (qp_real)ax[i]) / ((qp_real)ax[i + 1] - (qp_real)ax[i]);
    return false;
}

/* Bilinear blend of an XFOIL table (no Mach axis): alpha weight fa in the cells at b0 (Reynolds
 * weight 1 - w1) and b1 (w1). */
static inline void qp_airfoil_blend_cells(const qp_airfoil_table *t, size_t b0, size_t b1, qp_real fa, qp_real w1,
                                          qp_real step_rad, qp_coeffs *out)
{
    qp_real w0 = QP_C(1.0) - w1;
    qp_real l0 = w0 * (qp_real)t->cl[b0] + w1 * (qp_real)t->cl[b1];
    qp_real l1 = w0 * (qp_real)t->cl[b0 + 1] + w1 * (qp_real)t->cl[b1 + 1];
    qp_real d0 = w0 * (qp_real)t->cd[b0] + w1 * (qp_real)t->cd[b1];
    qp_real d1 = w0 * (qp_real)t->cd[b0 + 1] + w1 * (qp_real)t->cd[b1 + 1];
    qp_real m0 = w0 * (qp_real)t->cm[b0] + w1 * (qp_real)t->cm[b1];
    qp_real m1 = w0 * (qp_real)t->cm[b0 + 1] + w1 * (qp_real)t->cm[b1 + 1];
    out->cl = l0 + fa * (l1 - l0);
    out->cd = d0 + fa * (d1 - d0);
    out->cm = m0 + fa * (m1 - m0);
    out->dcl_dalpha = (l1 - l0) / step_rad;
}

/* The same from the alpha cell ia and Reynolds column ir with weight wr (one column: n_re = 1). */
static inline void qp_airfoil_blend_xfoil(const qp_airfoil_table *t, unsigned ia, qp_real fa, qp_real step_rad,
                                          unsigned ir, qp_real wr, qp_coeffs *out)
{
    size_t b0 = (size_t)ir * QP_TABLE_N_ALPHA + ia, b1 = t->n_re > 1 ? b0 + QP_TABLE_N_ALPHA : b0;
    qp_airfoil_blend_cells(t, b0, b1, fa, t->n_re > 1 ? wr : QP_C(0.0), step_rad, out);
}

/*
 * Kaplan's second-order rule for an elliptic cylinder of thickness ratio tau, as quoted by the
 * reference design: factor = mu + tau/(1+tau) * (mu (mu - 1) + (gamma+1)/4 (mu^2 - 1)^2),
 * mu = 1/sqrt(1 - M^2). It reduces to Prandtl-Glauert (mu) for tau = 0 and exceeds it for thick
 * sections, growing like M^4/beta^4; see README "Compressibility" for what was and was not checked.
 * qp_compressibility_factor without its NULL check, inline in the lookup.
 */
static inline qp_status qp_airfoil_compress(qp_compressibility model, qp_real mach, qp_real thickness_ratio,
                                            qp_real *factor)
{
    if (!qp_finite(mach) || !qp_finite(thickness_ratio)) return QP_ERR_NONFINITE;
    if (mach < QP_C(0.0) || thickness_ratio < QP_C(0.0)) return QP_ERR_RANGE;
    qp_status st = QP_OK;
    if (model == QP_COMPRESS_NONE) {
        *factor = QP_C(1.0);
        return QP_OK;
    }
    if (model != QP_COMPRESS_PRANDTL_GLAUERT && model != QP_COMPRESS_KAPLAN) return QP_ERR_RANGE;
    qp_real m = mach;
    if (m > (qp_real)QP_MACH_CORRECTION_MAX) {
        m = (qp_real)QP_MACH_CORRECTION_MAX;
        st = QP_WARN_MACH_CLAMPED;
    }
    qp_real mu = QP_C(1.0) / qp_sqrt(QP_C(1.0) - m * m);
    if (model == QP_COMPRESS_PRANDTL_GLAUERT) {
        *factor = mu;
    } else {
        const qp_real gamma = QP_C(1.4);
        qp_real tau = thickness_ratio;
        qp_real m2 = mu * mu - QP_C(1.0);
        *factor = mu + tau / (QP_C(1.0) + tau) *
                           (mu * (mu - QP_C(1.0)) + (gamma + QP_C(1.0)) * QP_C(0.25) * m2 * m2);
    }
    return st;
}

/* Everything qp_airfoil_coeffs does, from any hint, with ln_re the caller's ln Re (the Reynolds
 * number itself is still checked: finite, not negative). qp_airfoil.c. */
qp_status qp_airfoil_coeffs_general(const qp_airfoil_table *t, qp_real alpha_rad, qp_real reynolds, qp_real ln_re,
                                    qp_real mach, const qp_airfoil_options *options, qp_airfoil_hint *hint,
                                    qp_coeffs *out);

/* Whether lookups in table t with options can take qp_airfoil_lookup_plain: an XFOIL table
 * (no Mach axis, at least two Reynolds numbers) and no compressibility correction. Once per
 * solve and station. */
static inline bool qp_airfoil_is_plain(const qp_airfoil_table *t, const qp_airfoil_options *options)
{
    return t->n_mach == 1 && t->n_re >= 2 && (options == NULL || options->compressibility == QP_COMPRESS_NONE);
}

/*
 * The lookup for a table with qp_airfoil_is_plain true (t, out not NULL), a hint, and ln_re the
 * caller's ln Re; what qp_airfoil_coeffs does, except the Mach number's check (not read here: the
 * general path makes it). Inline: alpha within the fine +-25 deg part of the
 * grid and ln_re strictly inside the hinted Reynolds interval or one of its neighbours (no NaN
 * passes); the rest through the general path, which shares the helpers, so the result is the same
 * either way and does not depend on the hint. With ln_re = qp_airfoil_ln_re(reynolds) it equals
 * qp_airfoil_coeffs bit for bit.
 */
static inline qp_status qp_airfoil_lookup_plain(const qp_airfoil_table *t, qp_real alpha_rad, qp_real reynolds,
                                                qp_real ln_re, qp_real mach, const qp_airfoil_options *options,
                                                qp_airfoil_hint *hint, qp_coeffs *out)
{
    const qp_real in_deg = (qp_real)QP_TABLE_ALPHA_IN_DEG;
    const float *ax = t->log_re;
    unsigned ir = hint->i_re;
    qp_real a_deg = alpha_rad / QP_DEG;
    if (!(a_deg >= -in_deg && a_deg <= in_deg) || ir + 1u >= t->n_re)
        return qp_airfoil_coeffs_general(t, alpha_rad, reynolds, ln_re, mach, options, hint, out);
    qp_real lo = (qp_real)ax[ir], hi = (qp_real)ax[ir + 1];
    if (!(ln_re > lo)) { /* the interval below, if ln_re lies strictly inside it */
        if (ir == 0 || !(ln_re < lo && ln_re > (qp_real)ax[ir - 1]))
            return qp_airfoil_coeffs_general(t, alpha_rad, reynolds, ln_re, mach, options, hint, out);
        ir--;
        hi = lo;
        lo = (qp_real)ax[ir];
        hint->i_re = (uint8_t)ir;
    } else if (!(ln_re < hi)) { /* the interval above, likewise */
        if (ir + 2u >= t->n_re || !(ln_re > hi && ln_re < (qp_real)ax[ir + 2]))
            return qp_airfoil_coeffs_general(t, alpha_rad, reynolds, ln_re, mach, options, hint, out);
        ir++;
        lo = hi;
        hi = (qp_real)ax[ir + 1];
        hint->i_re = (uint8_t)ir;
    }
    /* as qp_airfoil_alpha_index and qp_airfoil_axis_locate there, without the tests that cannot
     * trigger here: a_deg + 25 >= 0, the index at most 100 */
    qp_real s = (a_deg + in_deg) / (qp_real)QP_TABLE_STEP_IN_DEG;
    int i = (int)s;
    if (i > QP_TABLE_N_IN - 2) i = QP_TABLE_N_IN - 2;
    size_t b0 = (size_t)ir * QP_TABLE_N_ALPHA + QP_TABLE_N_OUT + (unsigned)i; /* n_re >= 2 */
    qp_airfoil_blend_cells(t, b0, b0 + QP_TABLE_N_ALPHA, qp_min(s - (qp_real)i, QP_C(1.0)), (ln_re - lo) / (hi - lo),
                           (qp_real)QP_TABLE_STEP_IN_DEG * QP_DEG, out);
    return QP_OK;
}

/* qp_airfoil_coeffs (bit for bit) for any table and options, t and out not NULL, with a hint. */
static inline qp_status qp_airfoil_lookup(const qp_airfoil_table *t, qp_real alpha_rad, qp_real reynolds,
                                          qp_real mach, const qp_airfoil_options *options, qp_airfoil_hint *hint,
                                          qp_coeffs *out)
{
    qp_real ln_re = qp_airfoil_ln_re(reynolds);
    if (!qp_airfoil_is_plain(t, options))
        return qp_airfoil_coeffs_general(t, alpha_rad, reynolds, ln_re, mach, options, hint, out);
    return qp_airfoil_lookup_plain(t, alpha_rad, reynolds, ln_re, mach, options, hint, out);
}

#endif
