/* The shared line parser and the readers on it: rotor, vehicle, optimizer spec, mission,
 * replay log, C81. Each case is a defect of issue 15 (or a rule of docs/robustness.md): the
 * input must be rejected naming file, line and key, or read exactly. */
#define _POSIX_C_SOURCE 200809L
#include "qp_test.h"
#include "c81.h"
#include "estimator_host.h"
#include "ini.h"
#include "optimize.h"
#include "rotor_file.h"
#include "vehicle_file.h"

#include <float.h>
#include <sys/stat.h>

static char err[1024];

/* The baseline rotor with one line replaced (or one appended when from is NULL). */
static const char *BASE = "[rotor]\nname = base\nblades = 2\ndiameter_m = 1.60\nroot_cutout_m = 0.15\n"
                          "rotor_speed_rpm = 1500\n\n[blade]\nairfoil = naca0012\nsolidity_equivalent = 0.05\n"
                          "twist_deg = 0\n\n[atmosphere]\naltitude_m = 250\ntemperature_offset_k = 15\n"
                          "\n[hub]\ntype = teeter_soft\nlag_hinge_offset_m = 0.03\nblade_mass_kg = 0.14\n";

static const char *edit(const char *from, const char *to)
{
    static char buf[4096];
    const char *p = from ? strstr(BASE, from) : NULL;
    if (!from) snprintf(buf, sizeof buf, "%s%s", BASE, to);
    else if (!p) snprintf(buf, sizeof buf, "(edit: '%s' not in BASE)", from);
    else snprintf(buf, sizeof buf, "%.*s%s%s", (int)(p - BASE), BASE, to, p + strlen(from));
    return buf;
}

/* Parse text as a rotor file; true when it is rejected with a message containing all of want
 * (NULL-terminated). */
static bool rotor_rejects(const char *text, const char *w1, const char *w2)
{
    static rotor_file rf;
    err[0] = '\0';
    if (rotor_file_parse(text, "t.ini", &rf, err, sizeof err) == 0) {
        printf("  accepted: %.60s...\n", text);
        return false;
    }
    bool ok = (!w1 || strstr(err, w1)) && (!w2 || strstr(err, w2));
    if (!ok) printf("  message: %s (wanted '%s', '%s')\n", err, w1 ? w1 : "", w2 ? w2 : "");
    return ok;
}

static void test_numbers(void)
{
    double v;
    long n;
    CHECK(num_parse("1500", &v) == NULL && v == 1500);
    CHECK(num_parse("-2.5e-3", &v) == NULL && v == -2.5e-3);
    CHECK(num_parse("1e39", &v) != NULL);          /* finite as double, infinite as float */
    CHECK(num_parse("1e308", &v) != NULL);
    CHECK(num_parse("-3.5e38", &v) != NULL);
    CHECK(num_parse("3.4e38", &v) == NULL);
    CHECK(num_parse("1e-40", &v) != NULL);         /* would become 0 or denormal in float */
    CHECK(num_parse("nan", &v) != NULL && num_parse("inf", &v) != NULL && num_parse("-Infinity", &v) != NULL);
    CHECK(num_parse("9.8.7", &v) != NULL && num_parse("abc", &v) != NULL && num_parse("2s", &v) != NULL);
    CHECK(num_parse("0x10", &v) != NULL && num_parse(" 1", &v) != NULL && num_parse("", &v) != NULL);
    CHECK(num_parse("1e", &v) != NULL && num_parse("2.5e+", &v) != NULL); /* an exponent needs digits */
    CHECK(num_parse_int("2.7", 1, 8, &n) != NULL && num_parse_int("258", 1, 8, &n) != NULL);
    CHECK(num_parse_int("1e10", 1, 8, &n) != NULL && num_parse_int("-244", 1, 255, &n) != NULL);
    CHECK(num_parse_int("3", 1, 8, &n) == NULL && n == 3);
}

static void test_rotor_values(void)
{
    CHECK(rotor_rejects(edit("rotor_speed_rpm = 1500", "rotor_speed_rpm = 1e39"), "t.ini:6: rotor_speed_rpm", "float range"));
    CHECK(rotor_rejects(edit("diameter_m = 1.60", "diameter_m = 1e308"), "t.ini:4: diameter_m", "float range"));
    CHECK(rotor_rejects(edit("rotor_speed_rpm = 1500", "rotor_speed_rpm = nan"), "t.ini:6: rotor_speed_rpm", "nan"));
    CHECK(rotor_rejects(edit("rotor_speed_rpm = 1500", "rotor_speed_rpm = 1500 rpm"), "t.ini:6: rotor_speed_rpm", "trailing text"));
    CHECK(rotor_rejects(edit("blades = 2", "blades = 2.7"), "t.ini:3: blades", "whole number"));
    CHECK(rotor_rejects(edit("blades = 2", "blades = 258"), "t.ini:3: blades", "1..8"));
    CHECK(rotor_rejects(edit("blades = 2", "blades = two"), "t.ini:3: blades", NULL));
    CHECK(rotor_rejects(edit("twist_deg = 0", "twist_deg = 0, x"), "t.ini:11: twist_deg", "item 2"));
    CHECK(rotor_rejects(edit(NULL, "[forward]\nazimuth_steps = 146\n"), "azimuth_steps", "12..144"));
    static rotor_file rf;
    CHECK(rotor_file_parse(edit(NULL, "[forward]\nazimuth_steps = 144\n"), "t.ini", &rf, err, sizeof err) == 0 && rf.n_azimuth == 144);
}

static void test_rotor_lines(void)
{
    CHECK(rotor_rejects(edit("blades = 2\n", "blades = 2\nblades = 3\n"), "t.ini:4: blades", "given twice (first at line 3)"));
    CHECK(rotor_rejects(edit("[blade]", "[blades]"), "t.ini:8:", "unknown section [blades]"));
    CHECK(rotor_rejects(edit("blades = 2", "blades"), "t.ini:3:", "expected key = value"));
    CHECK(rotor_rejects(edit("blades = 2", "blades ="), "t.ini:3: blades", "empty value"));
    char nul[600];
    snprintf(nul, sizeof nul, "%s", BASE);
    nul[30] = '\0'; /* inside line 3 */
    static rotor_file rf;
    CHECK(rotor_file_parse_n(nul, strlen(BASE), "t.ini", &rf, err, sizeof err) != 0 && strstr(err, "NUL"));
    static char longl[2000];
    memset(longl, 'x', sizeof longl - 1);
    CHECK(rotor_rejects(longl, "t.ini:1:", "longer than"));
    /* a UTF-8 byte order mark is accepted */
    static char bom[4096];
    snprintf(bom, sizeof bom, "\xEF\xBB\xBF%s", BASE);
    CHECK(rotor_file_parse(bom, "t.ini", &rf, err, sizeof err) == 0 && rf.def.n_blades == 2);
    /* CRLF line ends */
    CHECK(rotor_file_parse("[rotor]\r\nblades = 2\r\nradius_m = 0.8\r\nrotor_speed_rpm = 1500\r\n[blade]\r\nairfoil = naca0012\r\n"
                           "chord_m = 0.06\r\n", "t.ini", &rf, err, sizeof err) == 0 && rf.def.chord_m.v[0] == (qp_real)0.06);
}

static void test_rotor_names(void)
{
    static rotor_file rf;
    /* '#' glued to text is part of the name; after a blank it starts a comment; quotes keep all */
    CHECK(rotor_file_parse(edit("name = base", "name = rotor#2"), "t.ini", &rf, err, sizeof err) == 0 && !strcmp(rf.name, "rotor#2"));
    CHECK(rotor_file_parse(edit("name = base", "name = rotor #2"), "t.ini", &rf, err, sizeof err) == 0 && !strcmp(rf.name, "rotor"));
    CHECK(rotor_file_parse(edit("name = base", "name = \"Rotor #2; test\"  # comment"), "t.ini", &rf, err, sizeof err) == 0 &&
          !strcmp(rf.name, "Rotor #2; test"));
    CHECK(rotor_rejects(edit("name = base", "name = \"Rotor"), "t.ini:2:", "unterminated quote"));
    /* no unquoted value starts with a comment character (found by fuzz_rotor: "name =# a\"b") */
    CHECK(rotor_rejects(edit("name = base", "name =# a\"b"), "t.ini:2: name", "empty value"));
    CHECK(rotor_file_parse(edit("name = base", "name = a\"b#c"), "t.ini", &rf, err, sizeof err) == 0 && !strcmp(rf.name, "a\"b#c"));
    CHECK(rotor_rejects(edit("name = base", "name = \"a\" b"), "t.ini:2: name", "after the closing quote"));
    static char longname[200];
    snprintf(longname, sizeof longname, "name = %070d", 7);
    CHECK(rotor_rejects(edit("name = base", longname), "t.ini:2: name", "longer than 63"));
    /* the writer quotes such a name, so it reads back */
    CHECK(rotor_file_parse(edit("name = base", "name = \" Rotor #2 \""), "t.ini", &rf, err, sizeof err) == 0);
    FILE *f = tmpfile();
    CHECK(rotor_file_write(f, &rf, NULL) == 0);
    static char buf[8192];
    rewind(f);
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = 0;
    fclose(f);
    static rotor_file back;
    CHECK(rotor_file_parse(buf, "w.ini", &back, err, sizeof err) == 0 && !strcmp(back.name, " Rotor #2 "));
}

static void test_rotor_whole_file(void)
{
    /* range errors of the whole-file steps name the key and its line, in the user's words */
    CHECK(rotor_rejects(edit("solidity_equivalent = 0.05", "solidity_equivalent = 0.99"), "t.ini:10: [blade] solidity_equivalent", NULL));
    CHECK(rotor_rejects(edit("altitude_m = 250", "altitude_m = 25000"), "t.ini:14: [atmosphere] altitude_m", "out of range"));
    CHECK(rotor_rejects(edit("root_cutout_m = 0.15", "root_cutout_m = 0.79"), "t.ini:5: [rotor] root_cutout_m", NULL));
    CHECK(rotor_rejects(edit("lag_hinge_offset_m = 0.03", "lag_hinge_offset_m = 0.5"), "t.ini:19: [hub] lag_hinge_offset_m", NULL));
    CHECK(rotor_rejects(edit("diameter_m = 1.60\n", ""), "t.ini: [rotor] radius_m", "missing"));
    CHECK(!strstr(err, ":0:"));
    CHECK(rotor_rejects(edit("blade_mass_kg = 0.14\n", "blade_mass_kg = 0.14\nflap_inertia_kg_m2 = 0.03\n"), "flap_inertia_kg_m2", "linear"));
    /* keys that contradict each other */
    CHECK(rotor_rejects(edit("diameter_m = 1.60\n", "diameter_m = 1.60\nradius_m = 0.8\n"), "diameter_m", "not both"));
    CHECK(rotor_rejects(edit("solidity_equivalent = 0.05\n", "chord_m = 0.06, 0.05\nchord_r = 0.2, 0.6, 1.0\n"), "chord_m", "as many values"));
}

static void test_rotor_hub_and_writer(void)
{
    static rotor_file rf, back;
    CHECK(rotor_file_parse(edit("type = teeter_soft", "type = articulated_flap\nflap_hinge_offset_m = 0.04"), "t.ini", &rf, err, sizeof err) == 0);
    CHECK(rf.hub.kind == QP_HUB_ARTICULATED && rf.hub.no_lag);
    FILE *f = tmpfile();
    CHECK(rotor_file_write(f, &rf, "t") == 0);
    static char buf[8192];
    rewind(f);
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = 0;
    fclose(f);
    CHECK(strstr(buf, "type = articulated_flap") != NULL);
    CHECK(rotor_file_parse(buf, "w.ini", &back, err, sizeof err) == 0 && back.hub.no_lag && back.hub.flap_hinge_r == rf.hub.flap_hinge_r);
    CHECK(back.blade_mass_kg == rf.blade_mass_kg && back.altitude_m == rf.altitude_m);
    /* the writer refuses what its parser would reject, instead of printing "inf" */
    rotor_file bad = rf;
    bad.op.rotor_speed_rpm = (qp_real)INFINITY;
    f = tmpfile();
    CHECK(rotor_file_write(f, &bad, NULL) != 0);
    fclose(f);
    bad = rf;
    bad.blade_mass_kg = 1e39;
    f = tmpfile();
    CHECK(rotor_file_write(f, &bad, NULL) != 0);
    fclose(f);
}

static void test_files(void)
{
    static rotor_file rf;
    CHECK(rotor_file_load("host_sim", &rf, err, sizeof err) != 0 && strstr(err, "is a directory"));
    CHECK(rotor_file_load("tests/host_sim/no_such.ini", &rf, err, sizeof err) != 0 && strstr(err, "cannot open"));
    CHECK(rotor_file_load("/dev/null", &rf, err, sizeof err) != 0 && strstr(err, "not a regular file"));
}

/* A vehicle file in build/ next to a copy of the baseline rotor; returns its path. */
static const char *vehicle_text(const char *from, const char *to)
{
    static char text[4096];
    FILE *in = fopen("tables/vehicles/responder_700/responder_700.ini", "r");
    size_t n = in ? fread(text, 1, sizeof text - 1, in) : 0;
    if (in) fclose(in);
    text[n] = 0;
    char *p = strstr(text, from);
    if (!p) return "(edit not found)";
    static char out[4096];
    snprintf(out, sizeof out, "%.*s%s%s", (int)(p - text), text, to, p + strlen(from));
    return out;
}

static bool vehicle_rejects(const char *text, const char *w1, const char *w2)
{
    static vehicle_file vf;
    err[0] = '\0';
    if (vehicle_file_parse_n(text, strlen(text), "tables/vehicles/responder_700/v.ini", &vf, err, sizeof err) == 0) {
        printf("  accepted vehicle\n");
        return false;
    }
    bool ok = (!w1 || strstr(err, w1)) && (!w2 || strstr(err, w2));
    if (!ok) printf("  message: %s (wanted '%s', '%s')\n", err, w1 ? w1 : "", w2 ? w2 : "");
    return ok;
}

static void test_vehicle(void)
{
    static vehicle_file vf;
    const char *ok = vehicle_text("mass_kg = 8.0", "mass_kg = 8.0");
    CHECK(vehicle_file_parse_n(ok, strlen(ok), "tables/vehicles/responder_700/v.ini", &vf, err, sizeof err) == 0 && vf.v.cells == 12);
    CHECK(vehicle_rejects(vehicle_text("blades = 2", "blades = 258"), "v.ini:15: blades", "1..8"));
    CHECK(vehicle_rejects(vehicle_text("blades = 2", "blades = 2.7"), "v.ini:15: blades", NULL));
    CHECK(vehicle_rejects(vehicle_text("ocv_soc = 0, 0.05,", "ocv_soc = 0.05,"), "values, but", NULL)); /* 7 against 8 */
    CHECK(vehicle_rejects(vehicle_text("chord_m = 0.025\n", ""), "[tail_rotor] chord_m", "missing"));
    CHECK(vehicle_rejects(vehicle_text("blades = 2", "blades = 1e10"), "v.ini:15: blades", NULL));
    CHECK(vehicle_rejects(vehicle_text("cells = 12", "cells = 268"), "v.ini:37: cells", "1..255"));
    CHECK(vehicle_rejects(vehicle_text("cells = 12", "cells = -244"), "v.ini:37: cells", NULL));
    CHECK(vehicle_rejects(vehicle_text("mass_kg = 8.0", "mass_kg = oops"), "v.ini:8: mass_kg", "not a number"));
    CHECK(vehicle_rejects(vehicle_text("mass_kg = 8.0", "mass_kg = 8.0\nmass_kg = 9"), "mass_kg", "given twice"));
    /* a tail rotor that qp_rotor_init rejects (chord above half the radius, cutout beyond 0.9 R) */
    CHECK(vehicle_rejects(vehicle_text("chord_m = 0.025", "chord_m = 0.2"), "v.ini:16: [tail_rotor] chord_m", "rotor model"));
    CHECK(vehicle_rejects(vehicle_text("root_cutout_m = 0.03", "root_cutout_m = 0.125"), "[tail_rotor] root_cutout_m", NULL));
    /* the core's vehicle validation, named by the file's key */
    CHECK(vehicle_rejects(vehicle_text("motor_efficiency = 0.90", "motor_efficiency = 1.5"), "v.ini:32: [drivetrain] motor_efficiency", NULL));
    CHECK(vehicle_rejects(vehicle_text("rotor_file = responder_700_main.ini", "rotor_file = none.ini"), "[vehicle] rotor_file", "cannot open"));
}

/* issue 15 item 1: a path of about 480 characters and a 400-byte message buffer */
static void test_vehicle_long_path(void)
{
    char dir[700] = "build/longpath";
    mkdir("build", 0755);
    mkdir(dir, 0755);
    for (int i = 0; i < 8; i++) {
        size_t l = strlen(dir);
        snprintf(dir + l, sizeof dir - l, "/%060d", i);
        mkdir(dir, 0755);
    }
    char path[800];
    snprintf(path, sizeof path, "%s/v.ini", dir);
    FILE *f = fopen(path, "w");
    CHECK(f != NULL);
    if (!f) return;
    fputs("[vehicle]\nname = x\nmass_kg = oops\n", f);
    fclose(f);
    /* guard bytes after the 400 the loader may use */
    static char buf[400 + 4096]; /* an overrun lands in the guard bytes */
    memset(buf, 'G', sizeof buf);
    static vehicle_file vf;
    CHECK(vehicle_file_load(path, &vf, buf, 400) != 0);
    bool intact = true;
    for (size_t i = 400; i < sizeof buf; i++) intact &= buf[i] == 'G';
    CHECK(intact && memchr(buf, '\0', 400) != NULL);
    f = fopen(path, "w");
    fputs("[vehicle]\nname = x\n", f); /* a whole-file error */
    fclose(f);
    memset(buf, 'G', sizeof buf);
    CHECK(vehicle_file_load(path, &vf, buf, 400) != 0);
    intact = true;
    for (size_t i = 400; i < sizeof buf; i++) intact &= buf[i] == 'G';
    CHECK(intact);
}

static bool spec_rejects(const char *text, const char *w1, const char *w2)
{
    static opt_spec s;
    err[0] = '\0';
    if (opt_spec_parse_n(text, strlen(text), "s.ini", &s, err, sizeof err) == 0) return false;
    bool ok = (!w1 || strstr(err, w1)) && (!w2 || strstr(err, w2));
    if (!ok) printf("  message: %s\n", err);
    return ok;
}

static void test_spec(void)
{
    static opt_spec s;
    const char *good = "[objective]\nthrust_n = 82.42\n[search]\nstarts = 2\n";
    CHECK(opt_spec_parse_n(good, strlen(good), "s.ini", &s, err, sizeof err) == 0 && s.starts == 2 && s.thrust_n == 82.42);
    CHECK(spec_rejects("[objective]\nthrust_n = 82\n[search]\nthrust_n = 90\n", "s.ini:4: thrust_n", "given twice"));
    CHECK(spec_rejects("starts = 2.5\n", "s.ini:1: starts", "whole number"));
    CHECK(spec_rejects("thrust_n = 1e39\n", "s.ini:1: thrust_n", "float range"));
    CHECK(spec_rejects("max_evaluations = 6000 junk\n", "s.ini:1: max_evaluations", NULL));
    CHECK(spec_rejects("[bogus]\n", "s.ini:1:", "unknown section"));
    CHECK(spec_rejects("forward_weights = 0.5\n", "forward_weights", "forward_speeds_m_s"));
    CHECK(spec_rejects("thrust_nn = 3\n", "s.ini:1: thrust_nn", "unknown key"));
}

static bool mission_rejects(const char *text, const char *w1, const char *w2)
{
    segment seg[8];
    int n;
    err[0] = '\0';
    if (mission_parse_n(text, strlen(text), "m.mission", seg, 8, &n, err, sizeof err) == 0) return false;
    bool ok = (!w1 || strstr(err, w1)) && (!w2 || strstr(err, w2));
    if (!ok) printf("  message: %s\n", err);
    return ok;
}

static void test_mission(void)
{
    segment seg[8];
    int n = 0;
    const char *good = "# comment\nhover 30\ncruise 180 12 # fast\nclimb 20 0 2\n";
    CHECK(mission_parse_n(good, strlen(good), "m", seg, 8, &n, err, sizeof err) == 0 && n == 3 && seg[1].speed == 12 && seg[2].climb == 2);
    CHECK(mission_rejects("hover 30\ncruise nan 12\n", "m.mission:2: duration_s", "nan"));
    CHECK(mission_rejects("cruise 180 nan\n", "m.mission:1: speed_m_s", "nan"));
    CHECK(mission_rejects("cruise 2s\n", "m.mission:1: duration_s", "trailing text"));
    CHECK(mission_rejects("hover 30 0 0 junk\n", "m.mission:1:", "trailing text"));
    CHECK(mission_rejects("hover 30 0 0 0\n", "m.mission:1:", "trailing text"));
    CHECK(mission_rejects("glide 30\n", "m.mission:1:", "hover, climb, cruise or descent"));
    CHECK(mission_rejects("cruise 30 41\n", "m.mission:1: speed_m_s", NULL));
    CHECK(mission_rejects("hover 0\n", "m.mission:1: duration_s", NULL)); /* a segment lasts some time */
    CHECK(mission_rejects("# nothing\n", "no segments", NULL));
}

static void test_replay_fields(void)
{
    static vehicle_file vf;
    static qp_rotor mr, tr;
    qp_diag d = {0};
    CHECK(vehicle_file_load("tables/vehicles/responder_700/responder_700.ini", &vf, err, sizeof err) == 0);
    CHECK(qp_rotor_init(&vf.main.def, &mr, &d) == QP_OK && qp_rotor_init(&vf.tail, &tr, &d) == QP_OK);
    qp_est_config cfg;
    CHECK(qp_est_config_defaults(&cfg, &vf.v, &qp_map_responder_700, &mr, &tr) == QP_OK);
    const char *rows[] = {"0,101325.0,288.09,1497.8,abc,0.00,-0.07,49.877,15.890,0.00000,812.68,1.000000,1639.8\n",
                          "0,101325.0,288.09,1497.8,9.8.7,0.00,-0.07,49.877,15.890,0.00000,812.68,1.000000,1639.8\n",
                          "0,101325.0,288.09,1e39,0,0.00,-0.07,49.877,15.890,0.00000,812.68,1.000000,1639.8\n",
                          "0.5,101325.0,288.09,1497.8,0,0.00,-0.07,49.877,15.890,0.00000,812.68,1.000000,1639.8\n",
                          "0,101325.0,288.09,1497.8,0,0.00,-0.07,49.877,15.890,0.00000,812.68,1.000000\n"};
    const char *want[] = {"r.csv:2: airspeed_m_s: 'abc'", "r.csv:2: airspeed_m_s: '9.8.7'", "r.csv:2: rotor_rpm", "r.csv:2: time_ms",
                          "r.csv:2: expected 13"};
    for (int i = 0; i < 5; i++) {
        char text[600];
        snprintf(text, sizeof text, "%s\n%s", LOG_HEADER, rows[i]);
        FILE *f = fmemopen(text, strlen(text), "r");
        err[0] = 0;
        CHECK(f && replay_stream(f, "r.csv", &cfg, NULL, NULL, err, sizeof err) != 0 && strstr(err, want[i]));
        if (!strstr(err, want[i])) printf("  message: %s\n", err);
        if (f) fclose(f);
    }
    /* empty fields are missing samples, "nan" a corrupt one: both still read */
    char text[600];
    snprintf(text, sizeof text, "%s\n0,101325.0,nan,1497.8,,0.00,-0.07,49.877,15.890,0.00000,812.68,1.000000,1639.8\n", LOG_HEADER);
    FILE *f = fmemopen(text, strlen(text), "r");
    CHECK(f && replay_stream(f, "r.csv", &cfg, NULL, NULL, err, sizeof err) == 0);
    if (f) fclose(f);
    /* a "nan" airspeed reaches the estimator as NaN, which it rejects; the same row with 0 m/s,
     * a plausible reading, is taken (a reader that turned "nan" into 0 would pass it silently) */
    static est_trace trc;
    const char *air[2] = {"nan", "0"};
    for (int k = 0; k < 2; k++) {
        memset(&trc, 0, sizeof trc);
        snprintf(text, sizeof text, "%s\n0,101325.0,288.09,1497.8,%s,0.00,-0.07,49.877,15.890,0.00000,812.68,1.000000,1639.8\n",
                 LOG_HEADER, air[k]);
        f = fmemopen(text, strlen(text), "r");
        CHECK(f && replay_stream(f, "r.csv", &cfg, NULL, &trc, err, sizeof err) == 0);
        if (f) fclose(f);
        CHECK(trc.n == 1);
        CHECK(k == 0 ? (trc.flags[0] & QP_EST_REJECTED) != 0 : (trc.flags[0] & QP_EST_REJECTED) == 0);
    }
}

static int c81_text(const char *text, c81_table *t)
{
    FILE *f = fmemopen((void *)text, strlen(text), "r");
    if (!f) return -2;
    int r = c81_read(f, t, err, sizeof err);
    fclose(f);
    return r;
}

static void test_c81(void)
{
    static c81_table t;
    const char *good = "TEST                           1 2 1 2 1 2\n       0.000\n-10.000 -0.800\n 10.000  0.800\n"
                       "       0.000\n-10.000  0.020\n 10.000  0.020\n       0.000\n-10.000  0.000\n 10.000  0.000\n";
    CHECK(c81_text(good, &t) == 0 && t.cd.v[1][0] == 0.02);
    CHECK(c81_check_coefficients(&t, err, sizeof err) == 0);
    char bad[1024];
    snprintf(bad, sizeof bad, "%s", good);
    memcpy(strstr(bad, "-0.800"), "0.58E61", 7) /* beyond float */;
    CHECK(c81_text(bad, &t) != 0 && strstr(err, "line 3"));
    const char *mach = "TEST                           2 2 1 2 1 2\n        0.500  0.300\n-10.000 -0.800 -0.700\n 10.000  0.800  0.700\n"
                       "       0.000\n-10.000  0.020\n 10.000  0.020\n       0.000\n-10.000  0.000\n 10.000  0.000\n";
    CHECK(c81_text(mach, &t) != 0 && strstr(err, "line 2") && strstr(err, "ascend"));
    snprintf(bad, sizeof bad, "%s", good);
    memcpy(strstr(bad, " 0.020"), "-0.020", 6);
    CHECK(c81_text(bad, &t) == 0 && c81_check_coefficients(&t, err, sizeof err) != 0 && strstr(err, "Cd"));
    snprintf(bad, sizeof bad, "%s", good);
    memcpy(strstr(bad, " 0.800"), " 0.8 x", 6);
    CHECK(c81_text(bad, &t) != 0 && strstr(err, "line 4"));
    /* two alphas that one 7-column field cannot tell apart: the writer refuses */
    CHECK(c81_text(good, &t) == 0);
    t.cl.alpha_deg[0] = 10.0000001;
    t.cl.alpha_deg[1] = 10.0000002;
    FILE *f = tmpfile();
    CHECK(c81_write(f, &t) != 0);
    fclose(f);
    CHECK(c81_text(good, &t) == 0);
    t.cm.v[0][0] = 12345678.0; /* does not fit 7 columns */
    f = tmpfile();
    CHECK(c81_write(f, &t) != 0);
    fclose(f);
}

/* The C81 reproducers of ../shared/reliability: each rejected, naming its line or block. */
static void test_c81_reproducers(void)
{
    const char *R = "../shared/reliability";
    if (!qt_have_shared(R)) return;
    const char *files[] = {"c81_value_beyond_float.c81", "c81_descending_mach.c81", "c81_negative_cd.c81",
                           "c81_roundtrip_alpha_collapse.c81"};
    for (int i = 0; i < 4; i++) {
        char path[256];
        snprintf(path, sizeof path, "%s/%s", R, files[i]);
        FILE *f = fopen(path, "r");
        CHECK(f != NULL);
        if (!f) continue;
        static c81_table t;
        err[0] = 0;
        int r = c81_read(f, &t, err, sizeof err);
        fclose(f);
        if (!r) r = c81_check_coefficients(&t, err, sizeof err);
        CHECK(r != 0 && (strstr(err, "line ") || strstr(err, "Cd block")));
        printf("  %s: %s\n", files[i], err);
    }
}

int main(void)
{
    QT_RUN(test_numbers);
    QT_RUN(test_rotor_values);
    QT_RUN(test_rotor_lines);
    QT_RUN(test_rotor_names);
    QT_RUN(test_rotor_whole_file);
    QT_RUN(test_rotor_hub_and_writer);
    QT_RUN(test_files);
    QT_RUN(test_vehicle);
    QT_RUN(test_vehicle_long_path);
    QT_RUN(test_spec);
    QT_RUN(test_mission);
    QT_RUN(test_replay_fields);
    QT_RUN(test_c81);
    QT_RUN(test_c81_reproducers);
    return qt_done();
}
