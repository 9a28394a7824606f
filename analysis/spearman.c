/* Spearman's rank correlation: Pearson's correlation of the ranks, ties at their average rank. */
#include <math.h>
#include <stdlib.h>

#include "ranks.h"
#include "rocketgym/analysis.h"
#include "rocketgym/error.h"

typedef struct ranked {
    double v;
    int64_t i;
} ranked;

static int cmp_ranked(const void *pa, const void *pb)
{
    const ranked *a = pa, *b = pb;
    if (a->v != b->v)
        return a->v < b->v ? -1 : 1;
    return (a->i > b->i) - (a->i < b->i);
}

int rg_avg_ranks(const double *v, int64_t n, double *rank)
{
    ranked *t = malloc((size_t)n * sizeof *t);
    if (!t)
        return RG_ENOMEM;
    for (int64_t i = 0; i < n; i++) {
        t[i].v = v[i];
        t[i].i = i;
    }
    qsort(t, (size_t)n, sizeof *t, cmp_ranked);
    for (int64_t a = 0; a < n;) {
        int64_t b = a + 1;
        while (b < n && t[b].v == t[a].v)
            b++;
        double r = 0.5 * (double)(a + 1 + b); // mean of ranks a+1 .. b
        for (int64_t c = a; c < b; c++)
            rank[t[c].i] = r;
        a = b;
    }
    free(t);
    return RG_OK;
}

double rg_pearson(const double *a, const double *b, int64_t n)
{
    if (n < 2)
        return NAN;
    double ma = 0, mb = 0, sab = 0, saa = 0, sbb = 0;
    for (int64_t i = 0; i < n; i++) {
        ma += a[i];
        mb += b[i];
    }
    ma /= (double)n;
    mb /= (double)n;
    for (int64_t i = 0; i < n; i++) {
        double x = a[i] - ma, y = b[i] - mb;
        sab += x * y;
        saa += x * x;
        sbb += y * y;
    }
    return saa > 0 && sbb > 0 ? sab / sqrt(saa * sbb) : NAN;
}

double rg_spearman(const double *x, const double *y, int64_t n)
{
    if (!x || !y || n < 2)
        return NAN;
    for (int64_t i = 0; i < n; i++)
        if (isnan(x[i]) || isnan(y[i]))
            return NAN;
    double *rx = malloc((size_t)n * sizeof *rx), *ry = malloc((size_t)n * sizeof *ry);
    double out = NAN;
    if (rx && ry && rg_avg_ranks(x, n, rx) == RG_OK && rg_avg_ranks(y, n, ry) == RG_OK)
        out = rg_pearson(rx, ry, n);
    free(rx);
    free(ry);
    return out;
}
