/* The Saltelli design: per sample j two independent points a, b and the k hybrids AB_i. */
#include <stdlib.h>
#include <string.h>

#include "parallel.h"
#include "rocketgym/analysis.h"
#include "rocketgym/error.h"

/* Most inputs of one design. */
#define MAX_INPUTS 64

uint64_t rg_stream_seed(uint64_t seed, uint64_t index)
{
    uint64_t st = index;
    return seed ^ rg_splitmix64(&st);
}

typedef struct design {
    int k;
    long j0;
    uint64_t seed;
    rg_draw_fn draw;
    rg_objective_fn f;
    void *user;
    double *x, *y;
} design;

static int eval_range(void *user, long i0, long i1)
{
    const design *d = user;
    int k = d->k;
    double a[MAX_INPUTS], b[MAX_INPUTS], pt[MAX_INPUTS];
    for (long i = i0; i < i1; i++) {
        rg_rng rng;
        rg_rng_seed(&rng, rg_stream_seed(d->seed, (uint64_t)(d->j0 + i)));
        d->draw(d->user, &rng, a);
        d->draw(d->user, &rng, b);
        size_t base = (size_t)i * (size_t)(k + 2);
        for (int blk = 0; blk < k + 2; blk++) {
            const double *point = a;
            if (blk == 1) {
                point = b;
            } else if (blk >= 2) {
                memcpy(pt, a, (size_t)k * sizeof *pt);
                pt[blk - 2] = b[blk - 2];
                point = pt;
            }
            if (d->x)
                memcpy(d->x + (base + (size_t)blk) * (size_t)k, point, (size_t)k * sizeof *point);
            d->y[base + (size_t)blk] = d->f(d->user, point);
        }
    }
    return RG_OK;
}

int rg_saltelli_evaluate(int k, long j0, long j1, uint64_t seed, int threads, rg_draw_fn draw,
                         rg_objective_fn f, void *user, double *x, double *y)
{
    if (k < 1 || k > MAX_INPUTS || j0 < 0 || j1 < j0 || !draw || !f || !y || threads < 1 ||
        threads > RG_ANALYSIS_MAX_THREADS)
        return RG_EINVAL;
    design d = {k, j0, seed, draw, f, user, x, y};
    return rg_parallel_for(j1 - j0, threads, eval_range, &d);
}
