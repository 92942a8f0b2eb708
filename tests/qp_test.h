/* Minimal test harness: each test file is one program ending with "N passed, N failed". */
#ifndef QP_TEST_H
#define QP_TEST_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static int qt_pass, qt_fail;

#define CHECK(cond)                                                                       \
    do {                                                                                  \
        if (cond) {                                                                       \
            qt_pass++;                                                                    \
        } else {                                                                          \
            qt_fail++;                                                                    \
            printf("FAIL %s:%d: %s\n", __FILE__, __LINE__, #cond);                        \
        }                                                                                 \
    } while (0)

#define CHECK_NEAR(a, b, tol)                                                             \
    do {                                                                                  \
        double qa_ = (double)(a), qb_ = (double)(b), qt_ = (double)(tol);                 \
        if (fabs(qa_ - qb_) <= qt_) {                                                     \
            qt_pass++;                                                                    \
        } else {                                                                          \
            qt_fail++;                                                                    \
            printf("FAIL %s:%d: %s = %.9g, expected %.9g +- %.3g\n", __FILE__, __LINE__, #a, \
                   qa_, qb_, qt_);                                                        \
        }                                                                                 \
    } while (0)

#define CHECK_REL(a, b, rel) CHECK_NEAR(a, b, fabs((double)(b)) * (double)(rel))

/* Tests that need ../shared skip visibly when it is absent (a user's clone has none). */
static inline int qt_have_shared(const char *path)
{
    struct stat st;
    if (stat(path, &st) == 0) return 1;
    printf("SKIP: %s not present (only in the project workspace and CI)\n", path);
    return 0;
}

#define QT_RUN(fn)                                                                        \
    do {                                                                                  \
        int f0_ = qt_fail;                                                                \
        fn();                                                                             \
        printf("%s %s\n", qt_fail == f0_ ? "ok  " : "FAIL", #fn);                         \
    } while (0)

static inline int qt_done(void)
{
    printf("%d passed, %d failed\n", qt_pass, qt_fail);
    return qt_fail ? 1 : 0;
}

#endif
