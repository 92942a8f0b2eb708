/* libFuzzer: the forward-flight trim dataset reader (valf_load; run from the repository root).
 * Property: a rejected file is named in the message; an accepted one has 1..VALF_MAX_POINTS
 * points whose values are all finite, with positive speed, rotor speed and CT. */
#include "fuzz_check.h"
#include "fuzz_file.h"
#include "validate_forward.h"

#include <math.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static valf_dataset ds;
    char path[128], err[700];
    if (fuzz_write_file(data, size, "fwdset", path, sizeof path)) return 0;
    if (valf_load(path, &ds, err, sizeof err)) {
        FUZZ_CHECK(strncmp(err, path, strlen(path)) == 0);
        return 0;
    }
    FUZZ_CHECK(ds.n_points >= 1 && ds.n_points <= VALF_MAX_POINTS);
    for (int i = 0; i < ds.n_points; i++) {
        const valf_point *p = &ds.p[i];
        FUZZ_CHECK(isfinite(p->speed_m_s) && p->speed_m_s > 0 && isfinite(p->rpm) && p->rpm > 0);
        FUZZ_CHECK(isfinite(p->ct) && p->ct > 0 && isfinite(p->shaft_deg));
        FUZZ_CHECK(isfinite(p->collective_deg) && isfinite(p->cyclic_1c_deg) && isfinite(p->cyclic_1s_deg));
    }
    return 0;
}
