/* libFuzzer target for the MAVLink parser: make fuzz (clang with -fsanitize=fuzzer). */
#include <stddef.h>
#include <stdint.h>
#include "qp_mavlink.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static qp_mav_parser p;
    qp_mav_parser_init(&p);
    qp_mav_msg m;
    qp_mav_inputs in = {0};
    for (size_t i = 0; i < size; i++)
        if (qp_mav_parse_byte(&p, data[i], &m)) (void)qp_mav_decode(&m, &in);
    return 0;
}
