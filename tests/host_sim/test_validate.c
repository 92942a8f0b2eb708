/* Validation against Knight & Hefner (NACA TN 626) hover measurements (needs ../shared). */
#include "qp_test.h"
#include "cli.h"

#define KH "../shared/validation/knight_hefner_tn626.csv"
#define VAL_CT_RMS 0.25 /* measured 21.6 % (float and double) */
#define VAL_CP_RMS 0.15 /* measured 12.6 % */

static void test_knight_hefner(void)
{
    if (!qt_have_shared(KH)) return;
    static kh_row rows[64];
    int n = 0;
    char err[200];
    CHECK(kh_compute(KH, true, true, rows, &n, err, sizeof err) == 0);
    CHECK(n == 24);
    double se_ct = 0, se_cp = 0, bias_cp = 0;
    int m = 0;
    for (int i = 0; i < n; i++) {
        CHECK(!QP_IS_ERROR(rows[i].st_ct) && !QP_IS_ERROR(rows[i].st_cp));
        CHECK(isfinite(rows[i].ct_pred) && isfinite(rows[i].cp_pred));
        if (rows[i].theta_deg < 4) continue; /* at 2 deg the measured CT is within its scatter */
        double ect = rows[i].ct_pred / rows[i].ct_meas - 1, ecp = rows[i].cp_pred / rows[i].cp_meas - 1;
        se_ct += ect * ect;
        se_cp += ecp * ecp;
        bias_cp += ecp;
        m++;
    }
    double rms_ct = sqrt(se_ct / m), rms_cp = sqrt(se_cp / m);
    printf("  Knight & Hefner, theta >= 4 deg: RMS error CT %.1f %%, CP at measured CT %.1f %% (bias %+.1f %%)\n",
           100 * rms_ct, 100 * rms_cp, 100 * bias_cp / m);
    /* Bounds from the measured performance of this model (README "Validation"); a change of the
     * solver or the tables that moves these shows up here. */
    CHECK(rms_ct < VAL_CT_RMS);
    CHECK(rms_cp < VAL_CP_RMS);
}

int main(void)
{
    QT_RUN(test_knight_hefner);
    return qt_done();
}
