/* Internal: average ranks and Pearson's correlation, the pieces of Spearman's rho. */
#ifndef RG_RANKS_H
#define RG_RANKS_H

#include <stdint.h>

/* Writes the 1-based ranks of v[0..n) into rank, ties at their average. Returns 0 or RG_ENOMEM. */
int rg_avg_ranks(const double *v, int64_t n, double *rank);

/* Returns Pearson's correlation of a and b (n values), or NaN when either is constant or n < 2. */
double rg_pearson(const double *a, const double *b, int64_t n);

#endif
