/* Airfoil table lookup: constant-time in alpha, linear in ln(Re) and Mach, with corrections. */
#include "qp_airfoil_lookup.h"

const char *qp_status_str(qp_status s)
{
    switch (s) {
    case QP_OK: return "ok";
    case QP_ERR_NULL: return "null pointer";
    case QP_ERR_NONFINITE: return "non-finite input";
    case QP_ERR_RANGE: return "input out of range";
    case QP_ERR_CONFIG: return "invalid configuration";
    case QP_ERR_TABLE: return "malformed airfoil table";
    case QP_ERR_NO_SOLUTION: return "no solution";
    default: break;
    }
    if (s < 0) return "unknown error";
    if (s & QP_WARN_RE_CLAMPED) return "Reynolds number clamped to table";
    if (s & QP_WARN_MACH_CLAMPED) return "Mach number clamped";
    if (s & QP_WARN_NOT_CONVERGED) return "not converged (best estimate)";
    if (s & QP_WARN_STALL) return "stall: target beyond maximum";
    if (s & QP_WARN_VORTEX_RING) return "vortex-ring state";
    if (s & QP_WARN_NO_LIFT) return "annulus without lift";
    if (s & QP_WARN_MODEL_RANGE) return "model outside validity range";
    return "warning";
}

static bool ascending_finite(const float *v, unsigned n)
{
    for (unsigned i = 0; i < n; i++) {
        if (!isfinite(v[i])) return false;
        if (i > 0 && !(v[i] > v[i - 1])) return false;
    }
    return true;
}

qp_status qp_airfoil_validate(const qp_airfoil_table *table)
{
    const qp_airfoil_table *t = table;
    if (t == NULL) return QP_ERR_NULL;
    if (t->cl == NULL || t->cd == NULL || t->cm == NULL || t->log_re == NULL || t->mach == NULL)
        return QP_ERR_TABLE;
    if (t->n_alpha != QP_TABLE_N_ALPHA) return QP_ERR_TABLE;
    if (t->n_re < 1 || t->n_re > QP_TABLE_MAX_RE) return QP_ERR_TABLE;
    if (t->n_mach < 1 || t->n_mach > QP_TABLE_MAX_MACH) return QP_ERR_TABLE;
    if (!(t->thickness_ratio > 0.0f && t->thickness_ratio < 0.5f)) return QP_ERR_TABLE;
    if (!ascending_finite(t->log_re, t->n_re) || !ascending_finite(t->mach, t->n_mach))
        return QP_ERR_TABLE;
    if (t->mach[0] < 0.0f || t->mach[t->n_mach - 1] >= 1.0f) return QP_ERR_TABLE;
    unsigned n = (unsigned)t->n_re * t->n_mach * QP_TABLE_N_ALPHA;
    for (unsigned i = 0; i < n; i++) {
        if (!isfinite(t->cl[i]) || !isfinite(t->cd[i]) || !isfinite(t->cm[i])) return QP_ERR_TABLE;
        if (t->cd[i] <= 0.0f) return QP_ERR_TABLE;
    }
    return QP_OK;
}

qp_status qp_compressibility_factor(qp_compressibility model, qp_real mach, qp_real thickness_ratio,
                                    qp_real *factor)
{
    if (factor == NULL) return QP_ERR_NULL;
    return qp_airfoil_compress(model, mach, thickness_ratio, factor);
}

/* The general path: the checks, the wrap, C81 tables (Mach axis), compressibility. */
qp_status qp_airfoil_coeffs_general(const qp_airfoil_table *t, qp_real alpha_rad, qp_real reynolds, qp_real ln_re,
                                    qp_real mach, const qp_airfoil_options *options, qp_airfoil_hint *hint,
                                    qp_coeffs *out)
{
    if (!qp_finite(alpha_rad) || !qp_finite(reynolds) || !qp_finite(mach)) return QP_ERR_NONFINITE;
    if (reynolds < QP_C(0.0) || mach < QP_C(0.0)) return QP_ERR_RANGE;
    qp_status st = QP_OK;
    if (t->n_mach == 1 && t->n_re >= 2 && options != NULL &&
        (options->compressibility == QP_COMPRESS_PRANDTL_GLAUERT || options->compressibility == QP_COMPRESS_KAPLAN)) {
        /* a correction on an XFOIL table: the uncorrected lookup (inline when alpha and the hint
         * allow), then the factor, as below */
        qp_real k;
        st = qp_airfoil_compress(options->compressibility, mach, (qp_real)t->thickness_ratio, &k);
        if (QP_IS_ERROR(st)) return st;
        qp_coeffs c;
        qp_status s = qp_airfoil_lookup_plain(t, alpha_rad, reynolds, ln_re, mach, NULL, hint, &c);
        if (QP_IS_ERROR(s)) return s;
        c.cl *= k;
        c.cm *= k;
        c.dcl_dalpha *= k;
        *out = c;
        return st | s;
    }

    /* Wrap to [-pi, pi): fmod-free so float and double builds behave alike. */
    qp_real a = alpha_rad;
    if (a < -QP_PI || a >= QP_PI) {
        /* beyond this the wrap loses the angle (and the index conversion would overflow) */
        if (qp_fabs(a) > (qp_real)QP_AIRFOIL_MAX_ABS_ALPHA_RAD) return QP_ERR_RANGE;
        const qp_real two_pi = QP_C(2.0) * QP_PI;
        a -= two_pi * qp_floor((a + QP_PI) / two_pi);
        if (a >= QP_PI) a -= two_pi; /* rounding at the seam */
        if (a < -QP_PI) a = -QP_PI;
    }
    unsigned ia;
    qp_real fa, step_rad;
    qp_airfoil_alpha_index(a / QP_DEG, &ia, &fa, &step_rad);

    unsigned ir, im;
    qp_real wr, wm;
    uint8_t hint_m = 0;
    if (qp_airfoil_axis_locate(t->log_re, t->n_re, ln_re, &hint->i_re, &ir, &wr))
        st |= QP_WARN_RE_CLAMPED;
    if (qp_airfoil_axis_locate(t->mach, t->n_mach, mach, &hint_m, &im, &wm)) st |= QP_WARN_MACH_CLAMPED;

    qp_coeffs c;
    if (t->n_mach == 1) {
        /* XFOIL tables: as the inline path, then the compressibility correction */
        qp_airfoil_blend_xfoil(t, ia, fa, step_rad, ir, wr, &c);
        if (options != NULL && options->compressibility != QP_COMPRESS_NONE) {
            qp_real k;
            qp_status cs = qp_airfoil_compress(options->compressibility, mach, (qp_real)t->thickness_ratio, &k);
            if (QP_IS_ERROR(cs)) return cs;
            st |= cs;
            c.cl *= k;
            c.cm *= k;
            c.dcl_dalpha *= k;
        }
        *out = c;
        return st;
    }
    /* C81 tables ignore the option, but a value that is no qp_compressibility is an error */
    if (options != NULL && options->compressibility != QP_COMPRESS_NONE &&
        options->compressibility != QP_COMPRESS_PRANDTL_GLAUERT && options->compressibility != QP_COMPRESS_KAPLAN)
        return QP_ERR_RANGE;
    qp_real cl = QP_C(0.0), cd = QP_C(0.0), cm = QP_C(0.0), dcl = QP_C(0.0);
    unsigned nr = t->n_re > 1 ? 2u : 1u;
    unsigned nm = t->n_mach > 1 ? 2u : 1u;
    for (unsigned jr = 0; jr < nr; jr++) {
        qp_real wjr = nr == 1 ? QP_C(1.0) : (jr == 0 ? QP_C(1.0) - wr : wr);
        for (unsigned jm = 0; jm < nm; jm++) {
            qp_real wjm = nm == 1 ? QP_C(1.0) : (jm == 0 ? QP_C(1.0) - wm : wm);
            qp_real w = wjr * wjm;
            size_t base = ((size_t)(ir + jr) * t->n_mach + (im + jm)) * QP_TABLE_N_ALPHA + ia;
            qp_real l0 = (qp_real)t->cl[base], l1 = (qp_real)t->cl[base + 1];
            cl += w * (l0 + fa * (l1 - l0));
            dcl += w * (l1 - l0);
            qp_real d0 = (qp_real)t->cd[base], d1 = (qp_real)t->cd[base + 1];
            cd += w * (d0 + fa * (d1 - d0));
            qp_real m0 = (qp_real)t->cm[base], m1 = (qp_real)t->cm[base + 1];
            cm += w * (m0 + fa * (m1 - m0));
        }
    }
    out->cl = cl;
    out->cd = cd;
    out->cm = cm;
    out->dcl_dalpha = dcl / step_rad;
    return st;
}

qp_status qp_airfoil_coeffs(const qp_airfoil_table *table, qp_real alpha_rad, qp_real reynolds, qp_real mach,
                            const qp_airfoil_options *options, qp_coeffs *out)
{
    if (table == NULL || out == NULL) return QP_ERR_NULL;
    /* the general path repeats the checks; here they come first, as they always have, and
     * cover the Mach number, which the inline path does not read */
    if (!qp_finite(alpha_rad) || !qp_finite(reynolds) || !qp_finite(mach)) return QP_ERR_NONFINITE;
    if (reynolds < QP_C(0.0) || mach < QP_C(0.0)) return QP_ERR_RANGE;
    /* no hint to start from: the general path directly (the same helpers as the inline one) */
    qp_airfoil_hint hint = {0};
    return qp_airfoil_coeffs_general(table, alpha_rad, reynolds, qp_airfoil_ln_re(reynolds), mach, options, &hint, out);
}
