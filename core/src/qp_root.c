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
