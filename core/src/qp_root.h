/* Private: numerics shared by the solvers: a bracketed scalar root finder (Brent's method) and a
 * small dense linear solve for Newton steps. */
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

/*
 * Solve a x = b in place for an n x n matrix stored row-major with row stride `stride` (Gaussian
 * elimination, partial pivoting; a and b are overwritten, the solution is left in b). Returns
 * false for a (numerically) singular matrix. For the Newton steps of the trims (n <= 7).
 */
bool qp_solve_dense(unsigned n, qp_real *a, unsigned stride, qp_real *b);

/*
 * Broyden's (good) update of an n x n Jacobian (row-major, row stride `stride`) with the step
 * dx = x_new - x_old and the change of the residuals f_new - f_old: J += (df - J dx) dx^T / |dx|^2.
 * Nothing happens for a zero step.
 */
void qp_broyden_update(unsigned n, qp_real *j, unsigned stride, const qp_real *x_new, const qp_real *x_old,
                       const qp_real *f_new, const qp_real *f_old);

#endif
