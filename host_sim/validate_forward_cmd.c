/* qoptr validate --forward: the forward-flight trim datasets (the *.fwdset files of tests/validation). */
#include "validate_forward.h"

#include <dirent.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_FWD 8

static int cmp_str(const void *a, const void *b)
{
    return strcmp((const char *)a, (const char *)b);
}

/* The .fwdset files of dir, sorted; returns the count. */
static int list_fwd(const char *dir, char names[][VAL_TEXT], int max)
{
    DIR *d = opendir(dir);
    if (!d) return 0;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) && n < max) {
        size_t l = strlen(e->d_name);
        if (l > 7 && !strcmp(e->d_name + l - 7, ".fwdset")) snprintf(names[n++], VAL_TEXT, "%s/%s", dir, e->d_name);
    }
    closedir(d);
    qsort(names, (size_t)n, VAL_TEXT, cmp_str);
    return n;
}

static void print_text(const valf_dataset *ds, const valf_result *r, const valf_summary *s, bool md)
{
    printf("%s%s: %s\n  source: %s\n  rotor: %s\n", md ? "### " : "", ds->name, ds->title, ds->source, ds->rotor_file);
    if (md) {
        printf("\n| mu | CT | shaft (deg) | collective meas / pred (deg) | cyclic 1c meas / pred | cyclic 1s meas / pred | status |\n");
        printf("|---:|---:|---:|---|---|---|---:|\n");
    }
    for (int i = 0; i < ds->n_points; i++) {
        const valf_point *p = &ds->p[i];
        const char *fmt = md ? "| %.3f | %.4f | %+.2f | %.2f / %.2f | %+.2f / %+.2f | %+.2f / %+.2f | %d |\n"
                             : "  mu %.3f CT %.4f shaft %+.2f: collective %.2f / %.2f, 1c %+.2f / %+.2f, 1s %+.2f / %+.2f deg (status %d)\n";
        printf(fmt, r[i].mu, p->ct, p->shaft_deg, p->collective_deg, r[i].collective_deg, p->cyclic_1c_deg,
               r[i].cyclic_1c_deg, p->cyclic_1s_deg, r[i].cyclic_1s_deg, (int)r[i].status);
    }
    printf("%s  RMS (predicted - measured) over %d of %d points: collective %.2f deg (bias %+.2f), cyclic 1c %.2f deg, "
           "cyclic 1s %.2f deg\n", md ? "\n" : "", s->trimmed, s->points, s->collective_rms_deg, s->bias_collective_deg,
           s->cyclic_1c_rms_deg, s->cyclic_1s_rms_deg);
}

static void json_num(const char *key, double v, bool comma)
{
    if (isfinite(v)) printf("\"%s\": %.4f%s", key, v, comma ? ", " : "");
    else printf("\"%s\": null%s", key, comma ? ", " : "");
}

static void print_json(const valf_dataset *ds, const valf_result *r, const valf_summary *s, bool first)
{
    printf("%s    {\"name\": \"%s\", \"points\": %d, \"trimmed\": %d, ", first ? "" : ",\n", ds->name, s->points, s->trimmed);
    json_num("collective_rms_deg", s->collective_rms_deg, true);
    json_num("cyclic_1c_rms_deg", s->cyclic_1c_rms_deg, true);
    json_num("cyclic_1s_rms_deg", s->cyclic_1s_rms_deg, true);
    json_num("collective_bias_deg", s->bias_collective_deg, true);
    printf("\"rows\": [");
    for (int i = 0; i < ds->n_points; i++) {
        const valf_point *p = &ds->p[i];
        printf("%s{", i ? ", " : "");
        json_num("mu", r[i].mu, true);
        json_num("ct", p->ct, true);
        json_num("shaft_deg", p->shaft_deg, true);
        json_num("collective_meas_deg", p->collective_deg, true);
        json_num("collective_pred_deg", r[i].collective_deg, true);
        json_num("cyclic_1c_meas_deg", p->cyclic_1c_deg, true);
        json_num("cyclic_1c_pred_deg", r[i].cyclic_1c_deg, true);
        json_num("cyclic_1s_meas_deg", p->cyclic_1s_deg, true);
        json_num("cyclic_1s_pred_deg", r[i].cyclic_1s_deg, true);
        printf("\"status\": %d}", (int)r[i].status);
    }
    printf("]}");
}

int valf_cmd(const char *dir, const char *dataset, const qp_hover_physics *physics, bool json, bool md)
{
    static char names[MAX_FWD][VAL_TEXT];
    int n = list_fwd(dir, names, MAX_FWD);
    static valf_dataset ds;
    static valf_result res[VALF_MAX_POINTS];
    char err[VAL_TEXT * 2];
    int shown = 0;
    if (json) printf("{\"forward_datasets\": [\n");
    for (int i = 0; i < n; i++) {
        if (valf_load(names[i], &ds, err, sizeof err)) {
            fprintf(stderr, "qoptr validate: %s\n", err);
            return 1;
        }
        if (dataset && strcmp(dataset, ds.name)) continue;
        valf_summary s;
        if (valf_run(&ds, physics, res, &s, err, sizeof err)) {
            fprintf(stderr, "qoptr validate: %s\n", err);
            return 1;
        }
        if (json) print_json(&ds, res, &s, shown == 0);
        else print_text(&ds, res, &s, md);
        shown++;
    }
    if (json) printf("\n]}\n");
    if (!shown) {
        fprintf(stderr, "qoptr validate --forward: no forward-flight dataset%s%s in %s\n", dataset ? " named " : "",
                dataset ? dataset : "", dir);
        return 1;
    }
    return 0;
}
