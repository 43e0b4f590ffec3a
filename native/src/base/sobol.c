/* sobol.c: Owen-scrambled Sobol' points (sobol.h). */
#include "sobol.h"

/* Direction numbers v_k = m_k 2^(32 - k) of dimensions 1 to 4: van der
 * Corput; x + 1 (m = 1); x^2 + x + 1 (m = 1, 3); x^3 + x + 1 (m = 1, 3, 1);
 * the rest by Sobol's recurrence v_k = a_1 v_{k-1} ^ ... ^ v_{k-s} ^
 * (v_{k-s} >> s). */
static const uint32_t sobol_v[SOBOL_DIMS][32] = {
    {0x80000000u, 0x40000000u, 0x20000000u, 0x10000000u, 0x08000000u, 0x04000000u, 0x02000000u, 0x01000000u,
     0x00800000u, 0x00400000u, 0x00200000u, 0x00100000u, 0x00080000u, 0x00040000u, 0x00020000u, 0x00010000u,
     0x00008000u, 0x00004000u, 0x00002000u, 0x00001000u, 0x00000800u, 0x00000400u, 0x00000200u, 0x00000100u,
     0x00000080u, 0x00000040u, 0x00000020u, 0x00000010u, 0x00000008u, 0x00000004u, 0x00000002u, 0x00000001u},
    {0x80000000u, 0xc0000000u, 0xa0000000u, 0xf0000000u, 0x88000000u, 0xcc000000u, 0xaa000000u, 0xff000000u,
     0x80800000u, 0xc0c00000u, 0xa0a00000u, 0xf0f00000u, 0x88880000u, 0xcccc0000u, 0xaaaa0000u, 0xffff0000u,
     0x80008000u, 0xc000c000u, 0xa000a000u, 0xf000f000u, 0x88008800u, 0xcc00cc00u, 0xaa00aa00u, 0xff00ff00u,
     0x80808080u, 0xc0c0c0c0u, 0xa0a0a0a0u, 0xf0f0f0f0u, 0x88888888u, 0xccccccccu, 0xaaaaaaaau, 0xffffffffu},
    {0x80000000u, 0xc0000000u, 0x60000000u, 0x90000000u, 0xe8000000u, 0x5c000000u, 0x8e000000u, 0xc5000000u,
     0x68800000u, 0x9cc00000u, 0xee600000u, 0x55900000u, 0x80680000u, 0xc09c0000u, 0x60ee0000u, 0x90550000u,
     0xe8808000u, 0x5cc0c000u, 0x8e606000u, 0xc5909000u, 0x6868e800u, 0x9c9c5c00u, 0xeeee8e00u, 0x5555c500u,
     0x8000e880u, 0xc0005cc0u, 0x60008e60u, 0x9000c590u, 0xe8006868u, 0x5c009c9cu, 0x8e00eeeeu, 0xc5005555u},
    {0x80000000u, 0xc0000000u, 0x20000000u, 0x50000000u, 0xf8000000u, 0x74000000u, 0xa2000000u, 0x93000000u,
     0xd8800000u, 0x25400000u, 0x59e00000u, 0xe6d00000u, 0x78080000u, 0xb40c0000u, 0x82020000u, 0xc3050000u,
     0x208f8000u, 0x51474000u, 0xfbea2000u, 0x75d93000u, 0xa0858800u, 0x914e5400u, 0xdbe79e00u, 0x25db6d00u,
     0x58800080u, 0xe54000c0u, 0x79e00020u, 0xb6d00050u, 0x800800f8u, 0xc00c0074u, 0x200200a2u, 0x50050093u},
};

/* The same, bit-reversed (sobol_owen4 works on reversed bits). */
static const uint32_t sobol_vr[SOBOL_DIMS][32] = {
    {0x00000001u, 0x00000002u, 0x00000004u, 0x00000008u, 0x00000010u, 0x00000020u, 0x00000040u, 0x00000080u,
     0x00000100u, 0x00000200u, 0x00000400u, 0x00000800u, 0x00001000u, 0x00002000u, 0x00004000u, 0x00008000u,
     0x00010000u, 0x00020000u, 0x00040000u, 0x00080000u, 0x00100000u, 0x00200000u, 0x00400000u, 0x00800000u,
     0x01000000u, 0x02000000u, 0x04000000u, 0x08000000u, 0x10000000u, 0x20000000u, 0x40000000u, 0x80000000u},
    {0x00000001u, 0x00000003u, 0x00000005u, 0x0000000fu, 0x00000011u, 0x00000033u, 0x00000055u, 0x000000ffu,
     0x00000101u, 0x00000303u, 0x00000505u, 0x00000f0fu, 0x00001111u, 0x00003333u, 0x00005555u, 0x0000ffffu,
     0x00010001u, 0x00030003u, 0x00050005u, 0x000f000fu, 0x00110011u, 0x00330033u, 0x00550055u, 0x00ff00ffu,
     0x01010101u, 0x03030303u, 0x05050505u, 0x0f0f0f0fu, 0x11111111u, 0x33333333u, 0x55555555u, 0xffffffffu},
    {0x00000001u, 0x00000003u, 0x00000006u, 0x00000009u, 0x00000017u, 0x0000003au, 0x00000071u, 0x000000a3u,
     0x00000116u, 0x00000339u, 0x00000677u, 0x000009aau, 0x00001601u, 0x00003903u, 0x00007706u, 0x0000aa09u,
     0x00010117u, 0x0003033au, 0x00060671u, 0x000909a3u, 0x00171616u, 0x003a3939u, 0x00717777u, 0x00a3aaaau,
     0x01170001u, 0x033a0003u, 0x06710006u, 0x09a30009u, 0x16160017u, 0x3939003au, 0x77770071u, 0xaaaa00a3u},
    {0x00000001u, 0x00000003u, 0x00000004u, 0x0000000au, 0x0000001fu, 0x0000002eu, 0x00000045u, 0x000000c9u,
     0x0000011bu, 0x000002a4u, 0x0000079au, 0x00000b67u, 0x0000101eu, 0x0000302du, 0x00004041u, 0x0000a0c3u,
     0x0001f104u, 0x0002e28au, 0x000457dfu, 0x000c9baeu, 0x0011a105u, 0x002a7289u, 0x0079e7dbu, 0x00b6dba4u,
     0x0100011au, 0x030002a7u, 0x0400079eu, 0x0a000b6du, 0x1f001001u, 0x2e003003u, 0x45004004u, 0xc900a00au},
};

static inline uint32_t reverse_bits(uint32_t x)
{
    x = (x >> 16) | (x << 16);
    x = ((x & 0xff00ff00u) >> 8) | ((x & 0x00ff00ffu) << 8);
    x = ((x & 0xf0f0f0f0u) >> 4) | ((x & 0x0f0f0f0fu) << 4);
    x = ((x & 0xccccccccu) >> 2) | ((x & 0x33333333u) << 2);
    return ((x & 0xaaaaaaaau) >> 1) | ((x & 0x55555555u) << 1);
}

/* The scramble's permutation on reversed bits: every step changes a bit
 * only by the bits below it (xoring in a multiple by an even number,
 * adding the key, multiplying by an odd number: carries move upwards) and
 * is a bijection, so it is a nested uniform scramble (Laine and Karras
 * 2011, in the form Burley 2020 uses, with Vegdahl's 2021 constants).  The
 * key enters the lowest bit (the coordinate's first digit) only through
 * the addition, so that digit flips with the key's lowest bit. */
static inline uint32_t permute_reversed(uint32_t x, uint32_t key)
{
    x ^= x * 0x3d20adeau;
    x += key;
    x *= (key >> 16) | 1u;
    x ^= x * 0x05526c56u;
    x ^= x * 0x53a22864u;
    return x;
}

uint32_t sobol_scramble(uint32_t x, uint32_t key) { return reverse_bits(permute_reversed(reverse_bits(x), key)); }

uint32_t sobol_plain(uint32_t index, int dim)
{
    uint32_t x = 0;
    for (; index; index &= index - 1)
        x ^= sobol_v[dim][__builtin_ctz(index)];
    return x;
}

/* A 32-bit avalanche of a (the finaliser of Murmur3). */
static uint32_t mix32(uint32_t a)
{
    a ^= a >> 16;
    a *= 0x85ebca6bu;
    a ^= a >> 13;
    a *= 0xc2b2ae35u;
    return a ^ (a >> 16);
}

void sobol_owen4(uint32_t index, uint32_t key, int n, uint32_t *out)
{
    /* everything in reversed bits, one reversal in and one per coordinate
     * out: ir is the shuffled index reversed, and a point's reversed
     * coordinate is the xor of the reversed direction numbers of ir's
     * bits, bit k of ir standing for the index's bit 31 - k */
    uint32_t ir = permute_reversed(reverse_bits(index), mix32(key ^ 0x5bd1e995u));
    /* For an index below 2^16 the shuffled index's upper 16 bits are the
     * same for every index (sobol.h); their part of the point is one
     * digital shift, which the coordinates' Owen scramble absorbs (an Owen
     * scramble after a shift is another Owen scramble), so only the lower
     * bits are summed. */
    if (index < 0x10000u)
        ir &= 0xffff0000u;
    for (int d = 0; d < n; d++) {
        uint32_t xr = 0;
        for (uint32_t b = ir; b; b &= b - 1)
            xr ^= sobol_vr[d][31 - __builtin_ctz(b)];
        out[d] = reverse_bits(permute_reversed(xr, mix32(key + 0x68e31da4u * (uint32_t)(d + 1))));
    }
}

uint32_t sobol_owen(uint32_t index, int dim, uint32_t key)
{
    uint32_t u[SOBOL_DIMS];
    sobol_owen4(index, key, dim + 1, u);
    return u[dim];
}
