/*
 * rng.c - counter-based random numbers: Philox4x32-10 (Salmon et al. 2011,
 * "Parallel random numbers: as easy as 1, 2, 3", SC'11), from Random123.
 *
 * Key = run seed, counter = (position in stream: 64 bits, stream id: 64 bits).
 * A number is a pure function of (seed, stream, position), so results do not
 * depend on which thread or worker draws them.
 */
#include "core.h"

#include <math.h>
#include <Random123/philox.h>

void core_philox4x32_10(const uint32_t ctr[4], const uint32_t key[2], uint32_t out[4])
{
    philox4x32_ctr_t c = {{ctr[0], ctr[1], ctr[2], ctr[3]}};
    philox4x32_key_t k = {{key[0], key[1]}};
    philox4x32_ctr_t r = philox4x32_R(10, c, k);
    for (int i = 0; i < 4; i++)
        out[i] = r.v[i];
}

void core_rng_init(core_rng *rng, uint64_t seed, uint64_t stream)
{
    rng->seed = seed;
    rng->stream = stream;
    rng->counter = 0;
    rng->used = 4;
}

static void refill(core_rng *rng)
{
    uint32_t ctr[4] = {(uint32_t)rng->counter, (uint32_t)(rng->counter >> 32),
                       (uint32_t)rng->stream, (uint32_t)(rng->stream >> 32)};
    uint32_t key[2] = {(uint32_t)rng->seed, (uint32_t)(rng->seed >> 32)};
    core_philox4x32_10(ctr, key, rng->block);
    rng->counter++;
    rng->used = 0;
}

uint32_t core_rng_u32(core_rng *rng)
{
    if (rng->used >= 4)
        refill(rng);
    return rng->block[rng->used++];
}

uint64_t core_rng_u64(core_rng *rng)
{
    uint64_t hi = core_rng_u32(rng);
    uint64_t lo = core_rng_u32(rng);
    return (hi << 32) | lo;
}

double core_rng_uniform(core_rng *rng)
{
    return (double)(core_rng_u64(rng) >> 11) * 0x1.0p-53;
}

double core_rng_range(core_rng *rng, double lo, double hi)
{
    return lo + (hi - lo) * core_rng_uniform(rng);
}

uint64_t core_rng_below(core_rng *rng, uint64_t n)
{
    /* Rejection sampling: discard the top partial range so every value of
     * [0, n) has the same probability. */
    uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    uint64_t x;
    do {
        x = core_rng_u64(rng);
    } while (x >= limit);
    return x % n;
}

double core_rng_normal(core_rng *rng)
{
    double u1 = core_rng_uniform(rng);
    double u2 = core_rng_uniform(rng);
    if (u1 <= 0.0)
        u1 = 0x1.0p-53;
    return sqrt(-2.0 * log(u1)) * cos(2.0 * M_PI * u2);
}

uint64_t core_rng_substream(uint64_t stream, uint64_t label)
{
    /* splitmix64 finaliser over the pair: a bijective mix of each input. */
    uint64_t z = stream * 0x9e3779b97f4a7c15ULL + label + 0x632be59bd9b4e019ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}
