/* Sobol indices from a Saltelli design: S1 by Saltelli et al. (2010), ST by Jansen (1999),
 * percentile confidence intervals by bootstrap resampling of the base samples. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "parallel.h"
#include "progress.h"
#include "rocketgym/analysis.h"
#include "rocketgym/error.h"
#include "sobol.h"

#define BOOT_TAG 0xB007B007B007B007ULL

/* Rows a resample asks for ahead of the one it sums (about the misses a core keeps in flight). */
#define PREFETCH 16

/* The sums of estimate: per input the S1 and ST numerators, and the shifted sums of the A and B
 * values. k is a constant where estimate calls it, so the sums stay in registers. */
static inline __attribute__((always_inline)) void sums(const int k, int64_t n, const double *y, const int64_t *idx,
                                                       double shift, double *s1, double *st, double *sum, double *sum2)
{
    const size_t w = (size_t)k + 2;
    double a1[64], a2[64], s = 0, s2 = 0;
    for (int i = 0; i < k; i++)
        a1[i] = a2[i] = 0;
    for (int64_t r = 0; r < n; r++) {
        // A resample reads rows at random: ask for them early, so the misses overlap.
        if (idx && r + PREFETCH < n)
            __builtin_prefetch(y + (size_t)idx[r + PREFETCH] * w);
        const double *row = y + (idx ? (size_t)idx[r] : (size_t)r) * w;
        double fa = row[0], fb = row[1];
        double da = fa - shift, db = fb - shift;
        s += da + db;
        s2 += da * da + db * db;
        for (int i = 0; i < k; i++) {
            double fab = row[2 + i];
            a1[i] += fb * (fab - fa);
            a2[i] += (fa - fab) * (fa - fab);
        }
    }
    for (int i = 0; i < k; i++) {
        s1[i] = a1[i];
        st[i] = a2[i];
    }
    *sum = s;
    *sum2 = s2;
}

/* Estimates S1 and ST of every input from the samples idx (NULL: 0..n-1). */
static void estimate(int k, int64_t n, const double *y, const int64_t *idx, double *s1, double *st)
{
    // Shifted sums for the variance of the A and B values (the shift cancels exactly in V).
    double shift = y[(idx ? (size_t)idx[0] : 0) * (size_t)(k + 2)];
    double sum, sum2;
    switch (k) { // the study's common sizes with a constant k
    case 1: sums(1, n, y, idx, shift, s1, st, &sum, &sum2); break;
    case 2: sums(2, n, y, idx, shift, s1, st, &sum, &sum2); break;
    case 3: sums(3, n, y, idx, shift, s1, st, &sum, &sum2); break;
    case 4: sums(4, n, y, idx, shift, s1, st, &sum, &sum2); break;
    default: sums(k, n, y, idx, shift, s1, st, &sum, &sum2); break;
    }
    double m = sum / (2.0 * (double)n);
    double v = sum2 / (2.0 * (double)n) - m * m;
    for (int i = 0; i < k; i++) {
        if (!(v > 0)) {
            s1[i] = st[i] = NAN;
            continue;
        }
        s1[i] = s1[i] / (double)n / v;
        st[i] = st[i] / (2.0 * (double)n) / v;
    }
}

typedef struct boot {
    int k;
    int64_t n;
    const double *y;
    uint64_t seed;
    double *s1, *st; // nboot x k replicates
    rg_progress *told;
} boot;

static int boot_range(void *user, int64_t r0, int64_t r1)
{
    const boot *b = user;
    int64_t *idx = malloc((size_t)b->n * sizeof *idx);
    if (!idx)
        return RG_ENOMEM;
    for (int64_t r = r0; r < r1; r++) {
        rg_rng rng;
        rg_rng_seed(&rng, rg_stream_seed(b->seed ^ BOOT_TAG, (uint64_t)r));
        for (int64_t j = 0; j < b->n; j++) {
            int64_t v = (int64_t)(rg_rng_uniform(&rng) * (double)b->n);
            idx[j] = v < b->n ? v : b->n - 1;
        }
        estimate(b->k, b->n, b->y, idx, b->s1 + (size_t)r * (size_t)b->k, b->st + (size_t)r * (size_t)b->k);
        rg_progress_add(b->told, 1);
    }
    free(idx);
    return RG_OK;
}

static int cmp_double(const void *pa, const void *pb)
{
    double a = *(const double *)pa, b = *(const double *)pb;
    // NaN last, so it never lands inside an interval by accident.
    if (isnan(a) || isnan(b))
        return isnan(a) - isnan(b);
    return (a > b) - (a < b);
}

/* The q-quantile of sorted v[0..n), linear between order statistics; NaN if any is NaN. */
static double quantile(const double *v, int n, double q)
{
    if (isnan(v[n - 1]))
        return NAN;
    double pos = q * (n - 1);
    int lo = (int)floor(pos);
    int hi = lo + 1 < n ? lo + 1 : lo;
    double frac = pos - lo;
    return v[lo] + (v[hi] - v[lo]) * frac;
}

int rg_sobol_indices(int k, int64_t n, const double *y, int nboot, double level, uint64_t seed, int threads,
                     rg_sobol_index *out)
{
    return rg_sobol_indices_progress(k, n, y, nboot, level, seed, threads, NULL, NULL, out);
}

int rg_sobol_indices_progress(int k, int64_t n, const double *y, int nboot, double level, uint64_t seed, int threads,
                              rg_progress_fn progress, void *user, rg_sobol_index *out)
{
    if (k < 1 || k > 64 || n < 2 || !y || !out || nboot < 0 || !(level > 0 && level < 1) || threads < 1 ||
        threads > RG_MAX_THREADS)
        return RG_EINVAL;
    double s1[64], st[64];
    estimate(k, n, y, NULL, s1, st);
    for (int i = 0; i < k; i++) {
        out[i].S1 = out[i].S1_lo = out[i].S1_hi = s1[i];
        out[i].ST = out[i].ST_lo = out[i].ST_hi = st[i];
    }
    if (nboot == 0)
        return RG_OK;
    rg_progress told;
    if (rg_progress_start(&told, progress, user, "bootstrap replicates", nboot))
        return RG_ETHREAD;
    boot b = {k, n, y, seed, NULL, NULL, &told};
    b.s1 = malloc((size_t)nboot * (size_t)k * sizeof *b.s1);
    b.st = malloc((size_t)nboot * (size_t)k * sizeof *b.st);
    double *col = malloc((size_t)nboot * sizeof *col);
    int rc = !b.s1 || !b.st || !col ? RG_ENOMEM : rg_parallel_for(nboot, threads, boot_range, &b);
    rg_progress_end(&told, rc == RG_OK);
    double lo = 0.5 * (1.0 - level), hi = 1.0 - lo;
    for (int i = 0; rc == RG_OK && i < k; i++) {
        for (int pass = 0; pass < 2; pass++) {
            const double *rep = pass ? b.st : b.s1;
            for (int r = 0; r < nboot; r++)
                col[r] = rep[(size_t)r * (size_t)k + (size_t)i];
            qsort(col, (size_t)nboot, sizeof *col, cmp_double);
            double a = quantile(col, nboot, lo), z = quantile(col, nboot, hi);
            if (pass) {
                out[i].ST_lo = a;
                out[i].ST_hi = z;
            } else {
                out[i].S1_lo = a;
                out[i].S1_hi = z;
            }
        }
    }
    free(b.s1);
    free(b.st);
    free(col);
    return rc;
}
