/* Host port of qp_hal_ops: a byte stream in memory as telemetry in, a deterministic clock. */
#ifndef QP_HOST_HAL_H
#define QP_HOST_HAL_H

#include "qp_hal.h"

typedef struct {
    const uint8_t *in;
    size_t in_len, in_pos, chunk; /* bytes delivered per telemetry_in call */
    uint8_t *out;
    size_t out_len, out_cap;
    uint32_t now_ms;              /* advanced by the caller */
} qp_host_hal;

/* Fill ops for a host HAL context. */
void qp_host_hal_ops(qp_host_hal *h, qp_hal_ops *ops);

#endif
