/* Qoptr hover physics options: corrections to blade element momentum theory (zero: the reference
 * model; qp_hover_physics_set_validated: the validated model host rotor files get by default). */
#ifndef QP_HOVER_PHYSICS_H
#define QP_HOVER_PHYSICS_H

#include "qp_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * Optional physics of the hover solve (all false/zero: the reference model; tip_loss_far_wake
 * applies to the forward-flight solve too, the others to hover only). Part of the rotor
 * definition; checked by qp_rotor_init. Sources and limits: docs/validation-fidelity.md.
 */
typedef struct {
    /**
     * Angular induction (swirl): the annulus torque balances the angular momentum given to the
     * wake, dCQ = 4 F lambda a' r^3 dr (Glauert), and the blade sees U_T = r (1 - a').
     * a' is clamped to [-0.5, 0.5].
     */
    bool swirl;
    /**
     * Prandtl's tip loss with the helix angle of the far wake (where Prandtl's vortex-sheet model
     * is formulated) instead of the local inflow angle at the disk: ideal momentum-theory
     * contraction, far-wake velocity lambda_c + 2 lambda_i. Hover: tan phi_w = 2 sqrt(2) tan phi.
     * Also used by the forward-flight solve's tip loss (qp_forward_op.tip_loss): there
     * tan phi_w = tan phi ((mu_z + 2 lambda_i) / (mu_z + lambda_i))^1.5 with phi the azimuth-mean
     * inflow angle and lambda_i the inflow model's azimuth-mean induced inflow at the station
     * (the same contraction; it vanishes as lambda_i / mu_z -> 0 at speed).
     */
    bool tip_loss_far_wake;
    /**
     * Shen's tip correction of the force coefficients (Shen, Mikkelsen, Sorensen, Bak, Wind
     * Energy 8, 2005): the section's normal and tangential forces times
     * F1 = (2/pi) acos(exp(-g Nb (1 - r) / (2 r sin phi))), g = exp(-0.125 (Nb X - 21)) + 0.1,
     * the tip speed ratio X taken as Omega R over the axial velocity at the annulus (hover has no
     * free stream). Off by default (docs/validation-fidelity.md, "Shen's tip correction").
     */
    bool tip_correction_shen;
    /**
     * Calibration factors (qoptr calibrate), 0 or 1: none. profile_drag_factor multiplies every
     * section Cd (0.2..5); induced_factor multiplies the induced velocity momentum theory needs
     * for a given annulus thrust (the momentum side of the balance is divided by its square;
     * exact in hover), 0.5..2.
     */
    qp_real profile_drag_factor;
    qp_real induced_factor;
} qp_hover_physics;

/**
 * Check a physics option set.
 * @return QP_OK; QP_ERR_NULL; QP_ERR_CONFIG with diag->field naming the bad field.
 */
QP_MUST_CHECK qp_status qp_hover_physics_check(const qp_hover_physics *physics, qp_diag *diag);

/**
 * Set the best validated model (docs/validation-fidelity.md): swirl and the far-wake tip loss on,
 * no calibration factors. What a host rotor file gets when its [hover] section says nothing; a
 * zeroed struct is the reference design's model (both options off).
 * @return QP_OK; QP_ERR_NULL.
 */
QP_MUST_CHECK qp_status qp_hover_physics_set_validated(qp_hover_physics *physics);

#ifdef __cplusplus
}
#endif

#endif
