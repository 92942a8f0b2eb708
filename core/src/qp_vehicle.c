/* Vehicle power required (main rotor, tail rotor, drivetrain) and battery energy. */
#include "qp_vehicle.h"
#include "qp_math.h"

#include <string.h>

#define G0 QP_C(9.80665)

static qp_status fail(qp_diag *d, const char *field, qp_status s)
{
    if (d) d->field = field;
    return s;
}

qp_status qp_vehicle_validate(const qp_vehicle_def *v, qp_diag *d)
{
    if (v == NULL) return QP_ERR_NULL;
    struct {
        qp_real val, lo, hi;
        const char *name;
    } f[] = {{v->mass_kg, QP_C(0.05), QP_C(5000.0), "mass_kg"},
             {v->flat_plate_m2, QP_C(0.0), QP_C(50.0), "flat_plate_m2"},
             {v->download_factor, QP_C(1.0), QP_C(1.5), "download_factor"},
             {v->tail_arm_m, QP_C(0.05), QP_C(50.0), "tail_arm_m"},
             {v->tail_gear_ratio, QP_C(0.5), QP_C(20.0), "tail_gear_ratio"},
             {v->tail_blade_mass_kg, QP_C(1e-4), QP_C(100.0), "tail_blade_mass_kg"},
             {v->eff_gearbox, QP_C(0.3), QP_C(1.0), "eff_gearbox"},
             {v->eff_motor, QP_C(0.3), QP_C(1.0), "eff_motor"},
             {v->eff_esc, QP_C(0.3), QP_C(1.0), "eff_esc"},
             {v->avionics_w, QP_C(0.0), QP_C(1e5), "avionics_w"},
             {v->capacity_ah, QP_C(0.01), QP_C(1e4), "capacity_ah"},
             {v->r_internal_ohm, QP_C(0.0), QP_C(10.0), "r_internal_ohm"},
             {v->reserve_frac, QP_C(0.0), QP_C(0.9), "reserve_frac"},
             {v->rpm_min, QP_C(1.0), QP_C(1e5), "rpm_min"},
             {v->rpm_max, QP_C(1.0), QP_C(1e5), "rpm_max"},
             {v->rpm_nominal, QP_C(1.0), QP_C(1e5), "rpm_nominal"},
             {v->ct_sigma_max, QP_C(0.01), QP_C(0.5), "ct_sigma_max"},
             {v->load_factor, QP_C(1.0), QP_C(5.0), "load_factor"},
             {v->tip_mach_max, QP_C(0.1), QP_C(1.0), "tip_mach_max"}};
    for (size_t i = 0; i < sizeof f / sizeof f[0]; i++) {
        if (!qp_finite(f[i].val)) return fail(d, f[i].name, QP_ERR_NONFINITE);
        if (f[i].val < f[i].lo || f[i].val > f[i].hi) return fail(d, f[i].name, QP_ERR_CONFIG);
    }
    if (v->rpm_max < v->rpm_min) return fail(d, "rpm_max", QP_ERR_CONFIG);
    if (v->rpm_nominal < v->rpm_min || v->rpm_nominal > v->rpm_max) return fail(d, "rpm_nominal", QP_ERR_CONFIG);
    if (v->cells < 1 || v->cells > 64) return fail(d, "cells", QP_ERR_CONFIG);
    if (v->n_ocv < 2 || v->n_ocv > QP_MAX_OCV_POINTS) return fail(d, "ocv", QP_ERR_CONFIG);
    for (unsigned i = 0; i < v->n_ocv; i++) {
        if (!qp_finite(v->ocv_soc[i]) || !qp_finite(v->ocv_v[i])) return fail(d, "ocv", QP_ERR_NONFINITE);
        if (i > 0 && !(v->ocv_soc[i] > v->ocv_soc[i - 1])) return fail(d, "ocv_soc", QP_ERR_CONFIG);
        if (v->ocv_v[i] <= QP_C(0.0) || v->ocv_v[i] > QP_C(10.0)) return fail(d, "ocv_v", QP_ERR_CONFIG);
    }
    if (v->ocv_soc[0] > QP_C(0.0) || v->ocv_soc[v->n_ocv - 1] < QP_C(1.0)) return fail(d, "ocv_soc", QP_ERR_CONFIG);
    return QP_OK;
}

qp_status qp_battery_ocv(const qp_vehicle_def *v, qp_real soc, qp_real *volts)
{
    if (v == NULL || volts == NULL) return QP_ERR_NULL;
    if (!qp_finite(soc)) return QP_ERR_NONFINITE;
    qp_real s = qp_clamp(soc, QP_C(0.0), QP_C(1.0));
    unsigned i = 1;
    while (i < v->n_ocv - 1u && s > v->ocv_soc[i]) i++;
    qp_real w = (s - v->ocv_soc[i - 1]) / (v->ocv_soc[i] - v->ocv_soc[i - 1]);
    *volts = (qp_real)v->cells * (v->ocv_v[i - 1] + w * (v->ocv_v[i] - v->ocv_v[i - 1]));
    return (soc < QP_C(0.0) || soc > QP_C(1.0)) ? QP_WARN_MODEL_RANGE : QP_OK;
}

qp_status qp_battery_usable_energy(const qp_vehicle_def *v, qp_real soc, qp_real power_w, qp_real *energy_j)
{
    if (v == NULL || energy_j == NULL) return QP_ERR_NULL;
    if (!qp_finite(soc) || !qp_finite(power_w)) return QP_ERR_NONFINITE;
    if (power_w < QP_C(0.0)) return QP_ERR_RANGE;
    qp_real s0 = qp_clamp(soc, QP_C(0.0), QP_C(1.0)), s1 = v->reserve_frac;
    if (s0 <= s1) {
        *energy_j = QP_C(0.0);
        return QP_OK;
    }
    const unsigned n = 64;
    qp_real ds = (s0 - s1) / (qp_real)n, e = QP_C(0.0), q_c = v->capacity_ah * QP_C(3600.0);
    for (unsigned k = 0; k < n; k++) {
        qp_real s = s0 - ds * ((qp_real)k + QP_C(0.5)), voc;
        if (QP_IS_ERROR(qp_battery_ocv(v, s, &voc))) return QP_ERR_RANGE;
        /* loaded voltage at constant power: V = (Voc + sqrt(Voc^2 - 4 P R)) / 2 */
        qp_real disc = voc * voc - QP_C(4.0) * power_w * v->r_internal_ohm;
        if (disc <= QP_C(0.0)) break; /* the pack cannot deliver this power any more */
        qp_real vl = QP_C(0.5) * (voc + qp_sqrt(disc));
        e += vl * ds * q_c;
    }
    *energy_j = e;
    return QP_OK;
}

qp_status qp_vehicle_power(const qp_vehicle_def *v, const qp_rotor *mr, const qp_hub *hub, const qp_rotor *tr,
                           const qp_forward_op *opt, qp_real mass_kg, qp_real speed, qp_real climb, qp_hover_ws *hws,
                           qp_hover_ws *tws, qp_forward_ws *fws, qp_power *out, qp_diag *d)
{
    if (v == NULL || mr == NULL || tr == NULL || opt == NULL || hws == NULL || tws == NULL || out == NULL)
        return QP_ERR_NULL;
    if (!qp_finite(mass_kg)) return fail(d, "mass_kg", QP_ERR_NONFINITE);
    if (!qp_finite(speed)) return fail(d, "speed_m_s", QP_ERR_NONFINITE);
    if (!qp_finite(climb)) return fail(d, "climb_m_s", QP_ERR_NONFINITE);
    if (mass_kg <= QP_C(0.0) || mass_kg > QP_C(10.0) * v->mass_kg) return fail(d, "mass_kg", QP_ERR_RANGE);
    if (speed < QP_C(0.0)) return fail(d, "speed_m_s", QP_ERR_RANGE);
    qp_real w = mass_kg * G0, omega = opt->rotor_speed_rpm * QP_PI / QP_C(30.0);
    qp_hover_op hop;
    memset(&hop, 0, sizeof hop);
    hop.rotor_speed_rpm = opt->rotor_speed_rpm;
    hop.climb_speed_m_s = climb;
    hop.tip_loss = true;
    hop.root_loss = true;
    hop.aero = opt->aero;
    hop.air = opt->air;
    qp_power p;
    memset(&p, 0, sizeof p);
    qp_status st;
    if (speed < QP_C(1.0) || fws == NULL || hub == NULL) {
        if (speed >= QP_C(1.0)) return fail(d, "speed_m_s", QP_ERR_RANGE); /* forward flight needs the hub */
        qp_hover_result h;
        st = qp_hover_trim(mr, &hop, w * v->download_factor, hws, &h, NULL, d);
        if (QP_IS_ERROR(st)) return st;
        p.main_shaft_w = h.power_w;
        p.main_thrust_n = h.thrust_n;
        p.collective_rad = h.collective_rad;
        p.evaluations = h.evaluations;
    } else {
        /* level flight: weight and fuselage drag; the download factor is a hover effect */
        qp_real drag = QP_C(0.5) * opt->air.density_kg_m3 * speed * speed * v->flat_plate_m2;
        qp_forward_op fo = *opt;
        fo.speed_m_s = speed;
        qp_forward_result r;
        qp_real thrust = qp_sqrt(w * w + drag * drag);
        st = qp_forward_trim(mr, hub, &fo, QP_TRIM_THRUST, thrust, qp_atan2(drag, w), fws, &r, d);
        if (QP_IS_ERROR(st)) return st;
        /* climb as a correction: the rate of change of potential energy */
        p.main_shaft_w = r.power_w + w * qp_max(climb, QP_C(0.0));
        p.main_thrust_n = r.thrust_n;
        p.collective_rad = fo.collective_rad;
    }
    /* tail rotor: the anti-torque thrust. In hover it is trimmed by BEMT; in forward flight by the
     * forward-flight module as an edgewise rotor (free stream in its disk plane, shaft fixed, no
     * cyclic, a teetering stiff hub with the tail blade mass), so it gains from translational lift
     * as the main rotor does. */
    qp_real q = p.main_shaft_w / omega;
    p.tail_thrust_n = qp_max(q / v->tail_arm_m, QP_C(0.01));
    qp_status ts;
    if (speed < QP_C(1.0) || fws == NULL || hub == NULL) {
        hop.rotor_speed_rpm = opt->rotor_speed_rpm * v->tail_gear_ratio;
        hop.climb_speed_m_s = QP_C(0.0);
        qp_hover_result th;
        ts = qp_hover_trim(tr, &hop, p.tail_thrust_n, tws, &th, NULL, d);
        if (QP_IS_ERROR(ts)) return ts;
        p.tail_shaft_w = th.power_w;
        p.evaluations += th.evaluations;
    } else {
        qp_hub_def thd;
        memset(&thd, 0, sizeof thd);
        thd.kind = QP_HUB_TEETER_STIFF;
        thd.mass_m0_kg_m = v->tail_blade_mass_kg / tr->radius_m; /* uniform along the span */
        qp_hub th_hub;
        ts = qp_hub_init(&thd, tr, &th_hub, d);
        if (QP_IS_ERROR(ts)) return ts;
        qp_forward_op to = *opt;
        to.rotor_speed_rpm = opt->rotor_speed_rpm * v->tail_gear_ratio;
        to.speed_m_s = speed;
        to.shaft_angle_rad = QP_C(0.0);
        to.cyclic_1c_rad = to.cyclic_1s_rad = QP_C(0.0);
        to.collective_rad = QP_C(0.1);
        /* the tail's periodic state is not kept between calls: a cold solve each time (host
         * map and schedule generation only; flight code uses the map in forward flight) */
        qp_forward_ws tfw;
        ts = qp_forward_ws_reset(&tfw);
        if (QP_IS_ERROR(ts)) return ts;
        qp_forward_result tr_res;
        ts = qp_forward_trim(tr, &th_hub, &to, QP_TRIM_COLLECTIVE, p.tail_thrust_n, QP_C(0.0), &tfw, &tr_res, d);
        if (QP_IS_ERROR(ts)) return ts;
        p.tail_shaft_w = tr_res.power_w;
    }
    p.shaft_w = p.main_shaft_w + p.tail_shaft_w;
    p.electrical_w = p.shaft_w / (v->eff_gearbox * v->eff_motor * v->eff_esc) + v->avionics_w;
    p.status = st | (ts & (QP_WARN_STALL | QP_WARN_NOT_CONVERGED));
    if (!qp_finite(p.electrical_w)) return fail(d, "solution", QP_ERR_NO_SOLUTION);
    *out = p;
    return p.status;
}
