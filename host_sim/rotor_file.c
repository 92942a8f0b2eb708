/* Rotor file reader/writer. */
#include "rotor_file.h"
#include "cli.h"
#include "ini.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define MAXV QP_MAX_SHAPE_POINTS
#define PI 3.14159265358979323846

static const char *INFLOW_NAMES[QP_INFLOW_COUNT] = {"uniform", "glauert", "coleman", "drees", "payne",
                                                  "white-blake", "pitt-peters", "pitt-peters-moments",
                                                  "mangler-squire", "howlett"};

int forward_inflow_parse(const char *s)
{
    for (int i = 0; i < QP_INFLOW_COUNT; i++)
        if (!strcmp(s, INFLOW_NAMES[i])) return i;
    return -1;
}

const char *forward_inflow_name(qp_inflow_model m)
{
    return (unsigned)m < QP_INFLOW_COUNT ? INFLOW_NAMES[m] : "?";
}

/* ---- reading: one handler per section, then the whole-file steps ------------------------ */
static const char *const SECTIONS[] = {"rotor", "blade", "atmosphere", "hover", "hub", "forward", NULL};
static const char *const SHAPES[] = {"linear", "bezier", "pchip"};
static const qp_shape_kind SHAPE_KIND[] = {QP_SHAPE_LINEAR, QP_SHAPE_BEZIER, QP_SHAPE_PCHIP};
static const char *const HUBS[] = {"articulated", "teeter_soft", "teeter_stiff", "articulated_flap"};
static const char *const MASSES[] = {"uniform", "linear"};
static const char *const COMPRESS[] = {"none", "pg", "kaplan"};

/* What the keys said, before the whole-file steps turn it into a definition. */
typedef struct {
    double chord[MAXV], chord_r[MAXV], twist[MAXV], twist_r[MAXV], seg_end[QP_MAX_AIRFOIL_SEGMENTS];
    int n_chord, n_chord_r, n_twist, n_twist_r, n_seg_end, n_airfoils;
    double sigma_e, taper_ratio, taper_start_r, diameter, radius, rpm;
    double rho, mu, a, hub_flap, hub_lag, hub_us;
    long blades;
} raw;

static bool given(const ini_reader *r, const char *section, const char *key)
{
    return ini_line_of(r, section, key) > 0;
}

static int key_rotor(ini_reader *r, rotor_file *o, raw *w)
{
    const char *k = r->key;
    long n;
    if (!strcmp(k, "name")) return ini_text(r, o->name, sizeof o->name);
    if (!strcmp(k, "blades")) return ini_int(r, 1, 8, &w->blades);
    if (!strcmp(k, "radius_m")) return ini_real(r, &w->radius);
    if (!strcmp(k, "diameter_m")) return ini_real(r, &w->diameter);
    if (!strcmp(k, "rotor_speed_rpm")) return ini_real(r, &w->rpm);
    if (!strcmp(k, "tip_clustered")) return ini_bool(r, &o->def.tip_clustered);
    if (!strcmp(k, "root_cutout_m")) {
        double v;
        if (ini_real(r, &v)) return -1;
        o->def.root_cutout_m = (qp_real)v;
        return 0;
    }
    if (!strcmp(k, "stations")) {
        if (ini_int(r, 4, QP_MAX_STATIONS, &n)) return -1;
        o->def.n_stations = (uint8_t)n;
        return 0;
    }
    return ini_fail(r, "unknown key in [rotor]");
}

static int key_airfoils(ini_reader *r, rotor_file *o, raw *w)
{
    char *it[QP_MAX_AIRFOIL_SEGMENTS];
    if (ini_items(r, it, QP_MAX_AIRFOIL_SEGMENTS, &w->n_airfoils)) return -1;
    for (int i = 0; i < w->n_airfoils; i++) {
        const qp_airfoil_table *t = cli_table(it[i]);
        if (!t) return ini_fail(r, "unknown airfoil '%s' (see qoptr polar --help)", it[i]);
        o->def.airfoil[i] = t;
        snprintf(o->airfoil_names[i], sizeof o->airfoil_names[i], "%s", t->name);
    }
    return 0;
}

static int key_blade(ini_reader *r, rotor_file *o, raw *w)
{
    const char *k = r->key;
    int e;
    if (!strcmp(k, "airfoil") || !strcmp(k, "airfoils")) {
        if (given(r, "blade", k[7] ? "airfoil" : "airfoils")) return ini_fail(r, "give airfoil or airfoils, not both");
        return key_airfoils(r, o, w);
    }
    if (!strcmp(k, "airfoil_end_r")) return ini_list(r, w->seg_end, QP_MAX_AIRFOIL_SEGMENTS, &w->n_seg_end);
    if (!strcmp(k, "chord_m")) return ini_list(r, w->chord, MAXV, &w->n_chord);
    if (!strcmp(k, "chord_r")) return ini_list(r, w->chord_r, MAXV, &w->n_chord_r);
    if (!strcmp(k, "twist_deg")) return ini_list(r, w->twist, MAXV, &w->n_twist);
    if (!strcmp(k, "twist_r")) return ini_list(r, w->twist_r, MAXV, &w->n_twist_r);
    if (!strcmp(k, "chord_shape") || !strcmp(k, "twist_shape")) {
        if (ini_enum(r, SHAPES, 3, &e)) return -1;
        (k[0] == 'c' ? &o->def.chord_m : &o->def.twist_deg)->kind = SHAPE_KIND[e];
        return 0;
    }
    if (!strcmp(k, "solidity_equivalent")) return ini_real(r, &w->sigma_e);
    if (!strcmp(k, "taper_ratio")) return ini_real(r, &w->taper_ratio);
    if (!strcmp(k, "taper_start_r")) return ini_real(r, &w->taper_start_r);
    return ini_fail(r, "unknown key in [blade]");
}

static int key_atmosphere(ini_reader *r, rotor_file *o, raw *w)
{
    const char *k = r->key;
    if (!strcmp(k, "altitude_m")) return ini_real(r, &o->altitude_m);
    if (!strcmp(k, "temperature_offset_k")) return ini_real(r, &o->temperature_offset_k);
    if (!strcmp(k, "density_kg_m3")) return ini_real(r, &w->rho);
    if (!strcmp(k, "viscosity_pa_s")) return ini_real(r, &w->mu);
    if (!strcmp(k, "speed_of_sound_m_s")) return ini_real(r, &w->a);
    return ini_fail(r, "unknown key in [atmosphere]");
}

static int key_hub(ini_reader *r, rotor_file *o, raw *w)
{
    const char *k = r->key;
    int e;
    double v;
    if (!strcmp(k, "type")) {
        if (ini_enum(r, HUBS, 4, &e)) return -1;
        o->hub.kind = e == 3 ? QP_HUB_ARTICULATED : (qp_hub_kind)e;
        o->hub.no_lag = e == 3;
        return 0;
    }
    if (!strcmp(k, "mass_distribution")) return ini_enum(r, MASSES, 2, &o->mass_linear);
    if (!strcmp(k, "flap_hinge_offset_m")) return ini_real(r, &w->hub_flap);
    if (!strcmp(k, "lag_hinge_offset_m")) return ini_real(r, &w->hub_lag);
    if (!strcmp(k, "undersling_m")) return ini_real(r, &w->hub_us);
    if (!strcmp(k, "blade_mass_kg")) return ini_real(r, &o->blade_mass_kg);
    if (!strcmp(k, "flap_inertia_kg_m2")) return ini_real(r, &o->flap_inertia_kg_m2);
    qp_real *dst = !strcmp(k, "flap_spring_nm_rad")   ? &o->hub.flap_spring_nm_rad
                   : !strcmp(k, "lag_damper_nms_rad") ? &o->hub.lag_damper_nms_rad
                   : !strcmp(k, "precone_deg")        ? &o->hub.precone_rad
                                                      : NULL;
    if (!dst) return ini_fail(r, "unknown key in [hub]");
    if (ini_real(r, &v)) return -1;
    *dst = (qp_real)(dst == &o->hub.precone_rad ? v * PI / 180.0 : v);
    return 0;
}

static int key_forward(ini_reader *r, rotor_file *o)
{
    long n;
    if (!strcmp(r->key, "inflow")) {
        int m = forward_inflow_parse(r->value);
        if (m < 0) return ini_fail(r, "'%s': unknown inflow model (see qoptr forward --help)", r->value);
        o->inflow = (qp_inflow_model)m;
        return 0;
    }
    if (!strcmp(r->key, "azimuth_steps")) {
        if (num_parse_int(r->value, 12, QP_MAX_AZIMUTH, &n) || n % 4)
            return ini_fail(r, "'%s': must be a multiple of 4 in 12..%d", r->value, QP_MAX_AZIMUTH);
        o->n_azimuth = (int)n;
        return 0;
    }
    return ini_fail(r, "unknown key in [forward]");
}

static int key_hover(ini_reader *r, rotor_file *o)
{
    const char *k = r->key;
    int e;
    if (!strcmp(k, "tip_loss")) return ini_bool(r, &o->op.tip_loss);
    if (!strcmp(k, "root_loss")) return ini_bool(r, &o->op.root_loss);
    if (!strcmp(k, "compressibility")) {
        if (ini_enum(r, COMPRESS, 3, &e)) return -1;
        o->op.aero.compressibility = (qp_compressibility)e;
        return 0;
    }
    if (!strcmp(k, "climb_speed_m_s")) {
        double v;
        if (ini_real(r, &v)) return -1;
        o->op.climb_speed_m_s = (qp_real)v;
        return 0;
    }
    /* hover physics options (docs/validation-fidelity.md), on when absent; qp_rotor_init checks them */
    if (!strcmp(k, "swirl")) return ini_bool(r, &o->def.physics.swirl);
    if (!strcmp(k, "tip_loss_far_wake")) return ini_bool(r, &o->def.physics.tip_loss_far_wake);
    if (!strcmp(k, "tip_correction_shen")) return ini_bool(r, &o->def.physics.tip_correction_shen);
    if (!strcmp(k, "profile_drag_factor") || !strcmp(k, "induced_factor")) {
        double v;
        if (ini_real(r, &v)) return -1;
        *(k[0] == 'p' ? &o->def.physics.profile_drag_factor : &o->def.physics.induced_factor) = (qp_real)v;
        return 0;
    }
    return ini_fail(r, "unknown key in [hover]");
}

static int read_keys(ini_reader *r, rotor_file *o, raw *w)
{
    for (;;) {
        ini_event ev = ini_next(r);
        if (ev == INI_END) return 0;
        if (ev == INI_ERROR) return -1;
        const char *s = r->section;
        if (ev == INI_SECTION) {
            o->has_hub |= !strcmp(s, "hub");
            continue;
        }
        int rc = !strcmp(s, "rotor")        ? key_rotor(r, o, w)
                 : !strcmp(s, "blade")      ? key_blade(r, o, w)
                 : !strcmp(s, "atmosphere") ? key_atmosphere(r, o, w)
                 : !strcmp(s, "hub")        ? key_hub(r, o, w)
                 : !strcmp(s, "forward")    ? key_forward(r, o)
                                            : key_hover(r, o);
        if (rc) return -1;
    }
}

/* Blades, radius, rotor speed and airfoil segments. */
static int build_rotor(ini_reader *r, rotor_file *o, const raw *w)
{
    if (!given(r, "rotor", "blades")) return ini_fail_key(r, "rotor", "blades", "missing");
    o->def.n_blades = (uint8_t)w->blades;
    bool hr = given(r, "rotor", "radius_m"), hd = given(r, "rotor", "diameter_m");
    if (hr && hd) return ini_fail_key(r, "rotor", "diameter_m", "give radius_m or diameter_m, not both");
    if (!hr && !hd) return ini_fail_key(r, "rotor", "radius_m", "missing (or diameter_m)");
    double R = hr ? w->radius : 0.5 * w->diameter;
    if (!(R > 0)) return ini_fail_key(r, "rotor", hr ? "radius_m" : "diameter_m", "must be positive");
    o->def.radius_m = (qp_real)R;
    if (!given(r, "rotor", "rotor_speed_rpm")) return ini_fail_key(r, "rotor", "rotor_speed_rpm", "missing");
    if (!(w->rpm > 0)) return ini_fail_key(r, "rotor", "rotor_speed_rpm", "must be positive");
    o->op.rotor_speed_rpm = (qp_real)w->rpm;
    const char *af = given(r, "blade", "airfoils") ? "airfoils" : "airfoil";
    if (w->n_airfoils == 0) return ini_fail_key(r, "blade", "airfoil", "missing");
    o->def.n_segments = (uint8_t)w->n_airfoils;
    if (w->n_airfoils == 1 && w->n_seg_end == 0) o->def.segment_end_r[0] = 1;
    else {
        if (w->n_seg_end != w->n_airfoils)
            return ini_fail_key(r, "blade", given(r, "blade", "airfoil_end_r") ? "airfoil_end_r" : af,
                                "needs one end radius per airfoil (airfoil_end_r)");
        for (int i = 0; i < w->n_seg_end; i++) o->def.segment_end_r[i] = (qp_real)w->seg_end[i];
    }
    return 0;
}

static void fill_shape(qp_shape *s, const double *v, const double *rr, int n)
{
    s->n = (uint8_t)n;
    for (int i = 0; i < n; i++) {
        s->v[i] = (qp_real)v[i];
        s->r[i] = n > 1 ? (qp_real)rr[i] : 0;
    }
}

/* A tapered constant chord; with solidity_equivalent the root chord is scaled so that the
 * blade keeps the requested sigma_e. */
static int build_taper(ini_reader *r, qp_shape *cs, const raw *w, double r0)
{
    if (cs->n != 1) return ini_fail_key(r, "blade", "taper_ratio", "taper applies to a constant chord only");
    if (!(w->taper_ratio >= 1 && w->taper_ratio <= 10)) return ini_fail_key(r, "blade", "taper_ratio", "must be in [1, 10]");
    if (!(w->taper_start_r > r0 && w->taper_start_r < 1)) return ini_fail_key(r, "blade", "taper_start_r", "must be inside the blade");
    double c = cs->v[0];
    cs->n = 2;
    cs->kind = QP_SHAPE_LINEAR;
    cs->r[0] = (qp_real)w->taper_start_r;
    cs->r[1] = 1;
    cs->v[0] = (qp_real)c;
    cs->v[1] = (qp_real)(c / w->taper_ratio);
    if (given(r, "blade", "solidity_equivalent")) {
        double num = 0, den = 0;
        for (int k = 0; k <= 2000; k++) {
            double rr = r0 + (1 - r0) * k / 2000.0, wt = (k == 0 || k == 2000) ? 0.5 : 1.0;
            double f = rr <= w->taper_start_r ? 1.0 : 1.0 - (1.0 - 1.0 / w->taper_ratio) * (rr - w->taper_start_r) / (1 - w->taper_start_r);
            num += wt * f * rr * rr;
            den += wt * rr * rr;
        }
        cs->v[0] = (qp_real)(c * den / num);
        cs->v[1] = (qp_real)(c * den / num / w->taper_ratio);
    }
    return 0;
}

static int build_chord(ini_reader *r, rotor_file *o, const raw *w)
{
    qp_shape *cs = &o->def.chord_m;
    double R = o->def.radius_m, r0 = o->def.root_cutout_m / R;
    bool se = given(r, "blade", "solidity_equivalent");
    if (se && w->n_chord) return ini_fail_key(r, "blade", "solidity_equivalent", "give chord_m or solidity_equivalent, not both");
    if (se) {
        if (!(w->sigma_e > 0 && w->sigma_e < 1)) return ini_fail_key(r, "blade", "solidity_equivalent", "must be in (0, 1)");
        /* sigma_e = 3 int_{r0}^{1} sigma r^2 dr for a rectangular blade (before any taper) */
        double sig = w->sigma_e / (1.0 - r0 * r0 * r0), c = sig * PI * R / o->def.n_blades;
        fill_shape(cs, &c, NULL, 1);
    } else if (w->n_chord == 0) return ini_fail_key(r, "blade", "chord_m", "missing (or solidity_equivalent)");
    else if (w->n_chord > 1 || w->n_chord_r) {
        if (w->n_chord_r != w->n_chord) return ini_fail_key(r, "blade", "chord_m", "needs chord_r with as many values");
        fill_shape(cs, w->chord, w->chord_r, w->n_chord);
    } else fill_shape(cs, w->chord, NULL, 1);
    bool tp = given(r, "blade", "taper_ratio");
    if (!tp && given(r, "blade", "taper_start_r")) return ini_fail_key(r, "blade", "taper_start_r", "needs taper_ratio");
    return tp ? build_taper(r, cs, w, r0) : 0;
}

static int build_twist(ini_reader *r, rotor_file *o, const raw *w)
{
    qp_shape *ts = &o->def.twist_deg;
    double zero = 0;
    if (w->n_twist == 0) {
        if (w->n_twist_r) return ini_fail_key(r, "blade", "twist_r", "needs twist_deg");
        fill_shape(ts, &zero, NULL, 1);
    } else if (w->n_twist > 1 || w->n_twist_r) {
        if (w->n_twist_r != w->n_twist) return ini_fail_key(r, "blade", "twist_deg", "needs twist_r with as many values");
        fill_shape(ts, w->twist, w->twist_r, w->n_twist);
    } else fill_shape(ts, w->twist, NULL, 1);
    return 0;
}

/* Mass per length m0 + m1 r on [r_m, 1] from the blade mass and, for a linear distribution,
 * the flap inertia: M = R (m0 l1 + m1 l2), I = R^3 (m0 j1 + m1 j2). */
static int build_hub_mass(ini_reader *r, rotor_file *o, double R)
{
    double a = o->hub.kind == QP_HUB_ARTICULATED ? (double)o->hub.flap_hinge_r : 0.0, e = a;
    double l1 = 1 - a, l2 = (1 - a * a) / 2, M = o->blade_mass_kg, I = o->flap_inertia_kg_m2;
    if (!o->mass_linear) {
        if (given(r, "hub", "flap_inertia_kg_m2")) return ini_fail_key(r, "hub", "flap_inertia_kg_m2", "only with mass_distribution = linear");
        o->hub.mass_m0_kg_m = (qp_real)(M / (R * l1));
        o->hub.mass_m1_kg_m = 0;
        return 0;
    }
    if (!(I > 0)) return ini_fail_key(r, "hub", "flap_inertia_kg_m2", "must be positive (needed with mass_distribution = linear)");
    double j1 = 0, j2 = 0;
    for (int k = 0; k <= 2000; k++) {
        double rr = a + (1 - a) * k / 2000.0, wt = (k == 0 || k == 2000) ? 0.5 : 1.0;
        j1 += wt * (rr - e) * (rr - e);
        j2 += wt * rr * (rr - e) * (rr - e);
    }
    j1 *= (1 - a) / 2000.0;
    j2 *= (1 - a) / 2000.0;
    double A = R * l1, B = R * l2, C = R * R * R * j1, D = R * R * R * j2, det = A * D - B * C;
    double m0 = (M * D - B * I) / det, m1 = (A * I - C * M) / det;
    if (!(m0 + m1 * a > 0 && m0 + m1 > 0) || !isfinite(m0) || !isfinite(m1) || fabs(m0) > FLT_MAX || fabs(m1) > FLT_MAX)
        return ini_fail_key(r, "hub", "flap_inertia_kg_m2", "no positive linear mass distribution has this inertia and mass");
    o->hub.mass_m0_kg_m = (qp_real)m0;
    o->hub.mass_m1_kg_m = (qp_real)m1;
    return 0;
}

/* Hinge offsets and undersling as fractions of R. */
static int build_hub(ini_reader *r, rotor_file *o, const raw *w)
{
    if (!o->has_hub) return 0;
    /* fractions of the radius as stored (qp_real), so that a written file reads back to the same hub */
    double R = o->def.radius_m;
    o->hub.flap_hinge_r = (qp_real)(w->hub_flap / R);
    o->hub.lag_hinge_r = (qp_real)(w->hub_lag / R);
    o->hub.undersling_r = (qp_real)(w->hub_us / R);
    if (!given(r, "hub", "blade_mass_kg")) return ini_fail_key(r, "hub", "blade_mass_kg", "missing");
    if (!(o->blade_mass_kg > 0)) return ini_fail_key(r, "hub", "blade_mass_kg", "must be positive");
    return build_hub_mass(r, o, R);
}

static const char *const ISA_KEYS[] = {"altitude_m", "temperature_offset_k"};
static const char *const AIR_KEYS[] = {"density_kg_m3", "viscosity_pa_s", "speed_of_sound_m_s"};

static int build_atmosphere(ini_reader *r, rotor_file *o, const raw *w)
{
    qp_diag d = {0};
    qp_status st;
    int n_isa = given(r, "atmosphere", ISA_KEYS[0]) + given(r, "atmosphere", ISA_KEYS[1]), n_air = 0;
    for (int i = 0; i < 3; i++) n_air += given(r, "atmosphere", AIR_KEYS[i]);
    if (n_air) {
        if (n_isa) return ini_fail_key(r, "atmosphere", AIR_KEYS[0], "give ISA (altitude_m, temperature_offset_k) or air properties, not both");
        for (int i = 0; i < 3; i++)
            if (!given(r, "atmosphere", AIR_KEYS[i])) return ini_fail_key(r, "atmosphere", AIR_KEYS[i], "missing (the air properties go together)");
        st = qp_atmosphere_custom((qp_real)w->rho, (qp_real)w->mu, (qp_real)w->a, &o->op.air, &d);
    } else {
        o->isa = true;
        st = qp_atmosphere_isa((qp_real)o->altitude_m, (qp_real)o->temperature_offset_k, &o->op.air, &d);
    }
    if (QP_IS_ERROR(st)) return ini_fail_key(r, "atmosphere", d.field ? d.field : n_air ? AIR_KEYS[0] : ISA_KEYS[0], "out of range");
    return 0;
}

/* The file key behind a field that qp_rotor_init or qp_hub_init rejected. */
static const char *key_of_field(const ini_reader *r, const char *field, const char **section)
{
    static const struct {
        const char *field, *section, *key;
    } map[] = {{"n_blades", "rotor", "blades"},          {"radius_m", "rotor", "radius_m"},
               {"root_cutout_m", "rotor", "root_cutout_m"}, {"n_stations", "rotor", "stations"},
               {"chord_m.r", "blade", "chord_r"},        {"chord_m", "blade", "chord_m"},
               {"twist_deg.r", "blade", "twist_r"},      {"twist_deg", "blade", "twist_deg"},
               {"n_segments", "blade", "airfoil"},       {"airfoil", "blade", "airfoil"},
               {"segment_end_r", "blade", "airfoil_end_r"}, {"hub.kind", "hub", "type"},
               {"hub.flap_hinge_r", "hub", "flap_hinge_offset_m"}, {"hub.lag_hinge_r", "hub", "lag_hinge_offset_m"},
               {"hub.mass", "hub", "blade_mass_kg"},     {"hub.flap_spring_nm_rad", "hub", "flap_spring_nm_rad"},
               {"hub.lag_damper_nms_rad", "hub", "lag_damper_nms_rad"}, {"hub.precone_rad", "hub", "precone_deg"},
               {"hub.undersling_r", "hub", "undersling_m"}};
    for (size_t i = 0; i < sizeof map / sizeof map[0]; i++)
        if (field && !strncmp(field, map[i].field, strlen(map[i].field))) {
            *section = map[i].section;
            const char *k = map[i].key;
            if (!strcmp(k, "radius_m") && !given(r, "rotor", k)) return "diameter_m";
            if (!strcmp(k, "chord_m") && given(r, "blade", "solidity_equivalent")) return "solidity_equivalent";
            if (!strcmp(k, "chord_m") && given(r, "blade", "taper_ratio") && !given(r, "blade", "chord_m")) return "taper_ratio";
            if (!strcmp(k, "airfoil") && given(r, "blade", "airfoils")) return "airfoils";
            return k;
        }
    *section = "rotor";
    return field ? field : "?";
}

/* Run the definition through the core's own checks, so that what loads also initialises, and
 * report a rejection by the key the user wrote. */
static int check_with_core(ini_reader *r, const rotor_file *o)
{
    static qp_rotor rot;
    static qp_hub hub;
    qp_diag d = {0};
    const char *sec;
    qp_status st = qp_rotor_init(&o->def, &rot, &d);
    if (QP_IS_ERROR(st)) {
        const char *k = key_of_field(r, d.field, &sec);
        return ini_fail_key(r, sec, k, "rejected by the rotor model (%s)", qp_status_str(st));
    }
    if (!o->has_hub) return 0;
    d.field = NULL;
    st = qp_hub_init(&o->hub, &rot, &hub, &d);
    if (QP_IS_ERROR(st)) {
        const char *k = key_of_field(r, d.field, &sec);
        return ini_fail_key(r, sec, k, "rejected by the hub model (%s)", qp_status_str(st));
    }
    return 0;
}

static void set_defaults(rotor_file *o, raw *w)
{
    memset(o, 0, sizeof *o);
    memset(w, 0, sizeof *w);
    o->def.n_stations = 40;
    o->def.n_segments = 1;
    o->op.tip_loss = true;
    o->op.root_loss = true;
    o->n_azimuth = 36;
    o->inflow = QP_INFLOW_DREES;
    w->taper_start_r = 0.75;
    /* the validated hover model unless the file says otherwise (docs/validation-fidelity.md) */
    if (qp_hover_physics_set_validated(&o->def.physics) != QP_OK) o->def.physics.swirl = false;
}

int rotor_file_parse_n(const char *text, size_t len, const char *name, rotor_file *rf, char *err, size_t errlen)
{
    static ini_reader r;
    static raw w;
    static rotor_file o;
    set_defaults(&o, &w);
    ini_begin(&r, name, text, len, err, errlen);
    r.sections = SECTIONS;
    if (read_keys(&r, &o, &w) || build_rotor(&r, &o, &w) || build_chord(&r, &o, &w) || build_twist(&r, &o, &w) ||
        build_hub(&r, &o, &w) || build_atmosphere(&r, &o, &w) || check_with_core(&r, &o))
        return -1;
    *rf = o;
    return 0;
}

int rotor_file_parse(const char *text, const char *name, rotor_file *rf, char *err, size_t errlen)
{
    return rotor_file_parse_n(text, strlen(text), name, rf, err, errlen);
}

int rotor_file_load(const char *path, rotor_file *rf, char *err, size_t errlen)
{
    static char buf[INI_FILE_MAX];
    size_t n;
    if (ini_read_file(path, buf, sizeof buf, &n, err, errlen)) return -1;
    return rotor_file_parse_n(buf, n, path, rf, err, errlen);
}

bool cli_load_rotor(const char *opt, const char *path, rotor_file *out)
{
    char err[512] = "";
    return cli_report_load(opt, path, path ? rotor_file_load(path, out, err, sizeof err) : 0, err);
}

/* Digits that make a qp_real (and a double) round-trip exactly through text. */
#ifdef QP_REAL_DOUBLE
#define RT "%.17g"
#else
#define RT "%.9g"
#endif
#define RD "%.17g"

/* A value the parser takes back: finite and within the float range (see num_parse). */
static bool writable(double v)
{
    return isfinite(v) && fabs(v) <= FLT_MAX && (v == 0 || fabs(v) >= FLT_MIN);
}

static bool writable_shape(const qp_shape *s)
{
    if (s->n < 1 || s->n > MAXV) return false;
    for (int i = 0; i < s->n; i++)
        if (!writable(s->v[i]) || !writable(s->r[i])) return false;
    return true;
}

/* Everything the writer prints as a number must read back: else the file would not load. */
static bool writable_def(const rotor_file *rf)
{
    const qp_rotor_def *d = &rf->def;
    const qp_hub_def *h = &rf->hub;
    double R = d->radius_m;
    double v[] = {R, d->root_cutout_m, rf->op.rotor_speed_rpm, rf->op.climb_speed_m_s, rf->altitude_m,
                  d->physics.profile_drag_factor, d->physics.induced_factor,
                  rf->temperature_offset_k, rf->op.air.density_kg_m3, rf->op.air.viscosity_pa_s,
                  rf->op.air.speed_of_sound_m_s, h->flap_hinge_r * R, h->lag_hinge_r * R, rf->blade_mass_kg,
                  rf->flap_inertia_kg_m2, h->flap_spring_nm_rad, h->lag_damper_nms_rad,
                  h->precone_rad * 57.29577951308232, h->undersling_r * R};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
        if (!writable(v[i])) return false;
    if (d->n_segments < 1 || d->n_segments > QP_MAX_AIRFOIL_SEGMENTS) return false;
    for (int i = 0; i < d->n_segments; i++)
        if (!d->airfoil[i] || !writable(d->segment_end_r[i])) return false;
    return writable_shape(&d->chord_m) && writable_shape(&d->twist_deg) && (unsigned)d->chord_m.kind < 3 &&
           (unsigned)d->twist_deg.kind < 3 && (unsigned)rf->op.aero.compressibility < 3 && (unsigned)h->kind < 3 &&
           (unsigned)rf->inflow < QP_INFLOW_COUNT;
}

static void write_list(FILE *f, const char *key, const qp_real *v, int n)
{
    fprintf(f, "%s = ", key);
    for (int i = 0; i < n; i++) fprintf(f, "%s" RT, i ? ", " : "", (double)v[i]);
    fputc('\n', f);
}

/* The name as the parser reads it back: quoted when it holds a comment character or outer
 * blanks (a name with a '"' was read unquoted, so it is written so). */
static void write_name(FILE *f, const char *name)
{
    size_t n = strlen(name);
    bool q = !strchr(name, '"') && (strpbrk(name, "#;") || name[0] == ' ' || name[0] == '\t' ||
                                     name[n - 1] == ' ' || name[n - 1] == '\t');
    fprintf(f, q ? "name = \"%s\"\n" : "name = %s\n", name);
}

static void write_hub(FILE *f, const rotor_file *rf)
{
    const qp_hub_def *h = &rf->hub;
    const char *kinds[3] = {"articulated", "teeter_soft", "teeter_stiff"};
    double R = rf->def.radius_m;
    fprintf(f, "\n[hub]\ntype = %s\nflap_hinge_offset_m = " RD "\nlag_hinge_offset_m = " RD "\nblade_mass_kg = " RD "\n",
            h->kind == QP_HUB_ARTICULATED && h->no_lag ? "articulated_flap" : kinds[h->kind],
            (double)h->flap_hinge_r * R, (double)h->lag_hinge_r * R, rf->blade_mass_kg);
    fprintf(f, "mass_distribution = %s\n", rf->mass_linear ? "linear" : "uniform");
    if (rf->mass_linear) fprintf(f, "flap_inertia_kg_m2 = " RD "\n", rf->flap_inertia_kg_m2);
    fprintf(f, "flap_spring_nm_rad = " RT "\nlag_damper_nms_rad = " RT "\nprecone_deg = " RD "\nundersling_m = " RD "\n",
            (double)h->flap_spring_nm_rad, (double)h->lag_damper_nms_rad, (double)h->precone_rad * 57.29577951308232,
            (double)h->undersling_r * R);
    fprintf(f, "\n[forward]\ninflow = %s\nazimuth_steps = %d\n", forward_inflow_name(rf->inflow), rf->n_azimuth);
}

int rotor_file_write(FILE *f, const rotor_file *rf, const char *comment)
{
    const qp_rotor_def *d = &rf->def;
    if (!writable_def(rf)) return -1;
    if (comment) fprintf(f, "# %s\n", comment);
    fprintf(f, "[rotor]\n");
    if (rf->name[0]) write_name(f, rf->name);
    fprintf(f, "blades = %d\nradius_m = " RT "\nroot_cutout_m = " RT "\nrotor_speed_rpm = " RT "\nstations = %d\n",
            d->n_blades, (double)d->radius_m, (double)d->root_cutout_m, (double)rf->op.rotor_speed_rpm,
            d->n_stations);
    fprintf(f, "tip_clustered = %s\n\n[blade]\nairfoil = ", d->tip_clustered ? "true" : "false");
    for (int i = 0; i < d->n_segments; i++) fprintf(f, "%s%s", i ? ", " : "", d->airfoil[i]->name);
    fputc('\n', f);
    if (d->n_segments > 1) write_list(f, "airfoil_end_r", d->segment_end_r, d->n_segments);
    const qp_shape *s[2] = {&d->chord_m, &d->twist_deg};
    const char *kv[2] = {"chord_m", "twist_deg"}, *kr[2] = {"chord_r", "twist_r"}, *ks[2] = {"chord_shape", "twist_shape"};
    for (int k = 0; k < 2; k++) {
        fprintf(f, "%s = %s\n", ks[k], s[k]->kind == QP_SHAPE_BEZIER ? "bezier" : s[k]->kind == QP_SHAPE_PCHIP ? "pchip" : "linear");
        if (s[k]->n > 1) write_list(f, kr[k], s[k]->r, s[k]->n);
        write_list(f, kv[k], s[k]->v, s[k]->n);
    }
    fprintf(f, "\n[atmosphere]\n");
    if (rf->isa) fprintf(f, "altitude_m = " RD "\ntemperature_offset_k = " RD "\n", rf->altitude_m, rf->temperature_offset_k);
    else
        fprintf(f, "density_kg_m3 = " RT "\nviscosity_pa_s = " RT "\nspeed_of_sound_m_s = " RT "\n",
                (double)rf->op.air.density_kg_m3, (double)rf->op.air.viscosity_pa_s, (double)rf->op.air.speed_of_sound_m_s);
    fprintf(f, "\n[hover]\ntip_loss = %s\nroot_loss = %s\ncompressibility = %s\n", rf->op.tip_loss ? "true" : "false",
            rf->op.root_loss ? "true" : "false", COMPRESS[rf->op.aero.compressibility]);
    if (rf->op.climb_speed_m_s != 0) fprintf(f, "climb_speed_m_s = " RT "\n", (double)rf->op.climb_speed_m_s);
    fprintf(f, "swirl = %s\ntip_loss_far_wake = %s\n", d->physics.swirl ? "true" : "false",
            d->physics.tip_loss_far_wake ? "true" : "false");
    if (d->physics.tip_correction_shen) fprintf(f, "tip_correction_shen = true\n");
    if (d->physics.profile_drag_factor != 0) fprintf(f, "profile_drag_factor = " RT "\n", (double)d->physics.profile_drag_factor);
    if (d->physics.induced_factor != 0) fprintf(f, "induced_factor = " RT "\n", (double)d->physics.induced_factor);
    if (rf->has_hub) write_hub(f, rf);
    return ferror(f) ? -1 : 0;
}
