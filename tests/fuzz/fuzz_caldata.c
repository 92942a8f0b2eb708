/* libFuzzer: the test-stand CSV reader of `qoptr calibrate` (cal_data_load). Property: a
 * rejected file is named in the message; an accepted one has 1..CAL_MAX_POINTS points with
 * finite, positive rotor speed, thrust and torque (electrical power turned into torque at an
 * efficiency of 0.8). */
#include "fuzz_check.h"
#include "fuzz_file.h"
#include "calibrate.h"

#include <math.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static cal_data d;
    char path[128], err[700];
    if (fuzz_write_file(data, size, "csv", path, sizeof path)) return 0;
    if (cal_data_load(path, 0.8, &d, err, sizeof err)) {
        FUZZ_CHECK(strncmp(err, path, strlen(path)) == 0);
        return 0;
    }
    FUZZ_CHECK(d.n >= 1 && d.n <= CAL_MAX_POINTS);
    for (int i = 0; i < d.n; i++) {
        FUZZ_CHECK(isfinite(d.rpm[i]) && d.rpm[i] > 0);
        FUZZ_CHECK(isfinite(d.thrust_n[i]) && d.thrust_n[i] > 0);
        FUZZ_CHECK(isfinite(d.torque_nm[i]) && d.torque_nm[i] > 0);
    }
    return 0;
}
