/* Private: bracketed scalar root finder (Brent's method) shared by the solvers. */
#ifndef QP_ROOT_H
#define QP_ROOT_H

#include "qp_types.h"

/* f(x) for the root finder; returns a status (warnings are accumulated, errors abort). */
typedef qp_status (*qp_root_fn)(void *ctx, qp_real x, qp_real *f);

/*
 * Brent's method on [a, b] with f(a) f(b) <= 0 (fa, fb given). Stops when the bracket is below
 * xtol, |f| <= ftol, or after max_evals evaluations (QP_WARN_NOT_CONVERGED, root = best point).
 * Worst case: max_evals evaluations of f.
 */
qp_status qp_root_brent(qp_root_fn fn, void *ctx, qp_real a, qp_real fa, qp_real b, qp_real fb,
                        qp_real xtol, qp_real ftol, unsigned max_evals, qp_real *root,
                        unsigned *evals);

#endif
