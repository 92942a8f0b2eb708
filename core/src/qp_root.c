/* Brent's bracketed root finder: inverse quadratic / secant steps guarded by bisection. */
#include "qp_root.h"
#include "qp_math.h"

qp_status qp_root_brent(qp_root_fn fn, void *ctx, qp_real a, qp_real fa, qp_real b, qp_real fb,
                        qp_real xtol, qp_real ftol, unsigned max_evals, qp_real *root,
                        unsigned *evals)
{
    qp_status st = QP_OK;
    unsigned n = 0;
    if (fa == QP_C(0.0)) {
        *root = a;
        *evals = 0;
        return QP_OK;
    }
    qp_real c = a, fc = fa, d = b - a, e = d;
    for (;;) {
        if ((fb > QP_C(0.0) && fc > QP_C(0.0)) || (fb < QP_C(0.0) && fc < QP_C(0.0))) {
            c = a;
            fc = fa;
            d = e = b - a;
        }
        if (qp_fabs(fc) < qp_fabs(fb)) {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        qp_real tol1 = QP_C(2.0) * QP_EPS * qp_fabs(b) + QP_C(0.5) * xtol;
        qp_real xm = QP_C(0.5) * (c - b);
        if (qp_fabs(xm) <= tol1 || qp_fabs(fb) <= ftol) break;
        if (n >= max_evals) {
            st |= QP_WARN_NOT_CONVERGED;
            break;
        }
        if (qp_fabs(e) >= tol1 && qp_fabs(fa) > qp_fabs(fb)) {
            qp_real s = fb / fa, p, q;
            if (a == c) {
                p = QP_C(2.0) * xm * s;
                q = QP_C(1.0) - s;
            } else {
                qp_real qq = fa / fc, r = fb / fc;
                p = s * (QP_C(2.0) * xm * qq * (qq - r) - (b - a) * (r - QP_C(1.0)));
                q = (qq - QP_C(1.0)) * (r - QP_C(1.0)) * (s - QP_C(1.0));
            }
            if (p > QP_C(0.0)) q = -q;
            p = qp_fabs(p);
            qp_real m1 = QP_C(3.0) * xm * q - qp_fabs(tol1 * q), m2 = qp_fabs(e * q);
            if (QP_C(2.0) * p < qp_min(m1, m2)) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += qp_fabs(d) > tol1 ? d : (xm > QP_C(0.0) ? tol1 : -tol1);
        qp_status s2 = fn(ctx, b, &fb);
        n++;
        if (QP_IS_ERROR(s2)) {
            *evals = n;
            return s2;
        }
        st |= s2;
    }
    *root = b;
    *evals = n;
    return st;
}

bool qp_solve_dense(unsigned n, qp_real *a, unsigned stride, qp_real *b)
{
    for (unsigned col = 0; col < n; col++) {
        unsigned piv = col;
        for (unsigned r = col + 1; r < n; r++)
            if (qp_fabs(a[r * stride + col]) > qp_fabs(a[piv * stride + col])) piv = r;
        if (!(qp_fabs(a[piv * stride + col]) > QP_C(1e-20))) return false;
        for (unsigned k = 0; k < n; k++) {
            qp_real t = a[col * stride + k];
            a[col * stride + k] = a[piv * stride + k];
            a[piv * stride + k] = t;
        }
        qp_real t = b[col];
        b[col] = b[piv];
        b[piv] = t;
        for (unsigned r = col + 1; r < n; r++) {
            qp_real f = a[r * stride + col] / a[col * stride + col];
            for (unsigned k = col; k < n; k++) a[r * stride + k] -= f * a[col * stride + k];
            b[r] -= f * b[col];
        }
    }
    for (int r = (int)n - 1; r >= 0; r--) {
        qp_real acc = b[r];
        for (unsigned k = (unsigned)r + 1; k < n; k++) acc -= a[(unsigned)r * stride + k] * b[k];
        b[r] = acc / a[(unsigned)r * stride + (unsigned)r];
    }
    return true;
}

void qp_broyden_update(unsigned n, qp_real *j, unsigned stride, const qp_real *x_new, const qp_real *x_old,
                       const qp_real *f_new, const qp_real *f_old)
{
    qp_real dx[8], dxx = QP_C(0.0);
    if (n > 8) return;
    for (unsigned k = 0; k < n; k++) {
        dx[k] = x_new[k] - x_old[k];
        dxx += dx[k] * dx[k];
    }
    if (!(dxx > QP_C(0.0))) return;
    for (unsigned r = 0; r < n; r++) {
        qp_real jd = QP_C(0.0);
        for (unsigned k = 0; k < n; k++) jd += j[r * stride + k] * dx[k];
        qp_real w = (f_new[r] - f_old[r] - jd) / dxx;
        for (unsigned k = 0; k < n; k++) j[r * stride + k] += w * dx[k];
    }
}
