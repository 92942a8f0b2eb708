/* The airfoil lookup's inline path and hints (core/src/qp_airfoil_lookup.h): equal bit for bit to
 * the lookup as it was before them, whatever the hint; the forward blade element's cheaper ln Re
 * and the error it brings. */
#include "qp_test.h"
#include "qp_airfoil_lookup.h"
#include "qp_tables.h"

#define PI 3.14159265358979323846

/* ---- the lookup as it was at 64cacd2 (core/src/qp_airfoil.c), the reference ---- */

/* Locate alpha (degrees, already in [-180, 180)) on the piecewise-uniform grid. */
static void ref_alpha_index(qp_real a_deg, unsigned *idx, qp_real *frac, qp_real *step_rad)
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
    qp_real fl = qp_floor(s);
    int i = (int)fl;
    if (i < 0) i = 0;
    if (i > (int)nseg - 1) i = (int)nseg - 1;
    *idx = base + (unsigned)i;
    *frac = qp_clamp(s - (qp_real)i, QP_C(0.0), QP_C(1.0));
}

/* Locate x on an ascending axis; returns lower index and weight, flags clamping. Values within
 * 1e-6 of an end count as inside: the axes are stored as float, so a double build would
 * otherwise warn at a grid point such as Re = 50000 exactly. */
static bool ref_axis_locate(const float *ax, unsigned n, qp_real x, unsigned *i0, qp_real *w)
{
    const qp_real tol = QP_C(1e-6);
    if (n == 1) {
        *i0 = 0;
        *w = QP_C(0.0);
        return false;
    }
    if (x <= (qp_real)ax[0]) {
        *i0 = 0;
        *w = QP_C(0.0);
        return x < (qp_real)ax[0] - tol;
    }
    if (x >= (qp_real)ax[n - 1]) {
        *i0 = n - 2;
        *w = QP_C(1.0);
        return x > (qp_real)ax[n - 1] + tol;
    }
    unsigned i = 0;
    while (i + 2 < n && x >= (qp_real)ax[i + 1]) i++;
    *i0 = i;
    *w = (x - (qp_real)ax[i]) / ((qp_real)ax[i + 1] - (qp_real)ax[i]);
    return false;
}

static qp_status ref_coeffs(const qp_airfoil_table *table, qp_real alpha_rad, qp_real reynolds,
                            qp_real mach, const qp_airfoil_options *options, qp_coeffs *out)
{
    const qp_airfoil_table *t = table;
    if (t == NULL || out == NULL) return QP_ERR_NULL;
    if (!qp_finite(alpha_rad) || !qp_finite(reynolds) || !qp_finite(mach)) return QP_ERR_NONFINITE;
    if (reynolds < QP_C(0.0) || mach < QP_C(0.0)) return QP_ERR_RANGE;
    qp_status st = QP_OK;

    /* Wrap to [-pi, pi): fmod-free so float and double builds behave alike. The checks sit off
     * the common path (angles in range, XFOIL tables): one lookup is a few hundred instructions. */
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
    ref_alpha_index(a / QP_DEG, &ia, &fa, &step_rad);

    unsigned ir, im;
    qp_real wr, wm;
    /* ln(0) is -inf: Re below the first grid point is detected before taking the log. */
    qp_real lre = reynolds > QP_C(0.0) ? qp_log(reynolds) : -QP_HUGE;
    if (ref_axis_locate(t->log_re, t->n_re, lre, &ir, &wr)) st |= QP_WARN_RE_CLAMPED;
    if (ref_axis_locate(t->mach, t->n_mach, mach, &im, &wm)) st |= QP_WARN_MACH_CLAMPED;

    qp_real cl = QP_C(0.0), cd = QP_C(0.0), cm = QP_C(0.0), dcl = QP_C(0.0);
    if (t->n_mach == 1) {
        /* the common case (XFOIL tables): two Reynolds columns, no Mach axis */
        size_t b0 = (size_t)ir * QP_TABLE_N_ALPHA + ia, b1 = t->n_re > 1 ? b0 + QP_TABLE_N_ALPHA : b0;
        qp_real w1 = t->n_re > 1 ? wr : QP_C(0.0), w0 = QP_C(1.0) - w1;
        qp_real l0 = w0 * (qp_real)t->cl[b0] + w1 * (qp_real)t->cl[b1];
        qp_real l1 = w0 * (qp_real)t->cl[b0 + 1] + w1 * (qp_real)t->cl[b1 + 1];
        qp_real d0 = w0 * (qp_real)t->cd[b0] + w1 * (qp_real)t->cd[b1];
        qp_real d1 = w0 * (qp_real)t->cd[b0 + 1] + w1 * (qp_real)t->cd[b1 + 1];
        qp_real m0 = w0 * (qp_real)t->cm[b0] + w1 * (qp_real)t->cm[b1];
        qp_real m1 = w0 * (qp_real)t->cm[b0 + 1] + w1 * (qp_real)t->cm[b1 + 1];
        cl = l0 + fa * (l1 - l0);
        dcl = l1 - l0;
        cd = d0 + fa * (d1 - d0);
        cm = m0 + fa * (m1 - m0);
    } else {
        /* C81 tables ignore the option, but a value that is no qp_compressibility is an error */
        if (options != NULL && options->compressibility != QP_COMPRESS_NONE &&
            options->compressibility != QP_COMPRESS_PRANDTL_GLAUERT && options->compressibility != QP_COMPRESS_KAPLAN)
            return QP_ERR_RANGE;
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
    }
    dcl /= step_rad;

    if (t->n_mach == 1 && options != NULL && options->compressibility != QP_COMPRESS_NONE) {
        qp_real k;
        qp_status cs = qp_compressibility_factor(options->compressibility, mach,
                                                 (qp_real)t->thickness_ratio, &k);
        if (QP_IS_ERROR(cs)) return cs;
        st |= cs;
        cl *= k;
        cm *= k;
        dcl *= k;
    }
    out->cl = cl;
    out->cd = cd;
    out->cm = cm;
    out->dcl_dalpha = dcl;
    return st;
}

/* ---- the tests ---- */

static bool same(const qp_coeffs *a, const qp_coeffs *b)
{
    return memcmp(&a->cl, &b->cl, sizeof a->cl) == 0 && memcmp(&a->cd, &b->cd, sizeof a->cd) == 0 &&
           memcmp(&a->cm, &b->cm, sizeof a->cm) == 0 && memcmp(&a->dcl_dalpha, &b->dcl_dalpha, sizeof a->dcl_dalpha) == 0;
}

/* A small table with a Mach axis (as C81 imports make them): 3 Re x 2 Mach. */
static float c81_cl[3 * 2 * QP_TABLE_N_ALPHA], c81_cd[3 * 2 * QP_TABLE_N_ALPHA], c81_cm[3 * 2 * QP_TABLE_N_ALPHA];
static const float c81_lre[3] = {11.0f, 12.0f, 13.5f}, c81_mach[2] = {0.2f, 0.6f};
static const qp_airfoil_table c81 = {"c81test", "test", 0.12f, 0.0f, 0.0f, 0.06f, 3, 2, QP_TABLE_N_ALPHA,
                                     c81_lre, c81_mach, c81_cl, c81_cd, c81_cm};
static void c81_fill(void)
{
    for (int j = 0; j < 3 * 2 * QP_TABLE_N_ALPHA; j++) {
        c81_cl[j] = (float)sin(0.037 * j);
        c81_cd[j] = 0.01f + (float)(0.001 * (j % 17));
        c81_cm[j] = (float)(-0.01 * cos(0.05 * j));
    }
}

/* Every table, alpha across and beyond [-pi, pi), Re across and beyond the grid, three Mach
 * numbers and the three corrections: qp_airfoil_coeffs, and qp_airfoil_lookup with a hint kept
 * along the sweep, one reset each time and one out of range, all equal the reference exactly
 * (values and statuses). */
static void test_equals_reference_bit_for_bit(void)
{
    c81_fill();
    const qp_compressibility comp[3] = {QP_COMPRESS_NONE, QP_COMPRESS_PRANDTL_GLAUERT, QP_COMPRESS_KAPLAN};
    const double mach[3] = {0.0, 0.35, 0.95};
    long n = 0, bad = 0, fast = 0;
    for (int ti = 0; ti <= QP_TABLES_COUNT; ti++) {
        const qp_airfoil_table *t = ti < QP_TABLES_COUNT ? qp_tables_all[ti] : &c81;
        for (int oc = 0; oc < 3; oc++) {
            qp_airfoil_options o = {comp[oc]};
            for (int mi = 0; mi < 3; mi++) {
                qp_airfoil_hint kept = {0};
                for (double a = -200.0; a <= 200.0; a += 0.61) {
                    for (double lr = 8.0; lr <= 16.5; lr += 0.23) {
                        qp_real al = (qp_real)(a * PI / 180.0), re = (qp_real)exp(lr), m = (qp_real)mach[mi];
                        qp_coeffs r0, r1, r2, r3;
                        memset(&r1, 0x55, sizeof r1);
                        qp_status s0 = ref_coeffs(t, al, re, m, &o, &r0);
                        qp_status s1 = qp_airfoil_coeffs(t, al, re, m, &o, &r1);
                        qp_airfoil_hint cold = {0}, wild = {255};
                        qp_status s2 = qp_airfoil_lookup(t, al, re, m, &o, &kept, &r2);
                        qp_status s3 = qp_airfoil_lookup(t, al, re, m, &o, (lr > 12 ? &wild : &cold), &r3);
                        n++;
                        if (s1 != s0 || s2 != s0 || s3 != s0 || (!QP_IS_ERROR(s0) && (!same(&r0, &r1) || !same(&r0, &r2) || !same(&r0, &r3))))
                            bad++;
                        if (qp_airfoil_is_plain(t, &o) && fabs(a) < 25) fast++;
                    }
                }
            }
        }
    }
    printf("  %ld lookups compared (%ld on the inline path's ground), %ld differ\n", n, fast, bad);
    CHECK(n > 500000 && fast > 50000);
    CHECK(bad == 0);
}

/* The errors and edge inputs the reference rejects or clamps: same statuses, same values. */
static void test_edges_equal_reference(void)
{
    const qp_real vals[] = {0.0f, -0.0f, 1e-30f, 0.5f, 1.0f, 5e4f, 2e6f, 1e9f, 1e30f, -1.0f, -1e5f,
                            (qp_real)INFINITY, (qp_real)-INFINITY, (qp_real)NAN};
    const qp_real alphas[] = {0.0f, (qp_real)(25 * PI / 180), (qp_real)(-25 * PI / 180), (qp_real)PI, (qp_real)-PI,
                              999.0f, 1001.0f, (qp_real)INFINITY, (qp_real)NAN};
    int bad = 0, n = 0;
    qp_airfoil_options o = {QP_COMPRESS_NONE};
    for (size_t i = 0; i < sizeof alphas / sizeof alphas[0]; i++)
        for (size_t j = 0; j < sizeof vals / sizeof vals[0]; j++)
            for (size_t k = 0; k < sizeof vals / sizeof vals[0]; k++) {
                qp_coeffs r0, r1;
                memset(&r0, 0, sizeof r0);
                memset(&r1, 0, sizeof r1);
                qp_status s0 = ref_coeffs(&qp_table_naca0012, alphas[i], vals[j], vals[k] * 1e-6f, &o, &r0);
                qp_status s1 = qp_airfoil_coeffs(&qp_table_naca0012, alphas[i], vals[j], vals[k] * 1e-6f, &o, &r1);
                n++;
                if (s0 != s1 || !same(&r0, &r1)) bad++;
            }
    CHECK(n == 9 * 14 * 14);
    CHECK(bad == 0);
}

/* The forward element's ln Re: within 1.1e-6 of double-precision log over [1, 1e9], as libm's
 * logf (printed beside it; the float spacing is 1.9e-6 above e^16); bad inputs land outside
 * every grid. */
static void test_fast_log(void)
{
    double worst = 0, worst_libm = 0;
    for (double lx = 0.0; lx <= 9.0 * log(10.0); lx += 1.3e-4) {
        qp_real x = (qp_real)exp(lx);
        double e = fabs((double)qp_airfoil_ln_re_fast(x) - log((double)x));
        if (e > worst) worst = e;
        e = fabs((double)qp_log(x) - log((double)x));
        if (e > worst_libm) worst_libm = e;
    }
    printf("  ln Re: largest error %.2e over [1, 1e9] (libm %.2e)\n", worst, worst_libm);
    CHECK(worst <= 1.1e-6);
#ifndef QP_REAL_DOUBLE
    const float badv[] = {0.0f, -0.0f, 1e-40f, -1.0f, -3e5f, INFINITY, -INFINITY, NAN, -NAN};
    for (size_t i = 0; i < sizeof badv / sizeof badv[0]; i++) {
        float l = qp_airfoil_ln_re_fast(badv[i]);
        CHECK(l < -87.0f || l > 88.0f);
    }
#endif
}

/* The error the cheaper ln Re brings into the coefficients, against the reference, across the
 * tables and grids: at most 3e-6 in Cl, 6e-7 in Cd, 5e-7 in Cm (float; zero in double builds,
 * where it is libm's log). */
static void test_fast_log_coefficient_error(void)
{
    double ecl = 0, ecd = 0, ecm = 0;
    for (int ti = 0; ti < QP_TABLES_COUNT; ti++) {
        const qp_airfoil_table *t = qp_tables_all[ti];
        qp_airfoil_hint h = {0};
        for (double a = -30.0; a <= 30.0; a += 0.37)
            for (double lr = 10.0; lr <= 15.0; lr += 0.013) {
                qp_real al = (qp_real)(a * PI / 180.0), re = (qp_real)exp(lr);
                qp_coeffs r0, r1;
                CHECK(!QP_IS_ERROR(ref_coeffs(t, al, re, 0, NULL, &r0)));
                qp_status s = qp_airfoil_lookup_plain(t, al, re, qp_airfoil_ln_re_fast(re), 0, NULL, &h, &r1);
                if (QP_IS_ERROR(s)) continue;
                ecl = fmax(ecl, fabs((double)r1.cl - (double)r0.cl));
                ecd = fmax(ecd, fabs((double)r1.cd - (double)r0.cd));
                ecm = fmax(ecm, fabs((double)r1.cm - (double)r0.cm));
            }
    }
    printf("  coefficients with the cheaper ln Re: largest error Cl %.2e, Cd %.2e, Cm %.2e\n", ecl, ecd, ecm);
    CHECK(ecl <= 3e-6);
    CHECK(ecd <= 6e-7);
    CHECK(ecm <= 5e-7);
}

int main(void)
{
    QT_RUN(test_equals_reference_bit_for_bit);
    QT_RUN(test_edges_equal_reference);
    QT_RUN(test_fast_log);
    QT_RUN(test_fast_log_coefficient_error);
    return qt_done();
}
