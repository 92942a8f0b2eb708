/* Math wrapper: float builds call the f-suffixed libm functions, double builds the plain ones. */
#ifndef QP_MATH_H
#define QP_MATH_H

#include <math.h>
#include "qp_types.h"

#ifdef QP_REAL_DOUBLE
#define qp_sqrt sqrt
#define qp_sin sin
#define qp_cos cos
#define qp_tan tan
#define qp_atan atan
#define qp_atan2 atan2
#define qp_acos acos
#define qp_exp exp
#define qp_log log
#define qp_pow pow
#define qp_fabs fabs
#define qp_floor floor
#define QP_EPS 2.220446049250313e-16
#define QP_HUGE 1e300
#else
#define qp_sqrt sqrtf
#define qp_sin sinf
#define qp_cos cosf
#define qp_tan tanf
#define qp_atan atanf
#define qp_atan2 atan2f
#define qp_acos acosf
#define qp_exp expf
#define qp_log logf
#define qp_pow powf
#define qp_fabs fabsf
#define qp_floor floorf
#define QP_EPS 1.1920929e-07f
#define QP_HUGE 1e30f
#endif

#define QP_PI QP_C(3.14159265358979323846)
#define QP_DEG (QP_PI / QP_C(180.0))

/* isfinite is a macro for both widths; wrap it so call sites stay uniform. */
static inline bool qp_finite(qp_real x) { return isfinite(x) != 0; }
static inline qp_real qp_min(qp_real a, qp_real b) { return a < b ? a : b; }
static inline qp_real qp_max(qp_real a, qp_real b) { return a > b ? a : b; }
static inline qp_real qp_clamp(qp_real x, qp_real lo, qp_real hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

#endif
