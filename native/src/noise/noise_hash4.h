/* noise_hash4.h: layer 1, private to noise/.  The gradient-row tables of
 * improved noise (noise_tables.hash4), shared between the tables of one
 * seed.  A table is 256 KB and depends only on the seed's permutation, yet
 * every committed volume and every wisp_noise used to build its own: a
 * process-wide cache of a few tables, counted by reference, builds each
 * seed's once.  Thread-safe. */
#ifndef WISP_NOISE_HASH4_H
#define WISP_NOISE_HASH4_H

#include <stdint.h>

/* The 256 x 512 table of seed's permutation perm (512 entries, duplicated),
 * laid out as noise_tables.hash4 documents; NULL when memory runs out.
 * Each non-NULL result is given back once to noise_hash4_release. */
const uint16_t *noise_hash4_acquire(uint32_t seed, const uint8_t perm[512]);
void noise_hash4_release(const uint16_t *rows);

#endif
