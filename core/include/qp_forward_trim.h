/* Qoptr forward flight, trim family: controls for a thrust (and flapping or tip-path-plane) target. */
#ifndef QP_FORWARD_TRIM_H
#define QP_FORWARD_TRIM_H

#include "qp_forward_solve.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    QP_TRIM_PRESCRIBED = 0,  /**< controls as given */
    QP_TRIM_THRUST = 1,      /**< collective for a thrust, shaft angle from alpha_TPP and flapping */
    QP_TRIM_WINDTUNNEL = 2,  /**< collective and cyclics for a thrust and zero 1/rev flapping */
    QP_TRIM_COLLECTIVE = 3   /**< collective for a thrust at the given shaft angle and cyclics (tail rotor) */
} qp_trim_mode;

/**
 * Trim. QP_TRIM_THRUST: op->shaft_angle_rad is replaced by alpha_tpp_rad - beta_1c (iterated,
 * starting from the workspace's last beta_1c when warm); QP_TRIM_COLLECTIVE: collective only,
 * shaft and cyclics as given (alpha_tpp_rad unused).
 * First a coupled Newton on (blade state at psi = 0, lambda0[, the lagged loads of Pitt-Peters
 * with moments], controls): each revolution gives the periodicity, momentum and trim residuals
 * together. Finite-difference Jacobian (n revolutions, at most 3 times), Broyden updates, the
 * Jacobian kept in the workspace for the next trim; steps bounded (3 deg of control) and
 * damped; at most 16 iterations. Where it does not converge, or finds thrust not rising with
 * collective (blade stall), and always for QP_TRIM_COLLECTIVE, the nested trim runs: Newton on
 * the controls over converged periodic solves (finite differences, then Broyden; steps bounded
 * to 3 deg), at most 20 iterations. On the stalled side of the thrust curve above the target the
 * collective steps down 3 deg; below it the first thrust maximum over collective is searched
 * once (the other controls held; cold solves, 2 deg steps up from min(start, 12 deg), then a
 * golden-section search; states with negative power or a mean lag beyond 30 deg are outside the
 * blade model and do not count): short of the target, that maximum-thrust state is returned
 * with QP_WARN_STALL, as qp_hover_trim does. No trim ends in a state outside the blade model: a
 * Newton step that lands there leads to the same search, and a nested trim that runs out of
 * iterations there returns the maximum-thrust state instead. Worst case 4 + 3 n + 80
 * revolutions for the coupled part (n <= QP_FORWARD_MAX_UNKNOWNS), plus the nested trim (at
 * most 20 + 20 x 3 + 2 x 37 solves). Counts in out->trim_iterations, trim_solves (a coupled trim counts as one solve) and
 * trim_revolutions (both parts).
 * @return as qp_forward_solve, plus QP_WARN_STALL (target beyond the maximum thrust: the
 *         maximum-thrust state), QP_WARN_NOT_CONVERGED with the best state on failure;
 *         QP_ERR_RANGE / QP_ERR_NONFINITE for "mode", "thrust_n" (not in (0, 1e7] N) and
 *         "alpha_tpp_rad" (|.| <= 0.5). The trimmed controls are written back to *op (not on
 *         an error).
 */
QP_MUST_CHECK qp_status qp_forward_trim(const qp_rotor *rotor, const qp_hub *hub, qp_forward_op *op,
                                        qp_trim_mode mode, qp_real thrust_n, qp_real alpha_tpp_rad,
                                        qp_forward_ws *ws, qp_forward_result *out, qp_diag *diag);

#ifdef __cplusplus
}
#endif

#endif
