/* The firmware's compiled-in vehicle is generated from its vehicle file: regenerating it gives the
 * committed file byte for byte, and every field of it equals the vehicle file's. */
#include "qp_test.h"
#include "vehicle_file.h"
#include "vehicle_responder_700.h"

#define VDIR "tables/vehicles/responder_700/"
#define VEH VDIR "responder_700.ini"
#define GEN VDIR "qp_vehicle_responder_700.c"

/* The same command as `make vehicle-c`, written to build/, then compared with the committed file
 * (its first line names the output path, so it is left out of the comparison). */
static void test_regenerated_identical(void)
{
    const char *q = getenv("QP_QOPTR");
    if (!q) q = "build/qoptr";
    char cmd[1024];
    snprintf(cmd, sizeof cmd,
             "%s vehicle-c --vehicle " VEH " --main-stations 20 --tail-stations 10 --out build/vehicle_gen.c", q);
    CHECK(system(cmd) == 0);
    CHECK(system("tail -n +2 build/vehicle_gen.c > build/vehicle_gen.body && tail -n +2 " GEN
                 " > build/vehicle_gen.committed && cmp -s build/vehicle_gen.body build/vehicle_gen.committed") == 0);
    /* the committed file's first line is the command that makes it */
    FILE *f = fopen(GEN, "r");
    char line[512] = "";
    CHECK(f && fgets(line, sizeof line, f));
    if (f) fclose(f);
    CHECK(strstr(line, "qoptr vehicle-c --vehicle " VEH " --main-stations 20 --tail-stations 10 --out " GEN) != NULL);
    /* a bad station count is refused, naming the flag */
    snprintf(cmd, sizeof cmd, "%s vehicle-c --vehicle " VEH " --main-stations 3 --out build/vehicle_bad.c 2>&1 | grep -q -- --main-stations", q);
    CHECK(system(cmd) == 0);
    /* and so is a name that is no C identifier (it names the generated function) */
    snprintf(cmd, sizeof cmd, "%s vehicle-c --vehicle " VEH " --name bad-name --out build/vehicle_bad.c 2>&1 | grep -q -- --name", q);
    CHECK(system(cmd) == 0);
}

static void check_shape(const qp_shape *a, const qp_shape *b)
{
    CHECK(a->kind == b->kind && a->n == b->n);
    for (int i = 0; i < a->n && i < QP_MAX_SHAPE_POINTS; i++) {
        CHECK_NEAR(a->r[i], b->r[i], 1e-6);
        CHECK_REL(a->v[i], b->v[i], 1e-6);
    }
}

/* Every field of a rotor definition but the annulus count, which the firmware sets itself. */
static void check_rotor(const qp_rotor_def *a, const qp_rotor_def *b)
{
    CHECK(a->n_blades == b->n_blades);
    CHECK_REL(a->radius_m, b->radius_m, 1e-6);
    CHECK_REL(a->root_cutout_m, b->root_cutout_m, 1e-6);
    check_shape(&a->chord_m, &b->chord_m);
    check_shape(&a->twist_deg, &b->twist_deg);
    CHECK(a->n_segments == b->n_segments);
    for (int i = 0; i < a->n_segments && i < QP_MAX_AIRFOIL_SEGMENTS; i++) {
        CHECK_NEAR(a->segment_end_r[i], b->segment_end_r[i], 1e-6);
        CHECK(a->airfoil[i] == b->airfoil[i]);
    }
    CHECK(a->tip_clustered == b->tip_clustered);
    CHECK(a->physics.swirl == b->physics.swirl && a->physics.tip_loss_far_wake == b->physics.tip_loss_far_wake);
    CHECK(a->physics.tip_correction_shen == b->physics.tip_correction_shen);
    CHECK_NEAR(a->physics.profile_drag_factor, b->physics.profile_drag_factor, 1e-6);
    CHECK_NEAR(a->physics.induced_factor, b->physics.induced_factor, 1e-6);
}

static void test_every_field_matches_file(void)
{
    static vehicle_file vf;
    char err[300];
    CHECK(vehicle_file_load(VEH, &vf, err, sizeof err) == 0);
    qp_rotor_def md, td;
    qp_vehicle_def v;
    CHECK(qp_responder_700_defs(&md, &td, &v) == QP_OK);
    check_rotor(&md, &vf.main.def);
    check_rotor(&td, &vf.tail);
    /* on board 20 and 10 annuli (40 and 20 in the file): hover power within 0.2 % */
    CHECK(md.n_stations == 20 && td.n_stations == 10);
    const qp_vehicle_def *w = &vf.v;
    CHECK_REL(v.mass_kg, w->mass_kg, 1e-6);
    CHECK_REL(v.flat_plate_m2, w->flat_plate_m2, 1e-6);
    CHECK_REL(v.download_factor, w->download_factor, 1e-6);
    CHECK_REL(v.tail_arm_m, w->tail_arm_m, 1e-6);
    CHECK_REL(v.tail_gear_ratio, w->tail_gear_ratio, 1e-6);
    CHECK_REL(v.tail_blade_mass_kg, w->tail_blade_mass_kg, 1e-6);
    CHECK_REL(v.eff_gearbox, w->eff_gearbox, 1e-6);
    CHECK_REL(v.eff_motor, w->eff_motor, 1e-6);
    CHECK_REL(v.eff_esc, w->eff_esc, 1e-6);
    CHECK_REL(v.avionics_w, w->avionics_w, 1e-6);
    CHECK(v.cells == w->cells);
    CHECK_REL(v.capacity_ah, w->capacity_ah, 1e-6);
    CHECK_REL(v.r_internal_ohm, w->r_internal_ohm, 1e-6);
    CHECK_REL(v.reserve_frac, w->reserve_frac, 1e-6);
    CHECK(v.n_ocv == w->n_ocv);
    for (int i = 0; i < v.n_ocv && i < QP_MAX_OCV_POINTS; i++) {
        CHECK_NEAR(v.ocv_soc[i], w->ocv_soc[i], 1e-6);
        CHECK_REL(v.ocv_v[i], w->ocv_v[i], 1e-6);
    }
    CHECK_REL(v.min_rpm, w->min_rpm, 1e-6);
    CHECK_REL(v.max_rpm, w->max_rpm, 1e-6);
    CHECK_REL(v.rpm_nominal, w->rpm_nominal, 1e-6);
    CHECK_REL(v.ct_sigma_max, w->ct_sigma_max, 1e-6);
    CHECK_REL(v.load_factor, w->load_factor, 1e-6);
    CHECK_REL(v.tip_mach_max, w->tip_mach_max, 1e-6);
}

int main(void)
{
    QT_RUN(test_regenerated_identical);
    QT_RUN(test_every_field_matches_file);
    return qt_done();
}
