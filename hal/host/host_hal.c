/* Host port of the HAL (used by qoptr fw-replay and the firmware comparison test). */
#include "host_hal.h"

#include <math.h>
#include <string.h>

static uint32_t now_ms(void *ctx) { return ((qp_host_hal *)ctx)->now_ms; }

static size_t tel_in(void *ctx, uint8_t *buf, size_t max)
{
    qp_host_hal *h = ctx;
    size_t n = h->in_len - h->in_pos;
    if (n > max) n = max;
    if (n > h->chunk) n = h->chunk;
    memcpy(buf, h->in + h->in_pos, n);
    h->in_pos += n;
    return n;
}

static void tel_out(void *ctx, const uint8_t *buf, size_t n)
{
    qp_host_hal *h = ctx;
    if (h->out_len + n > h->out_cap) n = h->out_cap - h->out_len;
    memcpy(h->out + h->out_len, buf, n);
    h->out_len += n;
}

static bool one(const qp_host_value *x, float *v)
{
    if (x->have) *v = x->v;
    return x->have;
}
static bool air(void *ctx, float *p, float *t)
{
    const qp_host_sensors *s = ((qp_host_hal *)ctx)->sensors;
    if (!s->pressure_pa.have || !s->oat_k.have) return false;
    *p = s->pressure_pa.v;
    *t = s->oat_k.v;
    return true;
}
static bool rpm(void *ctx, float *v) { return one(&((qp_host_hal *)ctx)->sensors->rpm, v); }
static bool aspd(void *ctx, float *v) { return one(&((qp_host_hal *)ctx)->sensors->airspeed_m_s, v); }
static bool gspd(void *ctx, float *v) { return one(&((qp_host_hal *)ctx)->sensors->groundspeed_m_s, v); }
static bool climb(void *ctx, float *v) { return one(&((qp_host_hal *)ctx)->sensors->climb_m_s, v); }
static bool batt(void *ctx, float *v, float *a)
{
    const qp_host_sensors *s = ((qp_host_hal *)ctx)->sensors;
    if (!s->volts.have) return false;
    *v = s->volts.v;
    *a = s->amps.have ? s->amps.v : (float)NAN;
    return true;
}

void qp_host_hal_ops(qp_host_hal *h, qp_hal_ops *ops)
{
    memset(ops, 0, sizeof *ops);
    ops->now_ms = now_ms;
    ops->telemetry_in = tel_in;
    ops->telemetry_out = tel_out;
    ops->ctx = h;
    if (h->sensors) {
        ops->air_data = air;
        ops->rotor_speed = rpm;
        ops->airspeed = aspd;
        ops->groundspeed = gspd;
        ops->climb_rate = climb;
        ops->battery = batt;
    }
    if (h->chunk == 0) h->chunk = 64;
}
