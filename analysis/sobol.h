/* Internal: rg_sobol_indices with progress. */
#ifndef RG_SOBOL_H
#define RG_SOBOL_H

#include "rocketgym/analysis.h"
#include <stdint.h>

/* rg_sobol_indices, telling progress (may be NULL) the bootstrap replicates done. */
int rg_sobol_indices_progress(int k, int64_t n, const double *y, int nboot, double level, uint64_t seed, int threads,
                              rg_progress_fn progress, void *user, rg_sobol_index *out);

#endif
