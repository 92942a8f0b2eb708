/* Forward-flight trim datasets: measured controls of a model rotor in a wind tunnel, and the
 * comparison with qp_forward_trim (tests/validation/README.md, "Forward-flight trim"). */
#ifndef QP_VALIDATE_FORWARD_H
#define QP_VALIDATE_FORWARD_H

#include "validate.h"
#include "rotor_file.h"

#ifdef __cplusplus
extern "C" {
#endif

#define VALF_MAX_POINTS 32

/* One measured condition, angles in this project's convention (psi = 0 downstream, theta =
 * theta_0 + theta_1c cos psi + theta_1s sin psi; shaft angle positive tilted forward). */
typedef struct {
    double speed_m_s, rpm, ct, shaft_deg;
    double collective_deg, cyclic_1c_deg, cyclic_1s_deg; /* measured */
    char note[64];
    int line;
} valf_point;

typedef struct {
    char name[64], title[VAL_TEXT], source[VAL_TEXT * 4], transcription[VAL_TEXT * 8];
    char rotor_file[VAL_TEXT], path[VAL_TEXT];
    int n_points;
    valf_point p[VALF_MAX_POINTS];
} valf_dataset;

typedef struct {
    double mu, collective_deg, cyclic_1c_deg, cyclic_1s_deg, power_w; /* predicted (NAN without a trim) */
    qp_status status;
} valf_result;

typedef struct {
    int points, trimmed;
    double collective_rms_deg, cyclic_1c_rms_deg, cyclic_1s_rms_deg; /* predicted - measured, over the trimmed points */
    double bias_collective_deg;
} valf_summary;

/* Read a .fwdset file; 0, or -1 with "FILE:LINE: message" (unknown keys and malformed points named). */
int valf_load(const char *path, valf_dataset *ds, char *err, size_t errlen);
/* Trim every point (QP_TRIM_WINDTUNNEL: CT and zero first-harmonic flapping at the given shaft
 * angle) with the rotor file's rotor, hub and forward settings; physics (NULL: the rotor file's)
 * replaces the rotor's physics options. 0 or -1 (err). */
int valf_run(const valf_dataset *ds, const qp_hover_physics *physics, valf_result *res, valf_summary *sum, char *err,
             size_t errlen);
/* The --forward mode of qoptr validate: every dataset of dir (or the one named), as text,
 * markdown or JSON ({"forward_datasets": [{"name", "points", "trimmed", "collective_rms_deg",
 * "cyclic_1c_rms_deg", "cyclic_1s_rms_deg", "collective_bias_deg", "rows": [...]}]}). 0 or 1. */
int valf_cmd(const char *dir, const char *dataset, const qp_hover_physics *physics, bool json, bool md);

#ifdef __cplusplus
}
#endif

#endif
