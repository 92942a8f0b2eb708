/* qoptr calibrate: recovery of known factors from synthetic data, and data it must refuse. */
#include "qp_test.h"
#include "calibrate.h"
#include "cli.h"

#define ROTOR "host_sim/rotors/baseline_700.ini"

/* Torque the model gives with the factors kd, ki at (rpm, thrust); NAN on failure. */
static double model_torque(double kd, double ki, double rpm, double thrust)
{
    static rotor_file rf;
    char err[300];
    if (rotor_file_load(ROTOR, &rf, err, sizeof err)) return NAN;
    rf.def.physics.profile_drag_factor = (qp_real)kd;
    rf.def.physics.induced_factor = (qp_real)ki;
    qp_rotor rot;
    qp_diag dg;
    qp_hover_ws ws;
    qp_hover_result res;
    if (qp_rotor_init(&rf.def, &rot, &dg) != QP_OK || qp_hover_ws_reset(&ws) != QP_OK) return NAN;
    rf.op.rotor_speed_rpm = (qp_real)rpm;
    qp_status s = qp_hover_trim(&rot, &rf.op, (qp_real)thrust, &ws, &res, NULL, &dg);
    return QP_IS_ERROR(s) ? NAN : res.torque_nm;
}

/* Write a test-stand CSV made with the model (torque scaled by scale) and return its path. */
static const char *synthetic(const char *name, double kd, double ki, const double *thrust, int n, double scale,
                             bool electrical)
{
    static char path[200];
    snprintf(path, sizeof path, "build/%s.csv", name);
    FILE *f = fopen(path, "w");
    if (!f) return path;
    fprintf(f, "# made by test_calibrate with profile_drag_factor %g, induced_factor %g\n", kd, ki);
    fprintf(f, "%s\n", electrical ? "rpm,thrust_n,electrical_power_w" : "rpm,thrust_n,torque_nm");
    for (int i = 0; i < n; i++) {
        double rpm = i % 2 ? 1400 : 1600, q = scale * model_torque(kd, ki, rpm, thrust[i]);
        if (electrical) fprintf(f, "%.1f,%.4f,%.9g\n", rpm, thrust[i], q * rpm * 3.14159265358979323846 / 30 / 0.85);
        else fprintf(f, "%.1f,%.4f,%.9g\n", rpm, thrust[i], q);
    }
    fclose(f);
    return path;
}

static int fit(const char *path, double eff, const char *p0, const char *p1, cal_fit *f, char *err, size_t n)
{
    static rotor_file rf;
    static cal_data d;
    if (rotor_file_load(ROTOR, &rf, err, n)) return -2;
    if (cal_data_load(path, eff, &d, err, n)) return -3;
    memset(f, 0, sizeof *f);
    f->names[f->n_par++] = p0;
    if (p1) f->names[f->n_par++] = p1;
    return cal_fit_rotor(&rf, &d, f, err, n);
}

static const double T6[6] = {40, 60, 80, 100, 120, 140};

/* Data made with known factors come back within 1 %, with both, one, and from electrical power. */
static void test_recovers_known_factors(void)
{
    cal_fit f;
    char err[600];
    CHECK(fit(synthetic("cal_both", 1.3, 1.12, T6, 6, 1, false), 0, "profile_drag_factor", "induced_factor", &f, err,
              sizeof err) == 0);
    printf("  recovered %.5f (1.3), %.5f (1.12); torque RMS %.2g %% -> %.2g %%\n", f.p[0], f.p[1], 100 * f.rms_before,
           100 * f.rms_after);
    CHECK_REL(f.p[0], 1.3, 0.01);
    CHECK_REL(f.p[1], 1.12, 0.01);
    CHECK(f.rms_before > 0.05 && f.rms_after < 1e-3);
    CHECK(fit(synthetic("cal_one", 0.8, 1.0, T6, 6, 1, false), 0, "profile_drag_factor", NULL, &f, err, sizeof err) == 0);
    CHECK_REL(f.p[0], 0.8, 0.01);
    CHECK(fit(synthetic("cal_el", 1.1, 1.05, T6, 6, 1, true), 0.85, "induced_factor", "profile_drag_factor", &f, err,
              sizeof err) == 0);
    CHECK_REL(f.p[0], 1.05, 0.01);
    CHECK_REL(f.p[1], 1.1, 0.01);
    /* noise of 2 % on the torque: the fit stays near, and the uncertainty says how near */
    double t12[12];
    for (int i = 0; i < 12; i++) t12[i] = 40 + 9 * i;
    const char *p = synthetic("cal_noisy", 1.2, 1.1, t12, 12, 1, false);
    static cal_data d;
    CHECK(cal_data_load(p, 0, &d, err, sizeof err) == 0);
    FILE *fo = fopen("build/cal_noisy2.csv", "w");
    CHECK(fo != NULL);
    if (!fo) return;
    fprintf(fo, "rpm,thrust_n,torque_nm\n");
    for (int i = 0; i < d.n; i++) fprintf(fo, "%g,%g,%.9g\n", d.rpm[i], d.thrust_n[i], d.torque_nm[i] * (i % 2 ? 1.02 : 0.98));
    fclose(fo);
    CHECK(fit("build/cal_noisy2.csv", 0, "profile_drag_factor", "induced_factor", &f, err, sizeof err) == 0);
    printf("  with +-2 %% torque noise: %.3f +- %.3f (1.2), %.3f +- %.3f (1.1), residual %.2f %%\n", f.p[0], f.sigma[0],
           f.p[1], f.sigma[1], 100 * f.rms_after);
    CHECK(fabs(f.p[0] - 1.2) < 3 * f.sigma[0] + 1e-3 && fabs(f.p[1] - 1.1) < 3 * f.sigma[1] + 1e-3);
    CHECK(f.sigma[0] > 0 && f.sigma[1] > 0);
    CHECK(fabs(f.rms_after - 0.02) < 0.005);
}

/* What calibrate refuses, and says why. */
/* Writes n bytes of text to path (n 0: up to its NUL); false when the file cannot be written. */
static bool write_file(const char *path, const char *text, size_t n)
{
    FILE *fo = fopen(path, "wb");
    if (!fo) return false;
    size_t k = n ? n : strlen(text);
    bool ok = fwrite(text, 1, k, fo) == k;
    return fclose(fo) == 0 && ok;
}

static void test_rejects(void)
{
    cal_fit f;
    char err[600];
    CHECK(fit(synthetic("cal_two", 1.3, 1.1, T6, 2, 1, false), 0, "profile_drag_factor", "induced_factor", &f, err,
              sizeof err) == -1);
    CHECK(strstr(err, "2 points cannot fit 2 parameter(s)") != NULL);
    const double same[4] = {80, 80, 80, 80};
    FILE *fo = fopen("build/cal_same.csv", "w");
    CHECK(fo != NULL);
    if (!fo) return;
    fprintf(fo, "rpm,thrust_n,torque_nm\n");
    for (int i = 0; i < 4; i++) fprintf(fo, "1500,%g,%.9g\n", same[i], model_torque(1.2, 1.1, 1500, 80));
    fclose(fo);
    CHECK(fit("build/cal_same.csv", 0, "profile_drag_factor", "induced_factor", &f, err, sizeof err) == -1);
    CHECK(strstr(err, "do not separate profile_drag_factor from induced_factor") != NULL);
    /* ten times the torque: no physical factor explains it */
    CHECK(fit(synthetic("cal_ten", 1.0, 1.0, T6, 6, 10, false), 0, "profile_drag_factor", "induced_factor", &f, err,
              sizeof err) == -1);
    CHECK(strstr(err, "cannot fit:") != NULL);
    const double big[3] = {60, 100, 2000};
    fo = fopen("build/cal_stall.csv", "w");
    CHECK(fo != NULL);
    if (!fo) return;
    fprintf(fo, "rpm,thrust_n,torque_nm\n1500,60,3.5\n1500,100,5.5\n1500,%g,50\n", big[2]);
    fclose(fo);
    CHECK(fit("build/cal_stall.csv", 0, "profile_drag_factor", "induced_factor", &f, err, sizeof err) == -1);
    CHECK(strstr(err, "data line 4: the rotor cannot trim to 2000 N") != NULL);
    CHECK(fit("build/cal_stall.csv", 0, "profile_drag_factor", "tip_speed", &f, err, sizeof err) == -1);
    CHECK(strstr(err, "unknown parameter 'tip_speed'") != NULL);
    /* malformed files name file and line */
    CHECK(write_file("build/cal_bad.csv", "rpm,thrust_n,torque_nm\n1500,60,3.5\n1500,-100,5.5\n", 0));
    CHECK(fit("build/cal_bad.csv", 0, "profile_drag_factor", NULL, &f, err, sizeof err) == -3);
    CHECK(strstr(err, "build/cal_bad.csv:3: thrust_n: expected a positive number") != NULL);
    CHECK(write_file("build/cal_bad.csv", "rpm,thrust,torque\n1500,60,3.5\n", 0));
    CHECK(fit("build/cal_bad.csv", 0, "profile_drag_factor", NULL, &f, err, sizeof err) == -3);
    CHECK(strstr(err, "build/cal_bad.csv:1: expected the header") != NULL);
    CHECK(write_file("build/cal_bad.csv", "rpm,thrust_n,electrical_power_w\n1500,60,350\n", 0));
    CHECK(fit("build/cal_bad.csv", 0, "profile_drag_factor", NULL, &f, err, sizeof err) == -3);
    CHECK(strstr(err, "needs --efficiency") != NULL);
    /* found by fuzz_caldata: a header alone was accepted as data, and a NUL byte cut a line short
     * (here the header, whose cut-off rest was a data row) */
    CHECK(write_file("build/cal_bad.csv", "rpm,thrust_n,torque_nm\n# no rows\n", 0));
    CHECK(fit("build/cal_bad.csv", 0, "profile_drag_factor", NULL, &f, err, sizeof err) == -3);
    CHECK(strstr(err, "build/cal_bad.csv: no data rows after the header") != NULL);
    CHECK(write_file("build/cal_bad.csv", "rpm,thrust_n,power_w\0!1500,60,300\n1500,60,300\n", 47));
    CHECK(fit("build/cal_bad.csv", 0, "profile_drag_factor", NULL, &f, err, sizeof err) == -3);
    CHECK(strstr(err, "build/cal_bad.csv:1: NUL byte") != NULL);
}

/* The command writes a rotor file that carries the factors. */
static void test_command(void)
{
    const char *q = getenv("QP_QOPTR");
    if (!q) q = "build/qoptr";
    const char *p = synthetic("cal_cmd", 1.25, 1.08, T6, 6, 1, false);
    char cmd[500];
    snprintf(cmd, sizeof cmd, "%s calibrate --rotor %s --data %s --out build/cal_out.ini > build/cal_out.txt", q, ROTOR, p);
    CHECK(system(cmd) == 0);
    static rotor_file rf;
    char err[300];
    CHECK(rotor_file_load("build/cal_out.ini", &rf, err, sizeof err) == 0);
    CHECK_REL(rf.def.physics.profile_drag_factor, 1.25, 0.01);
    CHECK_REL(rf.def.physics.induced_factor, 1.08, 0.01);
    snprintf(cmd, sizeof cmd, "%s calibrate --rotor %s --data build/cal_same.csv 2> /dev/null", q, ROTOR);
    CHECK(system(cmd) != 0);
}

int main(void)
{
    QT_RUN(test_recovers_known_factors);
    QT_RUN(test_rejects);
    QT_RUN(test_command);
    return qt_done();
}
