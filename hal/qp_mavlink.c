/* MAVLink 2 parser and encoder for the estimator's messages. */
#include "qp_mavlink.h"

#include <string.h>

/* CRC_EXTRA from the message definitions (tests/hal/test_mavlink.c recomputes them from XML). */
const qp_mav_msginfo qp_mav_messages[6] = {
    {QP_MAV_HEARTBEAT, 50, 9},        {QP_MAV_SCALED_PRESSURE, 115, 14}, {QP_MAV_VFR_HUD, 20, 20},
    {QP_MAV_BATTERY_STATUS, 154, 36}, {QP_MAV_RPM, 207, 8},              {QP_MAV_NAMED_VALUE_FLOAT, 170, 18},
};

/* Longest payload accepted per message (extensions included). */
static uint8_t max_len(uint32_t id)
{
    switch (id) {
    case QP_MAV_SCALED_PRESSURE: return 16;
    case QP_MAV_BATTERY_STATUS: return 54;
    default: {
        const qp_mav_msginfo *i = qp_mav_info(id);
        return i ? i->min_len : 0;
    }
    }
}

const qp_mav_msginfo *qp_mav_info(uint32_t id)
{
    for (size_t i = 0; i < sizeof qp_mav_messages / sizeof qp_mav_messages[0]; i++)
        if (qp_mav_messages[i].msgid == id) return &qp_mav_messages[i];
    return NULL;
}

uint16_t qp_mav_crc(const uint8_t *d, size_t n, uint16_t crc)
{
    for (size_t i = 0; i < n; i++) {
        uint8_t t = (uint8_t)(d[i] ^ (uint8_t)(crc & 0xFF));
        t = (uint8_t)(t ^ (uint8_t)(t << 4));
        crc = (uint16_t)((crc >> 8) ^ ((uint16_t)t << 8) ^ ((uint16_t)t << 3) ^ ((uint16_t)t >> 4));
    }
    return crc;
}

float qp_mav_get_f32(const uint8_t *p)
{
    uint32_t u = qp_mav_get_u32(p);
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

void qp_mav_put_f32(uint8_t *p, float v)
{
    uint32_t u;
    memcpy(&u, &v, sizeof u);
    qp_mav_put_u32(p, u);
}

void qp_mav_parser_init(qp_mav_parser *p)
{
    memset(p, 0, sizeof *p);
}

/* Drop the first byte of the buffer and rescan the rest for a start byte (resynchronisation). */
static void resync(qp_mav_parser *p)
{
    uint16_t k = 1;
    while (k < p->n && p->buf[k] != QP_MAV_STX) k++;
    p->stats.bytes_dropped += k;
    memmove(p->buf, p->buf + k, (size_t)(p->n - k));
    p->n = (uint16_t)(p->n - k);
    p->need = 0;
}

/* Try to complete a frame from the buffer; returns 1 on a message, 0 if more bytes are needed,
 * -1 after dropping a bad frame start. */
static int try_frame(qp_mav_parser *p, qp_mav_msg *out)
{
    if (p->n == 0) return 0;
    if (p->buf[0] != QP_MAV_STX) {
        resync(p);
        return -1;
    }
    if (p->n < 10) return 0;
    uint8_t len = p->buf[1], incompat = p->buf[2];
    uint32_t id = (uint32_t)p->buf[7] | ((uint32_t)p->buf[8] << 8) | ((uint32_t)p->buf[9] << 16);
    const qp_mav_msginfo *info = qp_mav_info(id);
    if (incompat & ~0x01u) { /* unknown incompatibility flag: cannot be parsed */
        p->stats.bad_length++;
        resync(p);
        return -1;
    }
    uint16_t total = (uint16_t)(10 + len + 2 + ((incompat & 0x01) ? 13 : 0));
    if (info && len > max_len(id)) {
        p->stats.bad_length++;
        resync(p);
        return -1;
    }
    if (p->n < total) return 0;
    if (!info) {
        p->stats.unknown_id++;
        resync(p);
        return -1;
    }
    uint16_t crc = qp_mav_crc(p->buf + 1, (size_t)(9 + len), 0xFFFF);
    crc = qp_mav_crc(&info->crc_extra, 1, crc);
    uint16_t got = (uint16_t)(p->buf[10 + len] | (p->buf[11 + len] << 8));
    if (crc != got) {
        p->stats.bad_crc++;
        resync(p);
        return -1;
    }
    memset(out, 0, sizeof *out);
    out->len = len;
    out->incompat = incompat;
    out->compat = p->buf[3];
    out->seq = p->buf[4];
    out->sysid = p->buf[5];
    out->compid = p->buf[6];
    out->msgid = id;
    memcpy(out->payload, p->buf + 10, len); /* truncated payloads are zero-extended */
    memmove(p->buf, p->buf + total, (size_t)(p->n - total));
    p->n = (uint16_t)(p->n - total);
    p->stats.ok++;
    return 1;
}

bool qp_mav_parse_byte(qp_mav_parser *p, uint8_t byte, qp_mav_msg *out)
{
    if (p->n == 0 && byte != QP_MAV_STX) {
        p->stats.bytes_dropped++;
        return false;
    }
    if (p->n >= sizeof p->buf) resync(p);
    p->buf[p->n++] = byte;
    for (;;) {
        int r = try_frame(p, out);
        if (r == 1) return true;
        if (r == 0) return false;
        /* a bad frame was dropped: the remaining bytes may already hold the next frame */
    }
}

size_t qp_mav_encode(uint8_t *f, uint8_t seq, uint8_t sysid, uint8_t compid, uint32_t id, const uint8_t *payload,
                     uint8_t len)
{
    const qp_mav_msginfo *info = qp_mav_info(id);
    if (!info) return 0;
    while (len > 1 && payload[len - 1] == 0) len--; /* MAVLink 2 trailing-zero truncation */
    f[0] = QP_MAV_STX;
    f[1] = len;
    f[2] = 0;
    f[3] = 0;
    f[4] = seq;
    f[5] = sysid;
    f[6] = compid;
    f[7] = (uint8_t)id;
    f[8] = (uint8_t)(id >> 8);
    f[9] = (uint8_t)(id >> 16);
    memcpy(f + 10, payload, len);
    uint16_t crc = qp_mav_crc(f + 1, (size_t)(9 + len), 0xFFFF);
    crc = qp_mav_crc(&info->crc_extra, 1, crc);
    f[10 + len] = (uint8_t)crc;
    f[11 + len] = (uint8_t)(crc >> 8);
    return (size_t)(12 + len);
}

bool qp_mav_decode(const qp_mav_msg *m, qp_mav_inputs *in)
{
    const uint8_t *p = m->payload;
    switch (m->msgid) {
    case QP_MAV_HEARTBEAT:
        /* wire order: custom_mode u32, type, autopilot, base_mode, system_status, mavlink_version */
        in->hb_sysid = m->sysid;
        in->hb_type = p[4];
        in->hb_autopilot = p[5];
        in->hb_base_mode = p[6];
        in->hb_system_status = p[7];
        in->have_heartbeat = true;
        return true;
    case QP_MAV_SCALED_PRESSURE:
        in->press_abs_pa = qp_mav_get_f32(p + 4) * 100.0f;                       /* hPa */
        in->temperature_k = (float)qp_mav_get_i16(p + 12) * 0.01f + 273.15f;    /* cdegC */
        in->have_pressure = true;
        return true;
    case QP_MAV_VFR_HUD:
        in->airspeed_m_s = qp_mav_get_f32(p + 0);
        in->groundspeed_m_s = qp_mav_get_f32(p + 4);
        in->climb_m_s = qp_mav_get_f32(p + 12);
        in->have_hud = true;
        return true;
    case QP_MAV_BATTERY_STATUS: {
        /* wire order: current_consumed i32, energy_consumed i32, temperature i16, voltages u16[10],
         * current_battery i16, ... */
        uint32_t v_mv = 0;
        for (int i = 0; i < 10; i++) {
            uint16_t c = qp_mav_get_u16(p + 10 + 2 * i);
            if (c != 0xFFFF) v_mv += c; /* UINT16_MAX: cell not present */
        }
        in->voltage_v = (float)v_mv * 0.001f;
        in->current_a = (float)qp_mav_get_i16(p + 30) * 0.01f;                  /* cA */
        in->consumed_ah = (float)(int32_t)qp_mav_get_u32(p + 0) * 0.001f;       /* mAh */
        in->have_battery = true;
        return true;
    }
    case QP_MAV_RPM:
        in->rpm = qp_mav_get_f32(p + 0);
        in->have_rpm = true;
        return true;
    default: return false;
    }
}

size_t qp_mav_heartbeat(uint8_t *f, uint8_t seq, uint8_t sysid, uint8_t compid)
{
    uint8_t pl[9] = {0};
    pl[4] = 18; /* MAV_TYPE_ONBOARD_CONTROLLER */
    pl[5] = 8;  /* MAV_AUTOPILOT_INVALID */
    pl[7] = 4;  /* MAV_STATE_ACTIVE */
    pl[8] = 3;  /* mavlink version */
    return qp_mav_encode(f, seq, sysid, compid, QP_MAV_HEARTBEAT, pl, 9);
}

size_t qp_mav_named_float(uint8_t *f, uint8_t seq, uint8_t sysid, uint8_t compid, uint32_t t_ms, const char *name,
                          float value)
{
    uint8_t pl[18] = {0};
    qp_mav_put_u32(pl, t_ms);
    qp_mav_put_f32(pl + 4, value);
    for (int i = 0; i < 10 && name[i]; i++) pl[8 + i] = (uint8_t)name[i];
    return qp_mav_encode(f, seq, sysid, compid, QP_MAV_NAMED_VALUE_FLOAT, pl, 18);
}
