/* Validation dataset files: header keys, then the measured points (format: tests/validation/README.md). */
#include "validate.h"
#include "cli.h"
#include "ini.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char *trim(char *s)
{
    while (isspace((unsigned char)*s)) s++;
    char *e = s + strlen(s);
    while (e > s && isspace((unsigned char)e[-1])) *--e = 0;
    return s;
}

static int bad(char *err, size_t n, const char *file, int line, const char *msg, const char *key)
{
    snprintf(err, n, "%s:%d: %s%s%s", file, line, msg, key ? " " : "", key ? key : "");
    return -1;
}

/* Comma-separated numbers into v (at most max); returns the count or -1. */
static int parse_list(const char *s, double *v, int max)
{
    char buf[VAL_TEXT];
    snprintf(buf, sizeof buf, "%s", s);
    int n = 0;
    for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
        if (n >= max || !cli_parse_number(trim(tok), &v[n])) return -1;
        n++;
    }
    return n;
}

static bool excluded_note(const char *note)
{
    return strstr(note, "Questionable") || strstr(note, "Extrapolated") || strstr(note, "low confidence");
}

/* One point line: blades,tip_speed_m_s,collective_deg,ct,cp[,note]; collective "-" when not given. */
static int parse_point(char *line, val_point *p, const char *file, int ln, char *err, size_t n)
{
    char *f[6] = {0};
    int k = 0;
    char *s = line;
    while (k < 6) {
        f[k++] = s;
        char *c = strchr(s, ',');
        if (!c) break;
        *c = 0;
        s = c + 1;
    }
    if (k < 5) return bad(err, n, file, ln, "expected blades,tip_speed_m_s,collective_deg,ct,cp[,note]", NULL);
    double b, v[4];
    if (!cli_parse_number(trim(f[0]), &b) || b != floor(b) || b < 1 || b > 8)
        return bad(err, n, file, ln, "bad value of", "blades");
    const char *names[4] = {"tip_speed_m_s", "collective_deg", "ct", "cp"};
    for (int i = 0; i < 4; i++) {
        char *t = trim(f[i + 1]);
        if (i == 1 && !strcmp(t, "-")) {
            v[i] = NAN;
            continue;
        }
        if (!cli_parse_number(t, &v[i])) return bad(err, n, file, ln, "bad value of", names[i]);
    }
    if (v[0] <= 0 || v[0] > 400) return bad(err, n, file, ln, "out of range:", "tip_speed_m_s");
    if (v[2] < -0.01 || v[2] > 0.05) return bad(err, n, file, ln, "out of range:", "ct");
    if (v[3] <= 0 || v[3] > 0.01) return bad(err, n, file, ln, "out of range:", "cp");
    p->blades = (int)b;
    p->tip_speed_m_s = v[0];
    p->collective_deg = v[1];
    p->ct = v[2];
    p->cp = v[3];
    snprintf(p->note, sizeof p->note, "%s", k > 5 ? trim(f[5]) : "");
    p->excluded = excluded_note(p->note);
    p->line = ln;
    return 0;
}

/* The Knight & Hefner CSV of ../shared/validation: blades,theta,CT_KH,CQ_KH,... (twice the usual
 * coefficients), 960 rpm on a 0.762 m radius. */
static int load_kh_csv(const char *path, val_dataset *ds, char *err, size_t n)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, n, "%s: not present", path);
        return 1;
    }
    char line[512];
    int ln = 0;
    double vt = 960.0 * 3.14159265358979323846 / 30.0 * 0.762;
    int len;
    while ((len = text_read_line(f, line, sizeof line)) != TEXT_EOF) {
        ln++;
        if (len < 0) {
            fclose(f);
            return bad(err, n, path, ln, text_line_error(len), NULL);
        }
        if (ln == 1) continue;
        if (!*trim(line)) continue;
        int b;
        double th, ct, cq;
        if (sscanf(line, "%d,%lf,%lf,%lf", &b, &th, &ct, &cq) != 4) {
            fclose(f);
            return bad(err, n, path, ln, "expected blades,theta_deg,CT_KH,CQ_KH,...", NULL);
        }
        if (ds->n_points >= VAL_MAX_POINTS) {
            fclose(f);
            return bad(err, n, path, ln, "too many points", NULL);
        }
        val_point *p = &ds->p[ds->n_points++];
        memset(p, 0, sizeof *p);
        p->blades = b;
        p->tip_speed_m_s = vt;
        p->collective_deg = th;
        p->ct = ct / 2.0;
        p->cp = cq / 2.0;
        p->line = ln;
    }
    fclose(f);
    return 0;
}

static int header_key(val_dataset *ds, const char *key, char *val, const char *file, int ln, char *err, size_t n,
                      char *data_file, size_t dfn)
{
    double x;
    if (!strcmp(key, "name")) snprintf(ds->name, sizeof ds->name, "%s", val);
    else if (!strcmp(key, "title")) snprintf(ds->title, sizeof ds->title, "%s", val);
    else if (!strcmp(key, "source")) snprintf(ds->source, sizeof ds->source, "%s", val);
    else if (!strcmp(key, "transcription")) snprintf(ds->transcription, sizeof ds->transcription, "%s", val);
    else if (!strcmp(key, "data_file")) snprintf(data_file, dfn, "%s", val);
    else if (!strcmp(key, "airfoil")) {
        snprintf(ds->airfoil, sizeof ds->airfoil, "%s", val);
        ds->table = cli_table(val);
        if (!ds->table) return bad(err, n, file, ln, "unknown airfoil in", key);
    } else if (!strcmp(key, "compressibility")) {
        if (!strcmp(val, "none")) ds->compressibility = QP_COMPRESS_NONE;
        else if (!strcmp(val, "pg")) ds->compressibility = QP_COMPRESS_PRANDTL_GLAUERT;
        else if (!strcmp(val, "kaplan")) ds->compressibility = QP_COMPRESS_KAPLAN;
        else return bad(err, n, file, ln, "bad value of", key);
    } else if (!strcmp(key, "collective")) {
        if (!strcmp(val, "measured")) ds->collective = VAL_COLL_MEASURED;
        else if (!strcmp(val, "unreliable")) ds->collective = VAL_COLL_UNRELIABLE;
        else if (!strcmp(val, "none")) ds->collective = VAL_COLL_NONE;
        else return bad(err, n, file, ln, "bad value of", key);
    } else if (!strcmp(key, "chord_r")) {
        int k = parse_list(val, ds->chord_r, QP_MAX_SHAPE_POINTS);
        if (k < 1) return bad(err, n, file, ln, "bad list in", key);
    } else if (!strcmp(key, "chord_m")) {
        int k = parse_list(val, ds->chord_m, QP_MAX_SHAPE_POINTS);
        if (k < 1) return bad(err, n, file, ln, "bad list in", key);
        for (int i = 0; i < k; i++)
            if (!(ds->chord_m[i] > 0)) return bad(err, n, file, ln, "out of range:", key);
        ds->n_chord = k;
    } else {
        if (!cli_parse_number(val, &x)) {
            bool known = !strcmp(key, "radius_m") || !strcmp(key, "root_cutout_r") || !strcmp(key, "twist_deg") ||
                         !strcmp(key, "altitude_m");
            return bad(err, n, file, ln, known ? "bad value of" : "unknown key", key);
        }
        if (!strcmp(key, "radius_m") && x > 0.05 && x <= 20) ds->radius_m = x;
        else if (!strcmp(key, "root_cutout_r") && x >= 0 && x < 0.9) ds->root_cutout_r = x;
        else if (!strcmp(key, "twist_deg") && fabs(x) <= 45) ds->twist_deg = x;
        else if (!strcmp(key, "altitude_m") && x >= -500 && x <= 10000) ds->altitude_m = x;
        else if (!strcmp(key, "radius_m") || !strcmp(key, "root_cutout_r") || !strcmp(key, "twist_deg") ||
                 !strcmp(key, "altitude_m"))
            return bad(err, n, file, ln, "out of range:", key);
        else return bad(err, n, file, ln, "unknown key", key);
    }
    return 0;
}

int val_load(const char *path, val_dataset *ds, char *err, size_t errlen)
{
    memset(ds, 0, sizeof *ds);
    snprintf(ds->path, sizeof ds->path, "%s", path);
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, errlen, "%s: cannot open", path);
        return -1;
    }
    char line[2048], data_file[VAL_TEXT] = "";
    int ln = 0, rc = 0;
    bool points = false;
    int len;
    while (rc == 0 && (len = text_read_line(f, line, sizeof line)) != TEXT_EOF) {
        ln++;
        if (len < 0) {
            rc = bad(err, errlen, path, ln, text_line_error(len), NULL);
            break;
        }
        char *h = strchr(line, '#');
        if (h) *h = 0;
        char *s = trim(line);
        if (!*s) continue;
        if (!strcmp(s, "[points]")) {
            points = true;
            continue;
        }
        if (points) {
            if (ds->n_points >= VAL_MAX_POINTS) rc = bad(err, errlen, path, ln, "too many points", NULL);
            else rc = parse_point(s, &ds->p[ds->n_points++], path, ln, err, errlen);
            continue;
        }
        char *eq = strchr(s, '=');
        if (!eq) {
            rc = bad(err, errlen, path, ln, "expected key = value", NULL);
            break;
        }
        *eq = 0;
        rc = header_key(ds, trim(s), trim(eq + 1), path, ln, err, errlen, data_file, sizeof data_file);
    }
    fclose(f);
    if (rc) return rc;
    const char *missing = !ds->name[0] ? "name" : !ds->source[0] ? "source" : !ds->transcription[0] ? "transcription"
                        : !(ds->radius_m > 0) ? "radius_m" : !ds->n_chord ? "chord_m" : !ds->table ? "airfoil" : NULL;
    if (missing) return bad(err, errlen, path, ln, "missing key", missing);
    if (ds->n_chord > 1) {
        for (int i = 0; i < ds->n_chord; i++)
            if (ds->chord_r[i] < 0 || ds->chord_r[i] > 1 || (i && ds->chord_r[i] <= ds->chord_r[i - 1]))
                return bad(err, errlen, path, ln, "chord_r must ascend within [0, 1] beside", "chord_m");
    }
    if (data_file[0]) {
        if (ds->n_points) return bad(err, errlen, path, ln, "both data_file and [points] given", NULL);
        rc = load_kh_csv(data_file, ds, err, errlen);
        if (rc) return rc;
    }
    if (!ds->n_points) return bad(err, errlen, path, ln, "no points", NULL);
    if (ds->collective == VAL_COLL_MEASURED)
        for (int i = 0; i < ds->n_points; i++)
            if (!isfinite(ds->p[i].collective_deg))
                return bad(err, errlen, path, ds->p[i].line, "collective = measured but no value for",
                           "collective_deg");
    /* the geometry must be a rotor the core accepts, at every blade count the points use */
    static qp_rotor rot;
    for (int i = 0; i < ds->n_points; i++) {
        const char *field;
        if (val_rotor_field(ds, ds->p[i].blades, NULL, &rot, &field)) {
            char msg[160];
            snprintf(msg, sizeof msg, "the core rejects this rotor with %d blades (radius_m, chord_m, root_cutout_r; "
                     "qp_rotor_init names", ds->p[i].blades);
            snprintf(err, errlen, "%s:%d: %s %s)", path, ds->p[i].line, msg, field);
            return -1;
        }
    }
    return 0;
}
