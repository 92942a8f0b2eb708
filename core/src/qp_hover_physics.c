/* Hover physics options: checks and the per-annulus corrections (sources: docs/validation-fidelity.md). */
#include "qp_hover_corr.h"
#include "qp_math.h"

#include <string.h>

static qp_status fail(qp_diag *d, const char *field, qp_status s)
{
    if (d) d->field = field;
    return s;
}

/* 0 means "not set"; otherwise within [lo, hi]. */
static qp_status check_factor(qp_real v, qp_real lo, qp_real hi, qp_diag *d, const char *field)
{
    if (!qp_finite(v)) return fail(d, field, QP_ERR_NONFINITE);
    if (v != QP_C(0.0) && (v < lo || v > hi)) return fail(d, field, QP_ERR_CONFIG);
    return QP_OK;
}

qp_status qp_hover_physics_check(const qp_hover_physics *physics, qp_diag *diag)
{
    if (physics == NULL) return QP_ERR_NULL;
    qp_status s = check_factor(physics->profile_drag_factor, QP_C(0.2), QP_C(5.0), diag,
                               "physics.profile_drag_factor");
    if (s != QP_OK) return s;
    return check_factor(physics->induced_factor, QP_C(0.5), QP_C(2.0), diag, "physics.induced_factor");
}

qp_status qp_hover_physics_set_validated(qp_hover_physics *physics)
{
    if (physics == NULL) return QP_ERR_NULL;
    memset(physics, 0, sizeof *physics);
    physics->swirl = true;
    physics->tip_loss_far_wake = true;
    return QP_OK;
}

#define SWIRL_MAX QP_C(0.5)

qp_real qp_hover_eval_swirl(qp_real sigma, qp_real cfx, qp_real f_loss, qp_real r, qp_real sin_phi,
                            qp_real cos_phi)
{
    /* a' = s / (1 + s) with s = sigma C_Fx / (8 F r |sin phi| cos phi), written without the
     * division by sin phi so phi = 0 (no axial flow: all the torque goes into swirl) is defined. */
    qp_real num = sigma * cfx;
    if (num == QP_C(0.0)) return QP_C(0.0);
    qp_real den = QP_C(8.0) * f_loss * r * qp_fabs(sin_phi) * cos_phi + num;
    if (!(den > QP_C(0.0))) return num > QP_C(0.0) ? SWIRL_MAX : -SWIRL_MAX;
    return qp_clamp(num / den, -SWIRL_MAX, SWIRL_MAX);
}

qp_real qp_hover_eval_wake_angle(qp_real sin_phi, qp_real cos_phi, qp_real r, qp_real lc)
{
    qp_real phi = qp_atan2(sin_phi, cos_phi);
    if (!(sin_phi > QP_C(0.0)) || !(cos_phi > QP_C(0.0))) return qp_fabs(phi);
    qp_real t = sin_phi / cos_phi, tc = qp_max(lc, QP_C(0.0)) / r;
    qp_real w = QP_C(2.0) * t - tc;
    if (!(w > QP_C(0.0)) || t <= tc) return phi; /* no induced flow: the far wake is the disk's */
    return qp_atan(w * qp_sqrt(w / t));
}

qp_real qp_hover_eval_shen(qp_real n_blades, qp_real r, qp_real sin_phi, qp_real cos_phi)
{
    qp_real s = qp_fabs(sin_phi);
    if (!(s > QP_C(0.0)) || r >= QP_C(1.0)) return r >= QP_C(1.0) ? QP_C(0.0) : QP_C(1.0);
    qp_real x_tsr = qp_fabs(cos_phi) / (r * s);
    qp_real e = QP_C(-0.125) * (n_blades * x_tsr - QP_C(21.0));
    qp_real g = (e < QP_C(40.0) ? qp_exp(qp_max(e, QP_C(-80.0))) : qp_exp(QP_C(40.0))) + QP_C(0.1);
    qp_real x = g * n_blades * (QP_C(1.0) - r) / (QP_C(2.0) * r * s);
    if (x > QP_C(40.0)) return QP_C(1.0);
    return QP_C(2.0) / QP_PI * qp_acos(qp_exp(-x));
}

bool qp_hover_set_factors(const qp_hover_physics *physics, qp_real *cd_scale, qp_real *mom_scale)
{
    qp_real k = physics->induced_factor;
    *cd_scale = physics->profile_drag_factor != QP_C(0.0) ? physics->profile_drag_factor : QP_C(1.0);
    *mom_scale = k != QP_C(0.0) ? QP_C(1.0) / (k * k) : QP_C(1.0);
    return physics->swirl || physics->tip_loss_far_wake || physics->tip_correction_shen || *cd_scale != QP_C(1.0) || *mom_scale != QP_C(1.0);
}
