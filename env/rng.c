#include <math.h>

#include "rocketgym/rng.h"

uint64_t rg_splitmix64(uint64_t *state)
{
    uint64_t z = (*state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

void rg_rng_seed(rg_rng *rng, uint64_t seed)
{
    uint64_t sm = seed;
    for (int i = 0; i < 4; i++)
        rng->s[i] = rg_splitmix64(&sm);
    if ((rng->s[0] | rng->s[1] | rng->s[2] | rng->s[3]) == 0)
        rng->s[0] = 1;
}

static inline uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

/* xoshiro256** (the exported functions share it inline: they may not call each other directly,
 * which a shared library could interpose). */
static inline uint64_t next(rg_rng *rng)
{
    uint64_t *s = rng->s;
    uint64_t result = rotl(s[1] * 5, 7) * 9;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

uint64_t rg_rng_next(rg_rng *rng) { return next(rng); }

double rg_rng_uniform(rg_rng *rng) { return (double)(next(rng) >> 11) * 0x1.0p-53; }

double rg_rng_normal(rg_rng *rng)
{
    double u1 = 1.0 - rg_rng_uniform(rng); // (0, 1]
    double u2 = rg_rng_uniform(rng);
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

uint64_t rg_rng_below(rg_rng *rng, uint64_t n)
{
    // Lemire's nearly-divisionless method would be faster; rejection keeps it exact and simple.
    uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    uint64_t x;
    do
        x = next(rng);
    while (x >= limit);
    return x % n;
}
