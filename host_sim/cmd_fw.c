/* qoptr mavlink-stream and fw-replay: a MAVLink sensor stream from a log, and the firmware's
 * application run on the host HAL over such a stream (the reference for make firmware-test). */
#include "cli.h"
#include "host_hal.h"
#include "qp_app.h"
#include "qp_mavlink.h"
#include "vehicle_responder_700.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int cmd_mavlink_stream(int argc, char **argv)
{
    bool used[256];
    if (argc > 256) return CLI_USAGE;
    cli_args a;
    cli_init(&a, argc, argv, used);
    const char *log = cli_get(&a, "--log"), *out = cli_get(&a, "--out");
    double rows = 1e9, garbage = 0, sysid = 1;
    if (!cli_number(&a, "--rows", &rows, false) || !cli_number(&a, "--garbage", &garbage, false) ||
        !cli_number(&a, "--sysid", &sysid, false))
        return CLI_USAGE;
    bool heartbeat = !cli_flag(&a, "--no-heartbeat");
    if (!cli_all_used(&a)) return CLI_USAGE;
    if (!log || !out) {
        fprintf(stderr, "qoptr: mavlink-stream needs --log LOG.csv --out STREAM.bin\n");
        return CLI_USAGE;
    }
    FILE *f = fopen(log, "r"), *o = fopen(out, "wb");
    if (!f || !o) {
        fprintf(stderr, "qoptr: mavlink-stream: cannot open files\n");
        return CLI_USAGE;
    }
    char line[512];
    if (!fgets(line, sizeof line, f)) return 1;
    uint8_t fr[QP_MAV_MAX_FRAME], seq = 0;
    unsigned s = 7;
    int n = 0;
    while (fgets(line, sizeof line, f) && n < rows) {
        double v[13] = {0};
        if (sscanf(line, "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6], &v[7],
                   &v[8], &v[9]) != 10)
            continue;
        uint8_t p[54];
        uint8_t sys = (uint8_t)sysid;
        if (heartbeat && n % 10 == 0) {
            /* the autopilot's 1 Hz HEARTBEAT: a helicopter, ArduPilot, armed, active */
            memset(p, 0, sizeof p);
            p[4] = 4;
            p[5] = 3;
            p[6] = 0x81;
            p[7] = 4;
            p[8] = 3;
            fwrite(fr, 1, qp_mav_encode(fr, seq++, sys, 1, QP_MAV_HEARTBEAT, p, 9), o);
        }
        memset(p, 0, sizeof p);
        qp_mav_put_f32(p + 0, (float)v[4]);
        qp_mav_put_f32(p + 4, (float)v[5]);
        qp_mav_put_f32(p + 12, (float)v[6]);
        fwrite(fr, 1, qp_mav_encode(fr, seq++, sys, 1, QP_MAV_VFR_HUD, p, 20), o);
        memset(p, 0, sizeof p);
        qp_mav_put_u32(p, (uint32_t)lround(v[9] * 1000.0));
        for (int i = 0; i < 10; i++) p[10 + 2 * i] = p[11 + 2 * i] = 0xFF;
        uint16_t mv = (uint16_t)lround(v[7] * 1000.0);
        p[10] = (uint8_t)mv;
        p[11] = (uint8_t)(mv >> 8);
        int16_t ca = (int16_t)lround(v[8] * 100.0);
        p[30] = (uint8_t)ca;
        p[31] = (uint8_t)((uint16_t)ca >> 8);
        fwrite(fr, 1, qp_mav_encode(fr, seq++, sys, 1, QP_MAV_BATTERY_STATUS, p, 36), o);
        memset(p, 0, sizeof p);
        qp_mav_put_f32(p, (float)v[3]);
        fwrite(fr, 1, qp_mav_encode(fr, seq++, sys, 1, QP_MAV_RPM, p, 8), o);
        memset(p, 0, sizeof p);
        qp_mav_put_u32(p, (uint32_t)v[0]);
        qp_mav_put_f32(p + 4, (float)(v[1] / 100.0));
        int16_t cdeg = (int16_t)lround((v[2] - 273.15) * 100.0);
        p[12] = (uint8_t)cdeg;
        p[13] = (uint8_t)((uint16_t)cdeg >> 8);
        fwrite(fr, 1, qp_mav_encode(fr, seq++, sys, 1, QP_MAV_SCALED_PRESSURE, p, 14), o);
        for (int g = 0; g < (int)garbage; g++) { /* garbage between rows, start bytes included */
            s = s * 1103515245u + 12345u;
            uint8_t b = (uint8_t)(s >> 16);
            if ((s >> 8) % 17 == 0) b = QP_MAV_STX;
            fputc(b, o);
        }
        n++;
    }
    fclose(f);
    return fclose(o) ? 1 : 0;
}

int cmd_fw_replay(int argc, char **argv)
{
    bool used[256];
    if (argc > 256) return CLI_USAGE;
    cli_args a;
    cli_init(&a, argc, argv, used);
    const char *in = cli_get(&a, "--stream"), *out = cli_get(&a, "--out");
    if (!cli_all_used(&a)) return CLI_USAGE;
    if (!in || !out) {
        fprintf(stderr, "qoptr: fw-replay needs --stream STREAM.bin --out OUT.bin\n");
        return CLI_USAGE;
    }
    FILE *f = fopen(in, "rb");
    if (!f) return CLI_USAGE;
    static uint8_t buf[4 << 20], obuf[4 << 20];
    size_t n = fread(buf, 1, sizeof buf, f);
    fclose(f);
    static qp_responder_700 veh;
    static qp_app app;
    qp_host_hal h = {buf, n, 0, 64, obuf, 0, sizeof obuf, 0, NULL};
    qp_hal_ops ops;
    qp_host_hal_ops(&h, &ops);
    if (qp_responder_700_app(&veh, &app, &ops, 0) != QP_OK) return 1;
    app.sensor_clock = true;
    while (h.in_pos < h.in_len) qp_app_poll(&app);
    FILE *o = fopen(out, "wb");
    if (!o) return 1;
    fwrite(obuf, 1, h.out_len, o);
    fprintf(stderr, "fw-replay: %u steps, %u frames ok, %u bad crc, %u unknown, %u bad length; worst step %u annulus evaluations (step %u)\n",
            app.steps, app.parser.stats.ok, app.parser.stats.bad_crc, app.parser.stats.unknown_id, app.parser.stats.bad_length,
            app.worst_step_evals, app.worst_step_index);
    return fclose(o) ? 1 : 0;
}

/* Decode NAMED_VALUE_FLOAT frames of a telemetry capture: prints "t name value" lines. */
int cmd_mavlink_dump(int argc, char **argv)
{
    if (argc < 3) return CLI_USAGE;
    FILE *f = fopen(argv[2], "rb");
    if (!f) return CLI_USAGE;
    static qp_mav_parser p;
    qp_mav_parser_init(&p);
    int c;
    qp_mav_msg m;
    while ((c = fgetc(f)) != EOF) {
        if (!qp_mav_parse_byte(&p, (uint8_t)c, &m) || m.msgid != QP_MAV_NAMED_VALUE_FLOAT) continue;
        char name[11] = {0};
        memcpy(name, m.payload + 8, 10);
        printf("%u %s %.6g\n", qp_mav_get_u32(m.payload), name, (double)qp_mav_get_f32(m.payload + 4));
    }
    fclose(f);
    return 0;
}
