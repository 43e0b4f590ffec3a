/* sobol.h: Owen-scrambled Sobol' points, the low-discrepancy samples of the
 * path integrator's leading dimensions.
 *
 * The first four dimensions of Sobol's sequence (Sobol' 1967; direction
 * numbers from the primitive polynomials and initial values of Joe and Kuo
 * 2008), made random and decorrelated as Burley 2020 ("Practical Hash-based
 * Owen Scrambling", JCGT 9(4)) does:
 *   - the index is shuffled by a nested uniform scramble of its bits, so the
 *     first 2^m indices still map to one aligned block of 2^m points: a
 *     (t, m, 4)-net, whatever the key;
 *   - each coordinate is Owen-scrambled (every digit flipped by a hash of
 *     the digits above it), which keeps the net and makes every point
 *     uniform on [0, 1)^4 for a random key, so estimates stay unbiased.
 * Different keys give independent-looking point sets: a group of up to four
 * dimensions per key (pixel position, free flight, phase directions), and
 * groups decorrelated by their keys, as Cycles' Sobol-Burley pads its
 * dimensions.
 *
 * Dimensions 0 and 1 form a (0, 2)-sequence: any 2^m consecutive aligned
 * points stratify the unit square into 2^m equal boxes of every shape. */
#ifndef WISP_SOBOL_H
#define WISP_SOBOL_H

#include <stdint.h>

/* Dimensions a key's point has. */
#define SOBOL_DIMS 4

/* Coordinate dim (0 .. SOBOL_DIMS - 1) of point index of the set keyed by
 * key, as 32 bits of a fraction in [0, 1). */
uint32_t sobol_owen(uint32_t index, int dim, uint32_t key);

/* Coordinates 0 .. n - 1 (n <= SOBOL_DIMS) of the same point into out:
 * the same values as sobol_owen, the index shuffled once. */
void sobol_owen4(uint32_t index, uint32_t key, int n, uint32_t *out);

/* The unscrambled Sobol' coordinate (tests: the net property). */
uint32_t sobol_plain(uint32_t index, int dim);

/* The nested uniform scramble of the 32 bits of a fraction x by key: bit k
 * (from the top) is flipped by a hash of the bits above it and key. */
uint32_t sobol_scramble(uint32_t x, uint32_t key);

#endif
