/* qoptr forward from the command line: JSON keys, the azimuth-history and sweep CSVs, named errors. */
#include "qp_test.h"
#include "cli_run.h"

/* Runs a command; its stdout goes to build/cli_out.txt. Returns the exit status. */
static int run(const char *args)
{
    return run_qoptr(args, "build/cli_out.txt", "build/cli_err.txt");
}

static void test_json_and_azimuth_csv(void)
{
    CHECK(run("forward --rotor host_sim/rotors/ch47_model.ini --speed-mps 20 --thrust-n 354 --json --csv build/cli_az.csv") == 0);
    static char buf[1 << 16];
    CHECK(slurp("build/cli_out.txt", buf, sizeof buf) > 0);
    const char *keys[] = {"status", "mu", "ct", "ch", "cy", "cq", "cp", "cmx", "cmy", "power_w", "power_induced_w",
                          "power_profile_w", "coning_deg", "beta_long_deg", "beta_lat_deg", "collective_deg",
                          "cyclic_long_deg", "cyclic_lat_deg", "alpha_shaft_deg", "alpha_tpp_deg", "revolutions",
                          "trim_iterations", "ct_tpp", "ch_tpp", "pitch_moment_mean_nm"};
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
        char k[64];
        snprintf(k, sizeof k, "\"%s\":", keys[i]);
        if (!strstr(buf, k)) printf("  missing JSON key %s\n", keys[i]);
        CHECK(strstr(buf, k) != NULL);
    }
    CHECK(strstr(buf, "nan") == NULL && strstr(buf, ": inf") == NULL && strstr(buf, ": -inf") == NULL);
    /* one row per azimuth step (the CH-47 file: 36), finite, beta back near its start at the end */
    FILE *f = fopen("build/cli_az.csv", "r");
    CHECK(f != NULL);
    if (!f) return;
    char line[256];
    CHECK(fgets(line, sizeof line, f) && !strcmp(line, "psi_deg,beta_deg,lag_moment_nm,pitch_moment_nm\n"));
    int rows = 0;
    double psi, beta, lag, pm, pm_sum = 0;
    while (fscanf(f, "%lf,%lf,%lf,%lf", &psi, &beta, &lag, &pm) == 4) {
        CHECK(isfinite(beta) && isfinite(lag) && isfinite(pm));
        CHECK_NEAR(psi, 10.0 * rows, 1e-3);
        pm_sum += pm;
        rows++;
    }
    fclose(f);
    CHECK(rows == 36);
    /* cambered V23010 sections: nose-down (negative) pitching moment on average */
    CHECK(rows > 0 && pm_sum / rows < 0);
}

static void test_sweep_csv(void)
{
    CHECK(run("forward --rotor host_sim/rotors/baseline_700.ini --sweep-speed-mps 0:20:3 --thrust-n 82.42 --flat-plate-m2 0.04 "
              "--csv build/cli_sweep.csv") == 0);
    FILE *f = fopen("build/cli_sweep.csv", "r");
    CHECK(f != NULL);
    if (!f) return;
    char line[512];
    int rows = 0;
    CHECK(fgets(line, sizeof line, f) && !strncmp(line, "inflow,speed_m_s,mu,power_w,", 28));
    while (fgets(line, sizeof line, f)) {
        double v, mu, p;
        char name[32];
        CHECK(sscanf(line, "%31[^,],%lf,%lf,%lf", name, &v, &mu, &p) == 4 && p > 0 && isfinite(p));
        rows++;
    }
    fclose(f);
    CHECK(rows == 3);
}

/* Bad arguments: exit status 2 and one line naming the argument. */
/* The issue-15 reproducer: `forward --thrust-n 2000` on the baseline rotor is beyond its maximum
 * thrust. At every speed the answer is the maximum-thrust state with the stall warning (status
 * bit 8), not "not converged" (4), at non-negative power and a mean lag within the blade model's
 * 30 deg (at 20 and 24 m/s the maximum lies on that limit: without it the search went on to 74
 * deg of lag at positive power). */
static void test_beyond_stall(void)
{
    const int speeds[] = {0, 12, 20, 24};
    static char buf[1 << 16];
    for (int k = 0; k < 4; k++) {
        char a[256];
        snprintf(a, sizeof a, "forward --rotor host_sim/rotors/baseline_700.ini --speed-mps %d --thrust-n 2000 --json", speeds[k]);
        CHECK(run(a) == 0);
        CHECK(slurp("build/cli_out.txt", buf, sizeof buf) > 0);
        const char *ps = strstr(buf, "\"status\":"), *pp = strstr(buf, "\"power_w\":"), *pl = strstr(buf, "\"lag_mean_deg\":");
        int st = -1;
        double p = NAN, lag = NAN;
        CHECK(ps && pp && pl && sscanf(ps, "\"status\": %d", &st) == 1 && sscanf(pp, "\"power_w\": %lf", &p) == 1 &&
              sscanf(pl, "\"lag_mean_deg\": %lf", &lag) == 1);
        printf("  %d m/s: status %d, %.1f W, mean lag %.2f deg\n", speeds[k], st, p, lag);
        CHECK(st > 0 && (st & 8) && !(st & 4));
        CHECK(p >= 0 && fabs(lag) <= 30.0);
    }
}

static void test_errors(void)
{
    static char err[4096];
    CHECK(run("forward --rotor host_sim/rotors/ch47_model.ini --speed-mps 20 --thrust-n 354 --inflow nonsense") == 2);
    CHECK(slurp("build/cli_err.txt", err, sizeof err) > 0 && strstr(err, "--inflow") != NULL);
    CHECK(run("forward --rotor host_sim/rotors/ch47_model.ini --speed-mps 20 --thrust-n 354 --csv /nonexistent/dir/x.csv") != 0);
    CHECK(slurp("build/cli_err.txt", err, sizeof err) > 0 && strstr(err, "--csv") != NULL);
    CHECK(run("forward --rotor host_sim/rotors/ch47_model.ini --speed-mps -3 --thrust-n 354") == 2);
}

/* --csv-grid: blade 1's sections over azimuth and radius of the trimmed state (36 x 40 for the
 * CH-47 file); the advancing side sees U_T = r + mu near psi 90 deg; refused with a sweep. */
static void test_csv_grid(void)
{
    CHECK(run("forward --rotor host_sim/rotors/ch47_model.ini --speed-mps 20 --thrust-n 354 --json "
              "--csv-grid build/cli_grid.csv") == 0);
    FILE *f = fopen("build/cli_grid.csv", "r");
    CHECK(f != NULL);
    if (!f) return;
    char line[512];
    CHECK(fgets(line, sizeof line, f) && line[0] == '#');
    CHECK(fgets(line, sizeof line, f) && !strcmp(line, "psi_deg,r,lambda_i,ut,up,alpha_deg,mach,cl,cd,thrust_n_m\n"));
    int rows = 0, bad = 0;
    double v[10], ut90 = 0, ut270 = 0;
    while (fscanf(f, "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6], &v[7],
                  &v[8], &v[9]) == 10) {
        for (int k = 0; k < 10; k++) bad += !isfinite(v[k]);
        bad += !(v[8] > 0 && v[6] > 0);
        if (rows == 9 * 40 + 39) ut90 = v[3];   /* psi 90 deg, tip station */
        if (rows == 27 * 40 + 39) ut270 = v[3]; /* psi 270 deg */
        rows++;
    }
    fclose(f);
    CHECK(rows == 36 * 40 && bad == 0);
    CHECK_NEAR(ut90 - ut270, 2 * 0.146, 0.01); /* mu 0.146 at 20 m/s */
    CHECK(run("forward --rotor host_sim/rotors/ch47_model.ini --sweep-speed-mps 0:20:3 --thrust-n 354 "
              "--csv-grid build/cli_grid2.csv") != 0);
}

int main(void)
{
    QT_RUN(test_csv_grid);
    QT_RUN(test_json_and_azimuth_csv);
    QT_RUN(test_sweep_csv);
    QT_RUN(test_errors);
    QT_RUN(test_beyond_stall);
    return qt_done();
}
