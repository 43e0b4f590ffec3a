/* rng.h: the random numbers of the Monte Carlo integrator (header only).
 *
 * A stream is keyed by what it is for, never by a thread: a pixel, its
 * sample index and a purpose tag go through a 64-bit avalanche hash
 * (splitmix64's finaliser) into the state of a PCG32 generator (O'Neill
 * 2014, "PCG: A Family of Simple Fast Space-Efficient Statistically Good
 * Algorithms for Random Number Generation", the XSH-RR output on a 64-bit
 * LCG), so a render is bit-identical for any thread count and schedule
 * (STYLE.md 13). */
#ifndef WISP_RNG_H
#define WISP_RNG_H

#include <stdint.h>

/* Most values a stream can be given (rng_give). */
#define RNG_GIVEN 4

typedef struct rng_stream {
    uint64_t state;
    /* values handed out before the generator's own, last first (rng_give) */
    uint32_t given[RNG_GIVEN];
    int given_n;
} rng_stream;

static inline uint64_t rng_mix64(uint64_t z)
{
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/* The stream of pixel (i, j), sample s, purpose tag and scene seed. */
static inline rng_stream rng_stream_at(uint32_t i, uint32_t j, uint32_t s, uint32_t tag, uint32_t seed)
{
    uint64_t k = rng_mix64(((uint64_t)i << 32 | j) ^ 0x9e3779b97f4a7c15ull);
    k = rng_mix64(k ^ ((uint64_t)s << 32 | tag));
    rng_stream r = {rng_mix64(k ^ seed), {0}, 0};
    return r;
}

/* Makes the next n (<= RNG_GIVEN) draws of r return u[0], ..., u[n - 1]
 * (a low-discrepancy point's coordinates, sobol.h) before its generator
 * goes on; values still pending are dropped.  A stream never given values
 * draws what it always did. */
static inline void rng_give(rng_stream *r, const uint32_t *u, int n)
{
    for (int k = 0; k < n; k++)
        r->given[k] = u[n - 1 - k];
    r->given_n = n;
}

static inline uint32_t rng_u32(rng_stream *r)
{
    if (r->given_n)
        return r->given[--r->given_n];
    uint64_t old = r->state;
    r->state = old * 6364136223846793005ull + 1442695040888963407ull;
    uint32_t x = (uint32_t)(((old >> 18) ^ old) >> 27);
    uint32_t rot = (uint32_t)(old >> 59);
    return (x >> rot) | (x << ((32u - rot) & 31u));
}

/* Uniform in [0, 1): the top 24 bits, so the float is exact and never 1. */
static inline float rng_01(rng_stream *r) { return (float)(rng_u32(r) >> 8) * 0x1p-24f; }

#endif
