/* Qoptr forward flight, solve family: operating state, workspace, result and the periodic solve
 * at prescribed controls (blade element theory with rigid flap/lag dynamics). */
#ifndef QP_FORWARD_SOLVE_H
#define QP_FORWARD_SOLVE_H

#include "qp_hover.h"
#include "qp_hub.h"
#include "qp_inflow.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifndef QP_MAX_AZIMUTH
#define QP_MAX_AZIMUTH 144 /**< azimuth steps per revolution, upper bound */
#endif

/** Newton unknowns of a coupled trim, upper bound: blade state (6), lambda0, the lagged loads
 * of Pitt-Peters with moments (CT, CMx, CMy), three controls. */
#define QP_FORWARD_MAX_UNKNOWNS 13

/** Operating state and controls. Angles in radians. */
typedef struct {
    qp_real rotor_speed_rpm;
    qp_real speed_m_s;          /**< free stream */
    qp_real shaft_angle_rad;    /**< alpha_shaft, positive tilted forward: the free stream passes down through the disk */
    qp_real collective_rad, cyclic_1c_rad, cyclic_1s_rad;
    qp_inflow_model inflow;
    bool tip_loss;              /**< Prandtl tip loss (at the far-wake angle with the rotor's physics.tip_loss_far_wake) */
    qp_airfoil_options aero;
    qp_air air;
    uint8_t n_azimuth;          /**< 12..QP_MAX_AZIMUTH, a multiple of 4 (AB2 error ~ 1/n^2) */
} qp_forward_op;

/** Workspace: periodic blade state, inflow and tip-loss angle history (warm start). */
typedef struct {
    qp_real x[6];               /**< state at psi = 0 of blade 1: beta, beta*, zeta, zeta* (+ blade 2 lag) */
    qp_real lambda0;
    qp_real phi_avg[QP_MAX_STATIONS];
    qp_real ms_w1;              /**< Mangler-Squire type I weight of the last pass */
    bool warm;
    uint16_t revolutions;       /**< revolutions integrated in the last call */
    qp_real beta_1c_rad;        /**< longitudinal flapping of the last solution (a retrim's shaft angle guess) */
    qp_real lag_loads[3];       /**< CT, CMx, CMy of the last solution: the loads a warm start's inflow begins from */
    /* azimuth histories of the last solution, blade 1, one per azimuth step from psi = 0 */
    qp_real beta_hist[QP_MAX_AZIMUTH];            /**< flap angle (rad; teetering: beta_p + beta_T) */
    qp_real lag_moment_hist_nm[QP_MAX_AZIMUTH];   /**< aerodynamic in-plane moment about the lag hinge (N m; 0 for a stiff in-plane hub) */
    qp_real pitch_moment_hist_nm[QP_MAX_AZIMUTH]; /**< blade root pitching moment: section moments about the quarter-chord line, integrated over the span (N m, nose up +) */
    /* Jacobian of the residuals in (blade state, lambda0[, lagged loads][, trim controls]) from
     * the last solve or coupled trim (finite differences, then Broyden updates), reused by the
     * next warm call: nearby solves then take a couple of revolutions instead of n_state + 2 per
     * Newton step. The periodic block is the top-left (n_state + 1 [+ 3 with Pitt-Peters with
     * moments]) square. */
    qp_real jac[QP_FORWARD_MAX_UNKNOWNS][QP_FORWARD_MAX_UNKNOWNS];
    uint8_t jac_n;              /**< size of its periodic block (0: none) */
    uint8_t coupled_n;          /**< size of the whole matrix as the last coupled trim left it (0: none) */
    uint8_t coupled_mode;       /**< 1 + that trim's mode (0: none) */
    qp_real trim_jac[3][3];     /**< the last trim's control Jacobian, for the next trim */
    uint8_t trim_jac_mode;      /**< 1 + the trim mode it belongs to (0: none) */
} qp_forward_ws;

typedef struct {
    qp_real mu, lambda, lambda0, chi_rad;
    qp_real ct, ch, cy, cq, cp, cmx, cmy;
    qp_real power_w, power_induced_w, power_profile_w, thrust_n;
    qp_real coning_rad, beta_1c_rad, beta_1s_rad;  /**< beta ~ b0 + b1c cos psi + b1s sin psi */
    qp_real alpha_tpp_rad;
    qp_real ct_tpp, ch_tpp;      /**< thrust and H force in the tip-path-plane frame */
    qp_real lag_mean_rad;
    qp_real pitch_moment_mean_nm, pitch_moment_min_nm, pitch_moment_max_nm; /**< blade root pitching moment over azimuth (about the quarter chord) */
    qp_real ms_weight_type1;     /**< Mangler-Squire fitted type I weight (else 0) */
    uint16_t revolutions;        /**< revolutions integrated by this solve (the last one of a trim) */
    uint16_t inflow_iterations;
    uint16_t trim_iterations;    /**< qp_forward_trim: Newton iterations (0 for a plain solve) */
    uint16_t trim_solves;        /**< qp_forward_trim: periodic solves, Jacobian columns included */
    uint32_t trim_revolutions;   /**< qp_forward_trim: revolutions integrated in all */
} qp_forward_result;

/** @return QP_OK or QP_ERR_NULL. */
QP_MUST_CHECK qp_status qp_forward_ws_reset(qp_forward_ws *ws);

/**
 * Periodic forward-flight solution at prescribed controls: blade motion integrated in azimuth
 * (second-order Adams-Bashforth), periodic state and mean inflow found together by Newton
 * shooting on the one-revolution map (finite-difference Jacobian kept in the workspace, Broyden
 * updates). With QP_INFLOW_PITT_PETERS_MOMENTS the loads its inflow harmonics follow (CT, CMx,
 * CMy) are Newton unknowns too, and a warm start begins from the last solution's: a re-solve at
 * the same controls takes one revolution. At most 10 Newton iterations (16 with Pitt-Peters
 * with moments; 4 more with the rotor's far-wake tip loss) after a cold start's 4 marched revolutions.
 * Every input read is validated (the air state's temperature and pressure only for being
 * finite); a warm workspace holding non-finite values starts cold.
 * @return QP_OK; warnings QP_WARN_NOT_CONVERGED (iteration bound reached, best state returned),
 *         QP_WARN_RE_CLAMPED, QP_WARN_MACH_CLAMPED, QP_WARN_MODEL_RANGE (Mangler-Squire below
 *         mu 0.1); errors QP_ERR_NULL, QP_ERR_NONFINITE / QP_ERR_RANGE / QP_ERR_CONFIG (diag
 *         names the field: "speed_m_s", "air.density_kg_m3", "rotor", "hub", ...),
 *         QP_ERR_NO_SOLUTION ("solution": a non-finite result is never returned as numbers).
 *         *out is written only when the status is not an error.
 */
QP_MUST_CHECK qp_status qp_forward_solve(const qp_rotor *rotor, const qp_hub *hub, const qp_forward_op *op,
                                         qp_forward_ws *ws, qp_forward_result *out, qp_diag *diag);

/** Section quantities of blade 1 at one azimuth step and one station (velocities / (Omega R)). */
typedef struct {
    qp_real lambda_i;           /**< induced inflow of the inflow model (positive down through the disk) */
    qp_real ut, up;             /**< tangential and perpendicular velocity (U_P positive down through the blade) */
    qp_real alpha_rad;          /**< section angle of attack: pitch + twist - atan2(U_P, U_T) */
    qp_real mach;
    qp_real cl, cd;
    qp_real thrust_n_m;         /**< section force along the shaft, per metre of span (tip loss included) */
} qp_forward_section;

/** The blade-1 section grid of a solved revolution (caller-owned; about 330 KB at the bounds). */
typedef struct {
    uint16_t n_psi, n_r;
    qp_real psi_rad[QP_MAX_AZIMUTH];
    qp_real r[QP_MAX_STATIONS];              /**< station radius / R */
    qp_real dr[QP_MAX_STATIONS];             /**< annulus width / R */
    qp_forward_section s[QP_MAX_AZIMUTH][QP_MAX_STATIONS]; /**< [azimuth step][station] */
} qp_forward_sections;

/**
 * Section quantities over azimuth and radius of the solution a qp_forward_solve or
 * qp_forward_trim left in ws (same rotor, hub and op): one revolution from the workspace's
 * periodic state, recorded at every azimuth step of blade 1. ws is read (its loads refreshed by
 * that revolution, as a solve would); it must hold a solution.
 * @return QP_OK (or the lookup warnings of that revolution); QP_ERR_NULL; QP_ERR_CONFIG with
 *         diag->field "ws" when the workspace holds no solution; the input errors of
 *         qp_forward_solve. *out is written only when the status is not an error.
 */
QP_MUST_CHECK qp_status qp_forward_sections_eval(const qp_rotor *rotor, const qp_hub *hub, const qp_forward_op *op,
                                                 qp_forward_ws *ws, qp_forward_sections *out, qp_diag *diag);

#ifdef __cplusplus
}
#endif

#endif
