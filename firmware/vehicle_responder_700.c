/* The responder_700 vehicle as compiled into the firmware (host_sim/vehicles/responder_700.ini;
 * tests/firmware/test_app.c checks that both agree). */
#include "vehicle_responder_700.h"
#include "qp_tables.h"

#include <string.h>

qp_status qp_responder_700_defs(qp_rotor_def *main, qp_rotor_def *tail, qp_vehicle_def *v)
{
    memset(main, 0, sizeof *main);
    main->n_blades = 2;
    main->radius_m = 0.8f;
    main->root_cutout_m = 0.15f;
    qp_real r0 = main->root_cutout_m / main->radius_m;
    main->chord_m.n = 1;
    /* sigma_e 0.05 = 3 int_{r0}^{1} sigma r^2 dr for a rectangular blade */
    main->chord_m.v[0] = 0.05f / (1.0f - r0 * r0 * r0) * 3.14159265f * main->radius_m / 2.0f;
    main->twist_deg.n = 1;
    main->n_segments = 1;
    main->segment_end_r[0] = 1.0f;
    main->airfoil[0] = &qp_table_naca0012;
    /* 20 annuli on board (40 on the host): hover power within 0.2 %, half the work per solve */
    main->n_stations = 20;
    memset(tail, 0, sizeof *tail);
    tail->n_blades = 2;
    tail->radius_m = 0.13f;
    tail->root_cutout_m = 0.03f;
    tail->chord_m.n = 1;
    tail->chord_m.v[0] = 0.025f;
    tail->twist_deg.n = 1;
    tail->n_segments = 1;
    tail->segment_end_r[0] = 1.0f;
    tail->airfoil[0] = &qp_table_naca0012;
    tail->n_stations = 10;
    memset(v, 0, sizeof *v);
    v->mass_kg = 8.0f;
    v->flat_plate_m2 = 0.04f;
    v->download_factor = 1.05f;
    v->tail_arm_m = 0.95f;
    v->tail_gear_ratio = 4.7f;
    v->eff_gearbox = 0.95f;
    v->eff_motor = 0.90f;
    v->eff_esc = 0.97f;
    v->avionics_w = 15.0f;
    v->cells = 12;
    v->capacity_ah = 10.0f;
    v->r_internal_ohm = 0.03f;
    v->reserve_frac = 0.2f;
    static const float soc[8] = {0.0f, 0.05f, 0.1f, 0.2f, 0.4f, 0.6f, 0.8f, 1.0f};
    static const float ocv[8] = {3.30f, 3.50f, 3.60f, 3.70f, 3.78f, 3.87f, 4.00f, 4.20f};
    v->n_ocv = 8;
    for (int i = 0; i < 8; i++) {
        v->ocv_soc[i] = (qp_real)soc[i];
        v->ocv_v[i] = (qp_real)ocv[i];
    }
    v->rpm_min = 1250.0f;
    v->rpm_max = 1800.0f;
    v->rpm_nominal = 1500.0f;
    v->ct_sigma_max = 0.14f;
    v->load_factor = 1.3f;
    v->tip_mach_max = 0.55f;
    qp_diag d;
    return qp_vehicle_validate(v, &d);
}

void qp_responder_700_est_config(qp_est_config *c, const qp_vehicle_def *v, const qp_rotor *mr, const qp_rotor *tr)
{
    memset(c, 0, sizeof *c);
    c->vehicle = v;
    c->map = &qp_map_responder_700;
    c->main_rotor = mr;
    c->tail_rotor = tr;
    c->hover_speed_m_s = 1.0f;
    c->mass_kg = v->mass_kg;
    c->timeout_ms = 500;
    c->frozen_ms = 2000;
    c->correction_tau_s = 10.0f;
    c->correction_min = 0.5f;
    c->correction_max = 2.0f;
    c->outlier_ratio = 0.35f;
    c->soc_voltage_tau_s = 200.0f;
    c->input_tau_s = 0.5f;
}
