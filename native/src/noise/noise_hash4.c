/* noise_hash4.c: the shared gradient-row tables (noise_hash4.h).
 *
 * A small array of slots, each holding one seed's table and its reference
 * count, under a spin lock (the section is a lookup, or one 0.5 ms build
 * when a seed is new).  A slot whose count is zero keeps its table until a
 * new seed needs the slot; with every slot in use a table is built for its
 * caller alone and freed on release.  Slot tables stay reachable from the
 * array until the process ends. */
#include "noise_hash4.h"

#include <stdatomic.h>
#include <stdlib.h>

#define HASH4_ENTRIES (256 * 512)
#define HASH4_SLOTS 8

typedef struct {
    uint32_t seed;
    int refs;
    uint16_t *rows; /* NULL: slot never used */
} hash4_slot;

static hash4_slot slots[HASH4_SLOTS];
static atomic_flag slots_lock = ATOMIC_FLAG_INIT;

static void lock(void)
{
    while (atomic_flag_test_and_set_explicit(&slots_lock, memory_order_acquire))
        ;
}

static void unlock(void) { atomic_flag_clear_explicit(&slots_lock, memory_order_release); }

/* Entry Z * 512 + A: the rows (& 15) of perm[perm[A] + Z], perm[perm[A] + Z
 * + 1], perm[perm[A + 1] + Z] and perm[perm[A + 1] + Z + 1] in its four
 * nibbles, low first; A = 511 is 0 (never read).  With pair[j] = (perm[j] &
 * 15) | (perm[j + 1] & 15) << 4, the entry is pair[perm[A] + Z] | pair[perm[A
 * + 1] + Z] << 8: one byte read per entry, each shared by two neighbours. */
static void build(uint16_t *rows, const uint8_t perm[512])
{
    uint8_t pair[511]; /* read at perm[A] + Z <= 510 */
    for (int j = 0; j < 511; j++)
        pair[j] = (uint8_t)((perm[j] & 15) | (perm[j + 1] & 15) << 4);
    int idx[512];
    for (int A = 0; A < 512; A++)
        idx[A] = perm[A];
    for (int Z = 0; Z < 256; Z++) {
        uint16_t *out = rows + Z * 512;
        const uint8_t *q = pair + Z;
        unsigned prev = q[idx[0]];
        for (int A = 0; A < 511; A++) {
            unsigned next = q[idx[A + 1]];
            out[A] = (uint16_t)(prev | next << 8);
            prev = next;
        }
        out[511] = 0;
    }
}

const uint16_t *noise_hash4_acquire(uint32_t seed, const uint8_t perm[512])
{
    lock();
    hash4_slot *free_slot = NULL;
    for (int i = 0; i < HASH4_SLOTS; i++) {
        hash4_slot *s = &slots[i];
        if (s->rows && s->seed == seed) {
            s->refs++;
            unlock();
            return s->rows;
        }
        if (!free_slot && (!s->rows || s->refs == 0))
            free_slot = s;
    }
    /* prefer a slot never used over evicting a cached table */
    for (int i = 0; i < HASH4_SLOTS; i++)
        if (!slots[i].rows) {
            free_slot = &slots[i];
            break;
        }
    if (free_slot) {
        if (!free_slot->rows)
            free_slot->rows = malloc(HASH4_ENTRIES * sizeof(uint16_t));
        if (!free_slot->rows) {
            unlock();
            return NULL;
        }
        build(free_slot->rows, perm);
        free_slot->seed = seed;
        free_slot->refs = 1;
        unlock();
        return free_slot->rows;
    }
    unlock();
    uint16_t *own = malloc(HASH4_ENTRIES * sizeof(uint16_t));
    if (own)
        build(own, perm);
    return own;
}

void noise_hash4_release(const uint16_t *rows)
{
    if (!rows)
        return;
    lock();
    for (int i = 0; i < HASH4_SLOTS; i++)
        if (slots[i].rows == rows) {
            slots[i].refs--;
            unlock();
            return;
        }
    unlock();
    free((void *)(uintptr_t)rows);
}
