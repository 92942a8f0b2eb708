/* Calibration fit (damped Gauss-Newton, forward-difference Jacobian) and the test-stand CSV. */
#include "calibrate.h"
#include "ini.h"
#include "cli.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static double ssr(const double *r, int n)
{
    double s = 0;
    for (int i = 0; i < n; i++) s += r[i] * r[i];
    return s;
}

/* Solve the (n_par x n_par) system a x = b; returns -1 when singular. */
static int solve_small(int np, const double a[2][2], const double *b, double *x)
{
    if (np == 1) {
        if (!(fabs(a[0][0]) > 0)) return -1;
        x[0] = b[0] / a[0][0];
        return 0;
    }
    double det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    if (!(fabs(det) > 1e-12 * fabs(a[0][0] * a[1][1]))) return -1;
    x[0] = (b[0] * a[1][1] - b[1] * a[0][1]) / det;
    x[1] = (a[0][0] * b[1] - a[1][0] * b[0]) / det;
    return 0;
}

/* J^T J and J^T r at p (forward differences of relative step 1e-3). */
static int normal_eq(cal_fit *f, int n, cal_residual_fn fn, void *ctx, const double *r, double jtj[2][2],
                     double *jtr, char *err, size_t errlen)
{
    static double jc[2][CAL_MAX_POINTS];
    static double rp[CAL_MAX_POINTS];
    for (int k = 0; k < f->n_par; k++) {
        double q[2] = {f->p[0], f->p[1]}, h = 1e-3 * fmax(fabs(f->p[k]), 0.1);
        if (q[k] + h > f->hi[k]) h = -h;
        q[k] += h;
        if (fn(ctx, q, rp, err, errlen)) return -1;
        for (int i = 0; i < n; i++) jc[k][i] = (rp[i] - r[i]) / h;
    }
    for (int a = 0; a < f->n_par; a++) {
        jtr[a] = 0;
        for (int i = 0; i < n; i++) jtr[a] += jc[a][i] * r[i];
        for (int b = 0; b < f->n_par; b++) {
            jtj[a][b] = 0;
            for (int i = 0; i < n; i++) jtj[a][b] += jc[a][i] * jc[b][i];
        }
    }
    return 0;
}

int cal_solve(cal_fit *f, int n, cal_residual_fn fn, void *ctx, char *err, size_t errlen)
{
    if (f->n_par < 1 || f->n_par > 2) {
        snprintf(err, errlen, "one or two parameters can be fitted");
        return -1;
    }
    if (n < f->n_par + 1 || n > CAL_MAX_POINTS) {
        snprintf(err, errlen, "%d points cannot fit %d parameter(s): at least %d needed", n, f->n_par, f->n_par + 1);
        return -1;
    }
    static double r[CAL_MAX_POINTS], rt[CAL_MAX_POINTS];
    if (fn(ctx, f->p, r, err, errlen)) return -1;
    double s = ssr(r, n), lam = 1e-3, jtj[2][2], jtr[2];
    f->rms_before = sqrt(s / n);
    int it;
    for (it = 0; it < 40; it++) {
        if (normal_eq(f, n, fn, ctx, r, jtj, jtr, err, errlen)) return -1;
        if (f->n_par == 2) {
            double c = jtj[0][1] / sqrt(jtj[0][0] * jtj[1][1]);
            if (!(fabs(c) < 0.9995)) {
                snprintf(err, errlen, "the data do not separate %s from %s (correlation %.4f): measure over a wider "
                                      "thrust range, or fit one of them",
                         f->names[0], f->names[1], c);
                return -1;
            }
        }
        double a[2][2] = {{jtj[0][0] * (1 + lam), jtj[0][1]}, {jtj[1][0], jtj[1][1] * (1 + lam)}}, b[2] = {-jtr[0], -jtr[1]},
               d[2] = {0, 0};
        if (solve_small(f->n_par, a, b, d)) {
            snprintf(err, errlen, "the data do not determine %s", f->names[0]);
            return -1;
        }
        double q[2] = {f->p[0], f->p[1]};
        for (int k = 0; k < f->n_par; k++) {
            q[k] = f->p[k] + d[k];
            if (q[k] < f->lo[k] || q[k] > f->hi[k]) q[k] = q[k] < f->lo[k] ? f->lo[k] : f->hi[k];
        }
        if (fn(ctx, q, rt, err, errlen)) return -1;
        double st = ssr(rt, n);
        if (st <= s) {
            bool small = true;
            for (int k = 0; k < f->n_par; k++) small = small && fabs(q[k] - f->p[k]) < 1e-6 * fmax(fabs(f->p[k]), 1);
            f->p[0] = q[0];
            f->p[1] = q[1];
            memcpy(r, rt, sizeof r[0] * (size_t)n);
            double ds = s - st;
            s = st;
            lam = fmax(lam / 3, 1e-9);
            if (small || ds < 1e-12 * (s + 1e-30)) break;
        } else {
            lam *= 4;
            if (lam > 1e6) break; /* no step lowers the residual: at the minimum (or a bound) */
        }
    }
    f->iterations = it + 1;
    for (int k = 0; k < f->n_par; k++)
        if (f->p[k] <= f->lo[k] || f->p[k] >= f->hi[k]) {
            snprintf(err, errlen, "cannot fit: %s is driven to the end of its physical range %.3g..%.3g (the data "
                                  "are not explained by this model)",
                     f->names[k], f->lo[k], f->hi[k]);
            return -1;
        }
    f->rms_after = sqrt(s / n);
    /* uncertainty: s^2 (J^T J)^-1 with s^2 the residual variance */
    if (normal_eq(f, n, fn, ctx, r, jtj, jtr, err, errlen)) return -1;
    double var = n > f->n_par ? s / (n - f->n_par) : 0;
    if (f->n_par == 1) {
        f->sigma[0] = sqrt(var / jtj[0][0]);
    } else {
        double det = jtj[0][0] * jtj[1][1] - jtj[0][1] * jtj[1][0];
        f->sigma[0] = sqrt(var * jtj[1][1] / det);
        f->sigma[1] = sqrt(var * jtj[0][0] / det);
    }
    return 0;
}

int cal_data_load(const char *path, double efficiency, cal_data *d, char *err, size_t errlen)
{
    memset(d, 0, sizeof *d);
    FILE *fp = fopen(path, "r");
    if (!fp) {
        snprintf(err, errlen, "%s: cannot open", path);
        return -1;
    }
    char line[512];
    int ln = 0, kind = -1; /* 0 torque, 1 shaft power, 2 electrical power */
    int rc = 0;
    int len;
    while ((len = text_read_line(fp, line, sizeof line)) != TEXT_EOF) {
        ln++;
        if (len < 0) {
            snprintf(err, errlen, "%s:%d: %s", path, ln, text_line_error(len));
            rc = -1;
            break;
        }
        if (line[0] == '#' || line[0] == '\0') continue;
        if (kind < 0) {
            if (!strcmp(line, "rpm,thrust_n,torque_nm")) kind = 0;
            else if (!strcmp(line, "rpm,thrust_n,power_w")) kind = 1;
            else if (!strcmp(line, "rpm,thrust_n,electrical_power_w")) kind = 2;
            else {
                snprintf(err, errlen, "%s:%d: expected the header rpm,thrust_n,torque_nm (or power_w, "
                                      "electrical_power_w)", path, ln);
                rc = -1;
                break;
            }
            if (kind == 2 && !(efficiency > 0 && efficiency <= 1)) {
                snprintf(err, errlen, "%s:%d: electrical_power_w needs --efficiency in (0, 1]", path, ln);
                rc = -1;
                break;
            }
            continue;
        }
        double v[3];
        char *s = line;
        const char *names[3] = {"rpm", "thrust_n", kind == 0 ? "torque_nm" : kind == 1 ? "power_w" : "electrical_power_w"};
        for (int k = 0; k < 3 && rc == 0; k++) {
            char *c = strchr(s, ',');
            if (c) *c = 0;
            if ((k < 2 && !c) || (k == 2 && c) || !cli_parse_number(s, &v[k]) || !(v[k] > 0)) {
                snprintf(err, errlen, "%s:%d: %s: expected a positive number", path, ln, names[k]);
                rc = -1;
            }
            s = c ? c + 1 : s;
        }
        if (rc) break;
        if (d->n >= CAL_MAX_POINTS) {
            snprintf(err, errlen, "%s:%d: more than %d points", path, ln, CAL_MAX_POINTS);
            rc = -1;
            break;
        }
        double omega = v[0] * 3.14159265358979323846 / 30.0;
        d->rpm[d->n] = v[0];
        d->thrust_n[d->n] = v[1];
        d->torque_nm[d->n] = kind == 0 ? v[2] : kind == 1 ? v[2] / omega : efficiency * v[2] / omega;
        d->line[d->n] = ln;
        d->n++;
    }
    fclose(fp);
    if (rc == 0 && kind < 0) {
        snprintf(err, errlen, "%s: no header", path);
        rc = -1;
    }
    if (rc == 0 && d->n == 0) {
        snprintf(err, errlen, "%s: no data rows after the header", path);
        rc = -1;
    }
    return rc;
}

typedef struct {
    rotor_file *rf;
    const cal_data *d;
    const cal_fit *f;
} rotor_ctx;

static void set_params(qp_hover_physics *ph, const cal_fit *f, const double *p)
{
    for (int k = 0; k < f->n_par; k++) {
        if (!strcmp(f->names[k], "profile_drag_factor")) ph->profile_drag_factor = (qp_real)p[k];
        else ph->induced_factor = (qp_real)p[k];
    }
}

static int rotor_residual(void *ctx, const double *p, double *r, char *err, size_t errlen)
{
    rotor_ctx *c = (rotor_ctx *)ctx;
    qp_rotor_def def = c->rf->def;
    set_params(&def.physics, c->f, p);
    qp_rotor rot;
    qp_diag dg;
    if (qp_rotor_init(&def, &rot, &dg) != QP_OK) {
        snprintf(err, errlen, "rotor: invalid %s", dg.field ? dg.field : "definition");
        return -1;
    }
    qp_hover_ws ws;
    if (qp_hover_ws_reset(&ws) != QP_OK) return -1;
    for (int i = 0; i < c->d->n; i++) {
        qp_hover_op op = c->rf->op;
        op.rotor_speed_rpm = (qp_real)c->d->rpm[i];
        qp_hover_result res;
        qp_status s = qp_hover_trim(&rot, &op, (qp_real)c->d->thrust_n[i], &ws, &res, NULL, &dg);
        if (QP_IS_ERROR(s) || (s & (QP_WARN_STALL | QP_WARN_NOT_CONVERGED))) {
            snprintf(err, errlen, "data line %d: the rotor cannot trim to %.4g N at %.0f rpm (%s)", c->d->line[i],
                     c->d->thrust_n[i], c->d->rpm[i], qp_status_str(s));
            return -1;
        }
        r[i] = res.torque_nm / c->d->torque_nm[i] - 1;
    }
    return 0;
}

int cal_fit_rotor(rotor_file *rf, const cal_data *d, cal_fit *f, char *err, size_t errlen)
{
    for (int k = 0; k < f->n_par; k++) {
        bool kd = !strcmp(f->names[k], "profile_drag_factor"), ki = !strcmp(f->names[k], "induced_factor");
        if (!kd && !ki) {
            snprintf(err, errlen, "unknown parameter '%s' (profile_drag_factor, induced_factor)", f->names[k]);
            return -1;
        }
        f->lo[k] = kd ? 0.2 : 0.5;
        f->hi[k] = kd ? 5.0 : 2.0;
        double cur = kd ? rf->def.physics.profile_drag_factor : rf->def.physics.induced_factor;
        f->p[k] = cur != 0 ? cur : 1.0;
    }
    if (f->n_par == 2 && !strcmp(f->names[0], f->names[1])) {
        snprintf(err, errlen, "parameter '%s' given twice", f->names[0]);
        return -1;
    }
    rotor_ctx c = {rf, d, f};
    if (cal_solve(f, d->n, rotor_residual, &c, err, errlen)) return -1;
    set_params(&rf->def.physics, f, f->p);
    return 0;
}
