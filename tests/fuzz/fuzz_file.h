/* Shared by the libFuzzer targets of path-based readers: the input written to a file of this
 * process (build/fuzz/, so the reader's messages carry that path). */
#ifndef QP_FUZZ_FILE_H
#define QP_FUZZ_FILE_H

#include <stdint.h>
#include <stdio.h>
#include <unistd.h>

/* Writes data to build/fuzz/input-PID.EXT; the path in path (n bytes). Returns 0 or -1. */
static inline int fuzz_write_file(const uint8_t *data, size_t size, const char *ext, char *path, size_t n)
{
    snprintf(path, n, "build/fuzz/input-%ld.%s", (long)getpid(), ext);
    FILE *f = fopen(path, "wb");
    if (!f) return -1;
    size_t w = fwrite(data, 1, size, f);
    return fclose(f) == 0 && w == size ? 0 : -1;
}

#endif
