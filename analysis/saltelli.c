/* The Saltelli design: per sample j two independent points a, b and the k hybrids AB_i. */
#include <stdlib.h>
#include <string.h>

#include "parallel.h"
#include "progress.h"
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
    int64_t j0, total;
    uint64_t seed;
    rg_draw_fn draw;
    rg_objective_fn f;        // one point at a time, or
    rg_objective_batch_fn fb; // points in groups
    void *user;
    double *x, *y;
    rg_progress_fn progress;
    void *puser;
    rg_progress told; // samples evaluated
} design;

/* Writes the k + 2 points of sample j (a, b, then the AB_i) into pts (k + 2) x k. */
static void sample_points(const design *d, int64_t j, double *pts)
{
    int k = d->k;
    rg_rng rng;
    rg_rng_seed(&rng, rg_stream_seed(d->seed, (uint64_t)j));
    d->draw(d->user, &rng, pts);
    d->draw(d->user, &rng, pts + k);
    for (int i = 0; i < k; i++) {
        double *pt = pts + (size_t)(2 + i) * (size_t)k;
        memcpy(pt, pts, (size_t)k * sizeof *pt);
        pt[i] = pts[k + i];
    }
}

static int eval_range(void *user, int64_t i0, int64_t i1)
{
    design *d = user;
    const size_t k = (size_t)d->k, per = k + 2;
    const int64_t group = (int64_t)(RG_SALTELLI_GROUP / per > 0 ? RG_SALTELLI_GROUP / per : 1);
    double *own = d->x ? NULL : malloc((size_t)group * per * k * sizeof *own);
    if (!d->x && !own)
        return RG_ENOMEM;
    int rc = RG_OK;
    for (int64_t g0 = i0; !rc && g0 < i1; g0 += group) {
        int64_t g1 = i1 - g0 < group ? i1 : g0 + group;
        double *pts = d->x ? d->x + (size_t)g0 * per * k : own;
        for (int64_t i = g0; i < g1; i++)
            sample_points(d, d->j0 + i, pts + (size_t)(i - g0) * per * k);
        size_t npts = (size_t)(g1 - g0) * per;
        double *y = d->y + (size_t)g0 * per;
        if (d->fb)
            rc = d->fb(d->user, (int64_t)npts, pts, y);
        else
            for (size_t q = 0; q < npts; q++)
                y[q] = d->f(d->user, pts + q * k);
        if (!rc)
            rg_progress_add(&d->told, g1 - g0);
    }
    free(own);
    return rc;
}

static int evaluate(design *d, int64_t j1, int threads)
{
    if (d->k < 1 || d->k > MAX_INPUTS || d->j0 < 0 || j1 < d->j0 || !d->draw || !(d->f || d->fb) || !d->y ||
        threads < 1 || threads > RG_MAX_THREADS)
        return RG_EINVAL;
    d->total = j1 - d->j0;
    if (rg_progress_start(&d->told, d->progress, d->puser, "samples", d->total))
        return RG_ETHREAD;
    int rc = rg_parallel_for(d->total, threads, eval_range, d);
    rg_progress_end(&d->told, rc == RG_OK);
    return rc;
}

int rg_saltelli_evaluate(int k, int64_t j0, int64_t j1, uint64_t seed, int threads, rg_draw_fn draw, rg_objective_fn f,
                         void *user, double *x, double *y)
{
    design d = {.k = k, .j0 = j0, .seed = seed, .draw = draw, .f = f, .user = user, .x = x, .y = y};
    return f ? evaluate(&d, j1, threads) : RG_EINVAL;
}

int rg_saltelli_evaluate_batch(int k, int64_t j0, int64_t j1, uint64_t seed, int threads, rg_draw_fn draw,
                               rg_objective_batch_fn f, void *user, rg_progress_fn progress, void *puser, double *x,
                               double *y)
{
    design d = {.k = k,
                .j0 = j0,
                .seed = seed,
                .draw = draw,
                .fb = f,
                .user = user,
                .x = x,
                .y = y,
                .progress = progress,
                .puser = puser};
    return f ? evaluate(&d, j1, threads) : RG_EINVAL;
}
