/* MAVLink 2 framing: CRC_EXTRA against the XML definitions, round trips, malformed input. */
#include "qp_test.h"
#include "qp_mavlink.h"

#define MAVDIR "../shared/mavlink/"

static int type_size(const char *t)
{
    if (!strncmp(t, "uint64", 6) || !strncmp(t, "int64", 5) || !strncmp(t, "double", 6)) return 8;
    if (!strncmp(t, "uint32", 6) || !strncmp(t, "int32", 5) || !strncmp(t, "float", 5)) return 4;
    if (!strncmp(t, "uint16", 6) || !strncmp(t, "int16", 5)) return 2;
    return 1;
}

/* CRC_EXTRA of message `id` computed from a MAVLink XML file, or -1 if not found. */
static int crc_extra_from_xml(const char *path, unsigned id, char *name_out)
{
    FILE *f = fopen(path, "r");
    if (!f) return -1;
    static char xml[1 << 21];
    size_t n = fread(xml, 1, sizeof xml - 1, f);
    fclose(f);
    xml[n] = 0;
    char key[64];
    snprintf(key, sizeof key, "<message id=\"%u\" name=\"", id);
    char *m = strstr(xml, key);
    if (!m) return -1;
    char name[64];
    sscanf(m + strlen(key), "%63[^\"]", name);
    strcpy(name_out, name);
    char *end = strstr(m, "</message>");
    char *ext = strstr(m, "<extensions/>");
    if (ext && ext < end) end = ext;
    struct {
        char type[32], name[64];
        int arr, size;
    } fl[64];
    int nf = 0;
    for (char *p = strstr(m, "<field"); p && p < end; p = strstr(p + 1, "<field")) {
        char *tp = strstr(p, "type=\""), *np = strstr(p, "name=\"");
        if (!tp || !np) break;
        char t[48];
        sscanf(tp + 6, "%47[^\"]", t);
        sscanf(np + 6, "%63[^\"]", fl[nf].name);
        fl[nf].arr = 0;
        char *br = strchr(t, '[');
        if (br) {
            fl[nf].arr = atoi(br + 1);
            *br = 0;
        }
        if (!strcmp(t, "uint8_t_mavlink_version")) strcpy(t, "uint8_t");
        strcpy(fl[nf].type, t);
        fl[nf].size = type_size(t);
        nf++;
    }
    /* wire order: stable sort by type size, largest first */
    for (int i = 1; i < nf; i++)
        for (int j = i; j > 0 && fl[j].size > fl[j - 1].size; j--) {
            char tmp[sizeof fl[0]];
            memcpy(tmp, &fl[j], sizeof fl[0]);
            memcpy(&fl[j], &fl[j - 1], sizeof fl[0]);
            memcpy(&fl[j - 1], tmp, sizeof fl[0]);
        }
    uint16_t crc = 0xFFFF;
    char buf[128];
    snprintf(buf, sizeof buf, "%s ", name);
    crc = qp_mav_crc((const uint8_t *)buf, strlen(buf), crc);
    for (int i = 0; i < nf; i++) {
        snprintf(buf, sizeof buf, "%s ", fl[i].type);
        crc = qp_mav_crc((const uint8_t *)buf, strlen(buf), crc);
        snprintf(buf, sizeof buf, "%s ", fl[i].name);
        crc = qp_mav_crc((const uint8_t *)buf, strlen(buf), crc);
        if (fl[i].arr) {
            uint8_t a = (uint8_t)fl[i].arr;
            crc = qp_mav_crc(&a, 1, crc);
        }
    }
    return (crc & 0xFF) ^ (crc >> 8);
}

static void test_crc_extra_against_xml(void)
{
    if (!qt_have_shared(MAVDIR "common.xml")) return;
    for (size_t i = 0; i < sizeof qp_mav_messages / sizeof qp_mav_messages[0]; i++) {
        char name[64] = "";
        unsigned id = qp_mav_messages[i].msgid;
        int c = crc_extra_from_xml(id == QP_MAV_RPM ? MAVDIR "ardupilotmega.xml" : MAVDIR "common.xml", id, name);
        if (c < 0) c = crc_extra_from_xml(MAVDIR "minimal.xml", id, name);
        printf("  %-18s id %3u CRC_EXTRA %3d (table %3d)\n", name, id, c, qp_mav_messages[i].crc_extra);
        CHECK(c == qp_mav_messages[i].crc_extra);
    }
}

static void test_crc_known_value(void)
{
    /* X.25 (MCRF4XX) of "123456789" is 0x6F91 */
    CHECK(qp_mav_crc((const uint8_t *)"123456789", 9, 0xFFFF) == 0x6F91);
}

static size_t feed(qp_mav_parser *p, const uint8_t *b, size_t n, qp_mav_msg *last, int *count)
{
    size_t used = 0;
    for (size_t i = 0; i < n; i++, used++)
        if (qp_mav_parse_byte(p, b[i], last)) (*count)++;
    return used;
}

static void test_round_trip_and_truncation(void)
{
    uint8_t f[QP_MAV_MAX_FRAME];
    size_t n = qp_mav_named_float(f, 7, 42, 191, 123456, "power", 512.25f);
    CHECK(n > 12 && n < 12 + 18); /* the name's trailing zeros are truncated */
    qp_mav_parser p;
    qp_mav_parser_init(&p);
    qp_mav_msg m;
    int c = 0;
    feed(&p, f, n, &m, &c);
    CHECK(c == 1 && m.msgid == QP_MAV_NAMED_VALUE_FLOAT && m.seq == 7 && m.sysid == 42 && m.compid == 191);
    CHECK(qp_mav_get_u32(m.payload) == 123456);
    CHECK(qp_mav_get_f32(m.payload + 4) == 512.25f);
    CHECK(!memcmp(m.payload + 8, "power\0\0\0\0\0", 10));
    /* inputs decode with units */
    uint8_t pl[20] = {0};
    qp_mav_put_f32(pl + 0, 12.5f);
    qp_mav_put_f32(pl + 4, 11.0f);
    qp_mav_put_f32(pl + 12, -1.5f);
    n = qp_mav_encode(f, 1, 1, 1, QP_MAV_VFR_HUD, pl, 20);
    feed(&p, f, n, &m, &c);
    qp_mav_inputs in;
    memset(&in, 0, sizeof in);
    CHECK(qp_mav_decode(&m, &in) && in.have_hud && in.airspeed_m_s == 12.5f && in.climb_m_s == -1.5f);
    uint8_t bp[36];
    memset(bp, 0, sizeof bp);
    for (int i = 0; i < 10; i++) bp[10 + 2 * i] = bp[11 + 2 * i] = 0xFF;
    bp[10] = (uint8_t)(48000 & 0xFF);
    bp[11] = (uint8_t)(48000 >> 8); /* one 48.000 V entry */
    bp[30] = (uint8_t)(1650 & 0xFF);
    bp[31] = (uint8_t)(1650 >> 8);  /* 16.50 A */
    qp_mav_put_u32(bp, 2500);        /* 2500 mAh */
    n = qp_mav_encode(f, 2, 1, 1, QP_MAV_BATTERY_STATUS, bp, 36);
    feed(&p, f, n, &m, &c);
    CHECK(qp_mav_decode(&m, &in) && fabs(in.voltage_v - 48.0) < 1e-4 && fabs(in.current_a - 16.5) < 1e-4 &&
          fabs(in.consumed_ah - 2.5) < 1e-6);
    /* an autopilot's HEARTBEAT: system id, type, autopilot and the armed flag */
    uint8_t hp[9] = {0};
    hp[4] = 4;    /* MAV_TYPE_HELICOPTER */
    hp[5] = 3;    /* MAV_AUTOPILOT_ARDUPILOTMEGA */
    hp[6] = 0x81; /* armed, custom mode enabled */
    hp[7] = 4;    /* MAV_STATE_ACTIVE */
    hp[8] = 3;
    n = qp_mav_encode(f, 3, 9, 1, QP_MAV_HEARTBEAT, hp, 9);
    feed(&p, f, n, &m, &c);
    CHECK(qp_mav_decode(&m, &in) && in.have_heartbeat && in.hb_sysid == 9 && in.hb_type == 4 && in.hb_autopilot == 3 &&
          (in.hb_base_mode & QP_MAV_MODE_FLAG_SAFETY_ARMED) && in.hb_system_status == 4);
    CHECK(p.stats.ok == 4);
}

static void test_malformed_and_garbage(void)
{
    uint8_t f[QP_MAV_MAX_FRAME], stream[4096];
    size_t n = 0;
    qp_mav_parser p;
    qp_mav_parser_init(&p);
    qp_mav_msg m;
    int c = 0;
    /* garbage, including start bytes, then a good frame */
    for (int i = 0; i < 300; i++) stream[n++] = (uint8_t)(i * 37 + 11);
    stream[n++] = QP_MAV_STX;
    size_t k = qp_mav_heartbeat(f, 1, 1, 191);
    memcpy(stream + n, f, k);
    n += k;
    /* a frame with a bad CRC */
    k = qp_mav_heartbeat(f, 2, 1, 191);
    f[k - 1] ^= 0x55;
    memcpy(stream + n, f, k);
    n += k;
    /* an unknown message id (valid-looking header) */
    uint8_t u[16] = {QP_MAV_STX, 2, 0, 0, 3, 1, 1, 0x34, 0x12, 0, 9, 9, 0, 0};
    memcpy(stream + n, u, 14);
    n += 14;
    /* an oversized HEARTBEAT (len 40) */
    uint8_t o[60] = {QP_MAV_STX, 40, 0, 0, 4, 1, 1, 0, 0, 0};
    memcpy(stream + n, o, 52);
    n += 52;
    /* a truncated frame followed by a good one */
    k = qp_mav_heartbeat(f, 3, 1, 191);
    memcpy(stream + n, f, 6);
    n += 6;
    k = qp_mav_named_float(f, 4, 1, 191, 5, "x", 1.0f);
    memcpy(stream + n, f, k);
    n += k;
    feed(&p, stream, n, &m, &c);
    printf("  ok %u, bad crc %u, unknown %u, bad length %u, dropped bytes %u\n", p.stats.ok, p.stats.bad_crc,
           p.stats.unknown_id, p.stats.bad_length, p.stats.bytes_dropped);
    CHECK(c == 2);
    CHECK(m.msgid == QP_MAV_NAMED_VALUE_FLOAT && m.seq == 4);
    CHECK(p.stats.bad_crc >= 1 && p.stats.unknown_id >= 1 && p.stats.bad_length >= 1);
    /* random bytes never crash or overrun and never yield a message with a bad CRC */
    unsigned s = 1;
    qp_mav_parser_init(&p);
    for (int i = 0; i < 200000; i++) {
        s = s * 1103515245u + 12345u;
        uint8_t b = (uint8_t)(s >> 16);
        if ((s >> 8) % 50 == 0) b = QP_MAV_STX;
        if (qp_mav_parse_byte(&p, b, &m)) CHECK(qp_mav_info(m.msgid) != NULL);
    }
    CHECK(p.n <= sizeof p.buf);
}

int main(void)
{
    QT_RUN(test_crc_known_value);
    QT_RUN(test_crc_extra_against_xml);
    QT_RUN(test_round_trip_and_truncation);
    QT_RUN(test_malformed_and_garbage);
    return qt_done();
}
