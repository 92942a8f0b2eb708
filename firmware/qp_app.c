/* Onboard application loop. */
#include "qp_app.h"

#include <string.h>

int qp_app_init(qp_app *app, const qp_hal_ops *hal, const qp_est_config *cfg, uint32_t budget)
{
    memset(app, 0, sizeof *app);
    app->hal = hal;
    app->cfg = cfg;
    app->step_budget_cycles = budget;
    qp_mav_parser_init(&app->parser);
    app->sysid = 1; /* until an autopilot's HEARTBEAT says otherwise */
    qp_diag d = {0};
    return qp_est_init(cfg, &app->est, &d);
}

static void set(qp_sample *s, float v, uint32_t t)
{
    s->value = (qp_real)v;
    s->t_ms = t;
    s->valid = true;
}

void qp_app_read_sensors(const qp_hal_ops *h, uint32_t now, qp_est_inputs *in)
{
    float x, y;
    if (h->air_data && h->air_data(h->ctx, &x, &y)) {
        set(&in->static_pressure_pa, x, now);
        set(&in->oat_k, y, now);
    }
    if (h->rotor_speed && h->rotor_speed(h->ctx, &x)) set(&in->rotor_rpm, x, now);
    if (h->airspeed && h->airspeed(h->ctx, &x)) set(&in->airspeed_m_s, x, now);
    if (h->groundspeed && h->groundspeed(h->ctx, &x)) set(&in->groundspeed_m_s, x, now);
    if (h->climb_rate && h->climb_rate(h->ctx, &x)) set(&in->climb_m_s, x, now);
    if (h->battery && h->battery(h->ctx, &x, &y)) {
        set(&in->battery_v, x, now);
        set(&in->battery_a, y, now);
    }
}

static void send(qp_app *a, const uint8_t *f, size_t n)
{
    if (a->hal->telemetry_out && n) a->hal->telemetry_out(a->hal->ctx, f, n);
    a->seq++;
}

static void telemetry(qp_app *a, uint32_t now)
{
    uint8_t f[QP_MAV_MAX_FRAME];
    const uint8_t sys = a->sysid, comp = 191; /* MAV_COMP_ID_ONBOARD_COMPUTER */
    send(a, f, qp_mav_heartbeat(f, a->seq, sys, comp));
    const qp_est_out *o = &a->out;
    uint32_t flags = o->flags;
    if (!a->have_autopilot || now - a->last_heartbeat_ms > QP_APP_LINK_TIMEOUT_MS) flags |= QP_APP_NO_AUTOPILOT;
    else if (!a->armed) flags |= QP_APP_DISARMED;
    struct {
        const char *name;
        qp_real v;
    } vals[] = {{"pwr_pred", o->power_pred_raw_w}, {"pwr_corr", o->power_pred_corr_w}, {"pwr_meas", o->power_meas_w},
                {"endur_s", o->endurance_now_s},   {"endur_bst", o->endurance_best_s}, {"v_best_e", o->best_endurance_speed_m_s},
                {"range_m", o->range_m},           {"v_best_r", o->best_range_speed_m_s}, {"soc", o->soc},
                {"corr", o->correction},           {"rpm_rec", a->rpm_command},        {"flags", (qp_real)flags},
                {"overruns", (qp_real)a->overruns}, {"step_cyc", (qp_real)a->worst_step_cycles}};
    for (size_t i = 0; i < sizeof vals / sizeof vals[0]; i++)
        send(a, f, qp_mav_named_float(f, a->seq, sys, comp, now, vals[i].name, (float)vals[i].v));
}

static void step(qp_app *a, uint32_t now)
{
    const qp_hal_ops *h = a->hal;
    uint32_t c0 = h->cycles ? h->cycles(h->ctx) : 0;
    qp_est_out o;
    if (!QP_IS_ERROR(qp_est_step(a->cfg, &a->est, &a->in, now, &o))) a->out = o;
    uint32_t c = h->cycles ? h->cycles(h->ctx) - c0 : 0;
    a->last_step_cycles = c;
    if (c > a->worst_step_cycles) a->worst_step_cycles = c;
    if (a->step_budget_cycles && c > a->step_budget_cycles) a->overruns++;
    a->total_step_cycles += c;
    if (a->out.hover_evaluations > a->worst_step_evals) {
        a->worst_step_evals = a->out.hover_evaluations;
        a->worst_step_index = a->steps;
    }
    a->steps++;
    if (a->schedule) {
        qp_real sched = a->governor.safe_rpm;
        bool valid = !(a->out.flags & QP_EST_NO_AIRDATA) &&
                     !QP_IS_ERROR(qp_schedule_lookup(a->schedule, a->cfg->mass_kg, a->out.density_altitude_m,
                                                           a->out.speed_used_m_s, &sched));
        qp_real cmd;
        if (!QP_IS_ERROR(qp_governor_step(&a->governor, &a->gov_state, sched, valid, now, &cmd))) a->rpm_command = cmd;
    }
}

void qp_app_poll(qp_app *a)
{
    const qp_hal_ops *h = a->hal;
    uint32_t now = a->sensor_clock ? a->sensor_ms : h->now_ms(h->ctx);
    uint8_t buf[64];
    size_t n;
    while (h->telemetry_in && (n = h->telemetry_in(h->ctx, buf, sizeof buf)) > 0) {
        a->bytes_in += (uint32_t)n;
        for (size_t i = 0; i < n; i++) {
            qp_mav_msg m;
            if (!qp_mav_parse_byte(&a->parser, buf[i], &m)) continue;
            if (!qp_mav_decode(&m, &a->mav)) continue;
            if (a->sensor_clock && m.msgid == QP_MAV_SCALED_PRESSURE) a->sensor_ms = qp_mav_get_u32(m.payload);
            uint32_t t = a->sensor_clock ? a->sensor_ms : h->now_ms(h->ctx);
            if (m.msgid == QP_MAV_HEARTBEAT) {
                /* a flight controller's, not a ground station's or another companion's */
                if (a->mav.hb_autopilot != QP_MAV_AUTOPILOT_INVALID && a->mav.hb_type != QP_MAV_TYPE_GCS) {
                    a->have_autopilot = true;
                    a->sysid = a->mav.hb_sysid;
                    a->armed = (a->mav.hb_base_mode & QP_MAV_MODE_FLAG_SAFETY_ARMED) != 0;
                    a->last_heartbeat_ms = t;
                    a->heartbeats++;
                }
            } else if (m.msgid == QP_MAV_SCALED_PRESSURE) {
                set(&a->in.static_pressure_pa, a->mav.press_abs_pa, t);
                set(&a->in.oat_k, a->mav.temperature_k, t);
            } else if (m.msgid == QP_MAV_VFR_HUD) {
                set(&a->in.airspeed_m_s, a->mav.airspeed_m_s, t);
                set(&a->in.groundspeed_m_s, a->mav.groundspeed_m_s, t);
                set(&a->in.climb_m_s, a->mav.climb_m_s, t);
            } else if (m.msgid == QP_MAV_BATTERY_STATUS) {
                set(&a->in.battery_v, a->mav.voltage_v, t);
                set(&a->in.battery_a, a->mav.current_a, t);
                set(&a->in.consumed_ah, a->mav.consumed_ah, t);
            } else if (m.msgid == QP_MAV_RPM) {
                set(&a->in.rotor_rpm, a->mav.rpm, t);
            }
            if (a->sensor_clock && m.msgid == QP_MAV_SCALED_PRESSURE) {
                /* one estimator step per sensor row, telemetry every 10 steps */
                step(a, t);
                if (a->steps % 10u == 0u) telemetry(a, t);
            }
        }
    }
    if (a->sensor_clock) return;
    qp_app_read_sensors(h, now, &a->in);
    if ((int32_t)(now - a->next_step_ms) >= 0) {
        step(a, now);
        a->next_step_ms += QP_APP_STEP_MS;
        if ((int32_t)(now - a->next_step_ms) > (int32_t)QP_APP_STEP_MS) {
            /* fell behind by more than a step: count it and skip ahead instead of bursting */
            a->overruns++;
            a->next_step_ms = now + QP_APP_STEP_MS;
        }
    }
    if ((int32_t)(now - a->next_tel_ms) >= 0) {
        telemetry(a, now);
        a->next_tel_ms += QP_APP_TELEMETRY_MS;
    }
}
