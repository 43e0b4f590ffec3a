/* check.h: the native tests' few assertions.  Each CHECK prints the failing
 * expression with its values; main returns check_summary(), which prints
 * "N passed, N failed" and is non-zero on any failure. */
#ifndef WISP_TEST_CHECK_H
#define WISP_TEST_CHECK_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

static int check_passed, check_failed;

#define CHECK(cond)                                                                  \
    do {                                                                             \
        if (cond) {                                                                  \
            check_passed++;                                                          \
        } else {                                                                     \
            check_failed++;                                                          \
            fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
        }                                                                            \
    } while (0)

/* |a - b| <= tol, with both values printed on failure. */
#define CHECK_NEAR(a, b, tol)                                                              \
    do {                                                                                   \
        double check_a_ = (double)(a), check_b_ = (double)(b);                             \
        if (fabs(check_a_ - check_b_) <= (double)(tol)) {                                  \
            check_passed++;                                                                \
        } else {                                                                           \
            check_failed++;                                                                \
            fprintf(stderr, "%s:%d: CHECK_NEAR failed: %s = %.9g, %s = %.9g, tol %g\n",    \
                    __FILE__, __LINE__, #a, check_a_, #b, check_b_, (double)(tol));        \
        }                                                                                  \
    } while (0)

/* A wisp call that must succeed; prints the context's message otherwise. */
#define CHECK_OK(ctx, call)                                                              \
    do {                                                                                 \
        wisp_status check_s_ = (call);                                                   \
        if (check_s_ == WISP_STATUS_OK) {                                                \
            check_passed++;                                                              \
        } else {                                                                         \
            check_failed++;                                                              \
            fprintf(stderr, "%s:%d: %s failed: %s: %s\n", __FILE__, __LINE__, #call,     \
                    wisp_status_string(check_s_), wisp_context_last_error(ctx));         \
        }                                                                                \
    } while (0)

/* The whole of a file (NUL-terminated, *n its length), or NULL with *n 0;
 * the caller frees it. */
static inline unsigned char *check_slurp(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    *n = 0;
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *b = len >= 0 ? malloc((size_t)len + 1) : NULL;
    if (b) {
        *n = fread(b, 1, (size_t)len, f);
        b[*n] = 0;
    }
    fclose(f);
    return b;
}

/* A small deterministic generator for test points (Marsaglia's xorshift32,
 * not the library's): state {seed}, seed != 0. */
typedef struct check_rng {
    uint32_t s;
} check_rng;

static inline uint32_t check_rng_next(check_rng *r)
{
    r->s ^= r->s << 13;
    r->s ^= r->s >> 17;
    r->s ^= r->s << 5;
    return r->s;
}

/* Uniform in [lo, hi), 24 random bits. */
static inline float check_rng_range(check_rng *r, float lo, float hi)
{
    return lo + (hi - lo) * (float)(check_rng_next(r) >> 8) * (1.0f / 16777216.0f);
}

static inline int check_summary(void)
{
    printf("%d passed, %d failed\n", check_passed, check_failed);
    return check_failed ? 1 : 0;
}

#endif
