/* qoptr vehicle-c: the compiled-in vehicle definition (main and tail rotor, vehicle data) written
 * as C from a vehicle file, so the firmware's copy is generated, never typed by hand. */
#include "cli.h"
#include "vehicle_file.h"

#include <stdlib.h>
#include <string.h>

/* A qp_real literal that reads the same from a float and a double build of qoptr: 7 significant
 * digits (a float's), always with a decimal point or exponent so QP_C() can append its suffix. */
static void put_real(FILE *f, qp_real x)
{
    char b[40];
    snprintf(b, sizeof b, "%.7g", (double)x);
    if (!strpbrk(b, ".eEn")) strcat(b, ".0");
    fprintf(f, "QP_C(%s)", b);
}

/* "    dst = value;" */
static void put_set(FILE *f, const char *dst, qp_real x)
{
    fprintf(f, "    %s = ", dst);
    put_real(f, x);
    fprintf(f, ";\n");
}

static void put_array(FILE *f, const char *dst, const qp_real *x, int n)
{
    char b[160];
    for (int i = 0; i < n; i++) {
        snprintf(b, sizeof b, "%s[%d]", dst, i);
        put_set(f, b, x[i]);
    }
}

static const char *shape_kind_name(qp_shape_kind k)
{
    switch (k) {
    case QP_SHAPE_BEZIER: return "QP_SHAPE_BEZIER";
    case QP_SHAPE_PCHIP: return "QP_SHAPE_PCHIP";
    default: return "QP_SHAPE_LINEAR";
    }
}

static void put_shape(FILE *f, const char *dst, const qp_shape *s)
{
    char b[160];
    fprintf(f, "    %s.kind = %s;\n    %s.n = %u;\n", dst, shape_kind_name(s->kind), dst, (unsigned)s->n);
    snprintf(b, sizeof b, "%s.r", dst);
    put_array(f, b, s->r, s->n);
    snprintf(b, sizeof b, "%s.v", dst);
    put_array(f, b, s->v, s->n);
}

/* Assignments rather than a const initialiser: the definitions hold 64-point shapes, and a
 * const copy of them would cost the firmware about 2 KB of flash for a few dozen values. */
static void put_rotor(FILE *f, const char *p, const qp_rotor_def *d)
{
    char b[160];
    fprintf(f, "    memset(%s, 0, sizeof *%s);\n    %s->n_blades = %u;\n", p, p, p, (unsigned)d->n_blades);
    snprintf(b, sizeof b, "%s->radius_m", p);
    put_set(f, b, d->radius_m);
    snprintf(b, sizeof b, "%s->root_cutout_m", p);
    put_set(f, b, d->root_cutout_m);
    snprintf(b, sizeof b, "%s->chord_m", p);
    put_shape(f, b, &d->chord_m);
    snprintf(b, sizeof b, "%s->twist_deg", p);
    put_shape(f, b, &d->twist_deg);
    fprintf(f, "    %s->n_segments = %u;\n", p, (unsigned)d->n_segments);
    snprintf(b, sizeof b, "%s->segment_end_r", p);
    put_array(f, b, d->segment_end_r, d->n_segments);
    for (int i = 0; i < d->n_segments; i++) fprintf(f, "    %s->airfoil[%d] = &qp_table_%s;\n", p, i, d->airfoil[i]->name);
    fprintf(f, "    %s->n_stations = %u;\n    %s->tip_clustered = %s;\n", p, (unsigned)d->n_stations, p,
            d->tip_clustered ? "true" : "false");
    /* the hover model (docs/validation-fidelity.md): the host's and the firmware's must agree */
    fprintf(f, "    %s->physics.swirl = %s;\n    %s->physics.tip_loss_far_wake = %s;\n", p,
            d->physics.swirl ? "true" : "false", p, d->physics.tip_loss_far_wake ? "true" : "false");
    if (d->physics.tip_correction_shen) fprintf(f, "    %s->physics.tip_correction_shen = true;\n", p);
    if (d->physics.profile_drag_factor != 0) {
        snprintf(b, sizeof b, "%s->physics.profile_drag_factor", p);
        put_set(f, b, d->physics.profile_drag_factor);
    }
    if (d->physics.induced_factor != 0) {
        snprintf(b, sizeof b, "%s->physics.induced_factor", p);
        put_set(f, b, d->physics.induced_factor);
    }
}

#define PUT_FIELD(f, v, field) put_set(f, "v->" #field, (v)->field)

static void put_vehicle(FILE *f, const qp_vehicle_def *v)
{
    fprintf(f, "    memset(v, 0, sizeof *v);\n");
    PUT_FIELD(f, v, mass_kg);
    PUT_FIELD(f, v, flat_plate_m2);
    PUT_FIELD(f, v, download_factor);
    PUT_FIELD(f, v, tail_arm_m);
    PUT_FIELD(f, v, tail_gear_ratio);
    PUT_FIELD(f, v, tail_blade_mass_kg);
    PUT_FIELD(f, v, eff_gearbox);
    PUT_FIELD(f, v, eff_motor);
    PUT_FIELD(f, v, eff_esc);
    PUT_FIELD(f, v, avionics_w);
    fprintf(f, "    v->cells = %u;\n", (unsigned)v->cells);
    PUT_FIELD(f, v, capacity_ah);
    PUT_FIELD(f, v, r_internal_ohm);
    PUT_FIELD(f, v, reserve_frac);
    fprintf(f, "    v->n_ocv = %u;\n", (unsigned)v->n_ocv);
    put_array(f, "v->ocv_soc", v->ocv_soc, v->n_ocv);
    put_array(f, "v->ocv_v", v->ocv_v, v->n_ocv);
    PUT_FIELD(f, v, min_rpm);
    PUT_FIELD(f, v, max_rpm);
    PUT_FIELD(f, v, rpm_nominal);
    PUT_FIELD(f, v, ct_sigma_max);
    PUT_FIELD(f, v, load_factor);
    PUT_FIELD(f, v, tip_mach_max);
}

/* --main-stations / --tail-stations: the onboard annulus counts (0 when absent: keep the file's) */
static bool stations_arg(cli_args *a, const char *key, int *n)
{
    double x = 0.0;
    *n = 0;
    if (!cli_number(a, key, &x, false)) return false;
    if (x == 0.0) return true;
    if (x != (double)(int)x || x < 4 || x > QP_MAX_STATIONS) {
        fprintf(stderr, "qoptr: %s: an integer from 4 to %d (annuli of the rotor definition)\n", key, QP_MAX_STATIONS);
        return false;
    }
    *n = (int)x;
    return true;
}

int cmd_vehicle_c(int argc, char **argv)
{
    cli_args a;
    if (!cli_init(&a, argc, argv)) return CLI_USAGE;
    const char *veh = cli_get(&a, "--vehicle"), *out = cli_get(&a, "--out"), *name = cli_get(&a, "--name");
    int ms = 0, ts = 0;
    if (!stations_arg(&a, "--main-stations", &ms) || !stations_arg(&a, "--tail-stations", &ts) || !cli_all_used(&a))
        return CLI_USAGE;
    if (!veh || !out) {
        fprintf(stderr, "qoptr: vehicle-c needs --vehicle FILE and --out FILE.c\n");
        return CLI_USAGE;
    }
    static vehicle_file vf;
    if (!cli_load_vehicle("--vehicle", veh, &vf)) return CLI_USAGE;
    if (ms) vf.main.def.n_stations = (uint8_t)ms;
    if (ts) vf.tail.n_stations = (uint8_t)ts;
    const char *cn = name ? name : vf.name[0] ? vf.name : "vehicle";
    if (strspn(cn, "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") != strlen(cn) || strlen(cn) > 60) {
        fprintf(stderr, "qoptr: %s: '%s' is not a C name (letters, digits, _; at most 60)\n", name ? "--name" : veh, cn);
        return CLI_USAGE;
    }
    FILE *f = fopen(out, "w");
    if (!f) {
        fprintf(stderr, "qoptr: --out: cannot write %s\n", out);
        return 1;
    }
    char opts[64] = "";
    if (ms) snprintf(opts, sizeof opts, " --main-stations %d", ms);
    if (ts) snprintf(opts + strlen(opts), sizeof opts - strlen(opts), " --tail-stations %d", ts);
    fprintf(f, "/* Generated by `qoptr vehicle-c --vehicle %s%s --out %s`: do not edit.\n"
               " * The %s vehicle as compiled into the firmware: main and tail rotor definitions and the\n"
               " * vehicle definition of the vehicle file (the annulus counts may be set for the target). */\n"
               "#include \"qp_tables.h\"\n#include \"qp_vehicle.h\"\n\n#include <string.h>\n\n",
            veh, opts, out, cn);
    fprintf(f, "/* Fill the main and tail rotor and the vehicle definitions (every other field zero). */\n"
               "void qp_%s_vehicle_defs(qp_rotor_def *main_def, qp_rotor_def *tail_def, qp_vehicle_def *v);\n"
               "void qp_%s_vehicle_defs(qp_rotor_def *main_def, qp_rotor_def *tail_def, qp_vehicle_def *v)\n{\n",
            cn, cn);
    put_rotor(f, "main_def", &vf.main.def);
    put_rotor(f, "tail_def", &vf.tail);
    put_vehicle(f, &vf.v);
    fprintf(f, "}\n");
    return fclose(f) == 0 ? 0 : 1;
}
