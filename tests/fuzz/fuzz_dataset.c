/* libFuzzer: the hover validation dataset reader (val_load; run from the repository root).
 * Property: a rejected file is named in the message; an accepted one has 1..VAL_MAX_POINTS
 * points with finite CT (measured: slightly negative at zero pitch), positive CP and tip speed and a known blade count, and every blade
 * count builds a rotor the core accepts, with a finite operating state. */
#include "fuzz_check.h"
#include "fuzz_file.h"
#include "validate.h"

#include <math.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static val_dataset ds;
    static qp_rotor rot;
    char path[128], err[700];
    if (fuzz_write_file(data, size, "dataset", path, sizeof path)) return 0;
    int rc = val_load(path, &ds, err, sizeof err);
    if (rc < 0) {
        FUZZ_CHECK(strncmp(err, path, strlen(path)) == 0);
        return 0;
    }
    if (rc > 0) return 0; /* its data file is absent: skipped visibly by the suite */
    FUZZ_CHECK(ds.n_points >= 1 && ds.n_points <= VAL_MAX_POINTS);
    FUZZ_CHECK(isfinite(ds.radius_m) && ds.radius_m > 0);
    val_model model;
    memset(&model, 0, sizeof model);
    for (int i = 0; i < ds.n_points; i++) {
        const val_point *p = &ds.p[i];
        FUZZ_CHECK(p->blades >= 1 && p->blades <= 16);
        FUZZ_CHECK(isfinite(p->ct) && p->ct >= -0.01 && p->ct <= 0.05 && isfinite(p->cp) && p->cp > 0);
        FUZZ_CHECK(isfinite(p->tip_speed_m_s) && p->tip_speed_m_s > 0);
        FUZZ_CHECK(isnan(p->collective_deg) || isfinite(p->collective_deg));
        FUZZ_CHECK(val_rotor(&ds, p->blades, &model, &rot) == 0);
        qp_hover_op op;
        FUZZ_CHECK(val_op(&ds, p, &rot, &op) == 0);
        FUZZ_CHECK(isfinite(op.rotor_speed_rpm) && op.rotor_speed_rpm > 0 && isfinite(op.air.density_kg_m3));
    }
    return 0;
}
