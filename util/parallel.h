/* Internal: a fork-join loop over [0, n) in contiguous chunks, on the thread pool of util/pool.h. */
#ifndef RG_PARALLEL_H
#define RG_PARALLEL_H

#include <stdint.h>

/* Processes indices i0 <= i < i1; returns 0 or a negative code (the first chunk's error wins). */
typedef int (*rg_range_fn)(void *user, int64_t i0, int64_t i1);

/* Splits [0, n) into threads contiguous chunks, runs fn on each (chunk 0 on the calling thread)
 * and joins. Returns 0, the lowest-index chunk's error, RG_ETHREAD or RG_ENOMEM. */
int rg_parallel_for(int64_t n, int threads, rg_range_fn fn, void *user);

#endif
