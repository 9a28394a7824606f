/* A small seeded PRNG: splitmix64 seeding xoshiro256**. Every environment owns one; nothing is global. */
#ifndef RG_RNG_H
#define RG_RNG_H

#include <stdint.h>

#include "rocketgym/export.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rg_rng {
    uint64_t s[4]; // xoshiro256** state; never all zero
} rg_rng;

/* Returns splitmix64's next output and advances *state; the seed mixer for every stream. */
RG_API uint64_t rg_splitmix64(uint64_t *state);

/* Seeds rng from one 64-bit seed through splitmix64; rng must not be NULL. */
RG_API void rg_rng_seed(rg_rng *rng, uint64_t seed);

/* Returns the next 64 random bits. */
RG_API uint64_t rg_rng_next(rg_rng *rng);

/* Returns a double uniform on [0, 1), with 53 random bits. */
RG_API double rg_rng_uniform(rg_rng *rng);

/* Returns a standard normal deviate (Box-Muller, one value per call). */
RG_API double rg_rng_normal(rg_rng *rng);

/* Returns an integer uniform on [0, n); n must be positive. */
RG_API uint64_t rg_rng_below(rg_rng *rng, uint64_t n);

#ifdef __cplusplus
}
#endif
#endif
