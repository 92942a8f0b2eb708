/* Private: the hover physics options' per-annulus corrections (used by qp_hover.c). */
#ifndef QP_HOVER_CORR_H
#define QP_HOVER_CORR_H

#include "qp_hover_physics.h"

/*
 * Angular induction factor a' of an annulus at inflow angle phi, from the torque balance
 * sigma/2 U^2 C_Fx = 4 F |lambda| a' r^2 with U_T = r (1 - a'), lambda = U_T tan(phi):
 * a' = sigma C_Fx / (8 F r |sin phi| cos phi + sigma C_Fx), clamped to [-0.5, 0.5].
 */
qp_real qp_hover_eval_swirl(qp_real sigma, qp_real cfx, qp_real f_loss, qp_real r, qp_real sin_phi,
                            qp_real cos_phi);

/*
 * Helix angle of the tip vortex sheets in the far wake, for Prandtl's tip loss (option
 * tip_loss_far_wake): momentum theory's far wake has axial velocity lambda_c + 2 lambda_i at the
 * contracted radius r_w = r sqrt((lambda_c + lambda_i) / (lambda_c + 2 lambda_i)), so
 * tan phi_w = (2 t - t_c)^1.5 / sqrt(t) with t = tan(phi) = lambda / r, t_c = lambda_c / r
 * (hover: 2 sqrt(2) t). Descent uses t_c = 0 (no momentum-theory far wake; continuous at 0);
 * no induced flow (t <= 0) returns |phi|, which is also the limit as lambda_i -> 0.
 */
qp_real qp_hover_eval_wake_angle(qp_real sin_phi, qp_real cos_phi, qp_real r, qp_real lc);

/*
 * Shen's tip correction factor F1 of the section force coefficients at radius r (option
 * tip_correction_shen): F1 = (2/pi) acos(exp(-g Nb (1 - r) / (2 r |sin phi|))) with
 * g = exp(-0.125 (Nb X - 21)) + 0.1 and X = cos phi / (r |sin phi|) (Omega R over the axial
 * velocity at the annulus, r tan phi). 1 with no axial flow (phi = 0) and far from the tip,
 * 0 at the tip.
 */
qp_real qp_hover_eval_shen(qp_real n_blades, qp_real r, qp_real sin_phi, qp_real cos_phi);

/* The calibration factors as used per annulus: Cd multiplier and momentum-side scale
 * 1 / induced_factor^2 (both 1 when unset). Returns whether any option is set. */
bool qp_hover_set_factors(const qp_hover_physics *physics, qp_real *cd_scale, qp_real *mom_scale);

#endif
