/* A sensitivity study: the Saltelli design over the varied parameters, then its statistics. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "ranks.h"
#include "rocketgym/error.h"
#include "sens_internal.h"
#include "sobol.h"

static void draw(void *user, rg_rng *rng, double *x)
{
    const rg_sens *s = user;
    for (int i = 0; i < s->k; i++)
        x[i] = rg_param_sample(&s->dist[s->ids[i]], rng);
}

static void mean_std(const double *v, int64_t n, double *mean, double *std)
{
    double m = 0, ss = 0;
    for (int64_t i = 0; i < n; i++)
        m += v[i];
    m /= (double)n;
    for (int64_t i = 0; i < n; i++)
        ss += (v[i] - m) * (v[i] - m);
    *mean = m;
    *std = n > 1 ? sqrt(ss / (double)(n - 1)) : 0.0;
}

/* Fills x and y of the whole design: here, or block by block on the processes of comm. */
static int evaluate_design(const rg_sens *s, int64_t n, uint64_t seed, int threads, const rg_comm *comm,
                           rg_progress_fn progress, void *puser, rg_sens_result *out)
{
    int k = s->k;
    void *user = (void *)(uintptr_t)s; // the callbacks only read the study
    if (!comm || comm->size <= 1)
        return rg_saltelli_evaluate_batch(k, 0, n, seed, threads, draw, rg_sens_objective_batch, user, progress, puser,
                                          out->x, out->y);
    // Each process flies samples [rank * chunk, rank * chunk + chunk) and contributes a record of
    // chunk x (k + 2) flights x (k parameters + 1 height), zero-padded past n.
    const int64_t chunk = (n + comm->size - 1) / comm->size, j0 = comm->rank * chunk;
    const int64_t j1 = j0 + chunk < n ? j0 + chunk : n;
    const size_t per = (size_t)(k + 2) * (size_t)(k + 1), rec = (size_t)chunk * per;
    if (rec > (size_t)INT32_MAX)
        return RG_ELIMIT;
    double *mine = calloc(rec, sizeof *mine), *all = malloc(rec * (size_t)comm->size * sizeof *all);
    double *lx = malloc((size_t)chunk * (size_t)(k + 2) * (size_t)k * sizeof *lx);
    double *ly = malloc((size_t)chunk * (size_t)(k + 2) * sizeof *ly);
    int rc = mine && all && lx && ly ? RG_OK : RG_ENOMEM;
    if (!rc && j1 > j0)
        rc = rg_saltelli_evaluate_batch(k, j0, j1, seed, threads, draw, rg_sens_objective_batch, user, progress, puser,
                                        lx, ly);
    for (size_t f = 0; !rc && f < (size_t)(j1 > j0 ? j1 - j0 : 0) * (size_t)(k + 2); f++) {
        memcpy(mine + f * (size_t)(k + 1), lx + f * (size_t)k, (size_t)k * sizeof *lx);
        mine[f * (size_t)(k + 1) + (size_t)k] = ly[f];
    }
    if (!rc)
        rc = comm->allgather(comm->ctx, mine, (int)rec, all);
    for (size_t f = 0; !rc && f < (size_t)n * (size_t)(k + 2); f++) { // rank-major = sample order
        memcpy(out->x + f * (size_t)k, all + f * (size_t)(k + 1), (size_t)k * sizeof *lx);
        out->y[f] = all[f * (size_t)(k + 1) + (size_t)k];
    }
    free(mine);
    free(all);
    free(lx);
    free(ly);
    return rc;
}

int rg_sens_run(const rg_sens *s, int64_t n, uint64_t seed, const rg_sens_opts *opts, rg_sens_result *out)
{
    const rg_sens_opts defaults = RG_SENS_OPTS_INIT;
    const rg_sens_opts *o = opts ? opts : &defaults;
    if (o->size != sizeof *o)
        return RG_EINVAL;
    const int threads = o->threads;
    const rg_comm *comm = o->comm;
    rg_progress_fn progress = o->progress;
    void *puser = o->user;
    if (!s || !out || n < 1 || n > RG_MAX_SAMPLES || threads < 1 || threads > RG_MAX_THREADS)
        return RG_EINVAL;
    memset(out, 0, sizeof *out);
    int k = s->k;
    size_t flights = (size_t)n * (size_t)(k + 2);
    out->k = k;
    out->n = n;
    out->seed = seed;
    out->x = malloc(flights * (size_t)k * sizeof *out->x);
    out->y = malloc(flights * sizeof *out->y);
    double *col = malloc(2 * (size_t)n * sizeof *col);
    double *ys = malloc(2 * (size_t)n * sizeof *ys);
    double *ry = malloc(2 * (size_t)n * sizeof *ry), *rx = malloc(2 * (size_t)n * sizeof *rx);
    int rc = RG_ENOMEM;
    if (!out->x || !out->y || !col || !ys || !ry || !rx)
        goto fail;
    if ((rc = evaluate_design(s, n, seed, threads, comm, progress, puser, out)))
        goto fail;
    if (n >= 2 &&
        (rc = rg_sobol_indices_progress(k, n, out->y, s->bootstrap, 0.95, seed, threads, progress, puser, out->index)))
        goto fail;
    if (n < 2)
        for (int i = 0; i < k; i++)
            out->index[i] = (rg_sobol_index){NAN, NAN, NAN, NAN, NAN, NAN};
    // The 2n independent draws: blocks A and B of every sample.
    for (int64_t j = 0; j < n; j++)
        for (int b = 0; b < 2; b++)
            ys[2 * j + b] = out->y[(size_t)j * (size_t)(k + 2) + (size_t)b];
    mean_std(ys, 2 * n, &out->y_mean, &out->y_std);
    out->y_min = INFINITY;
    out->y_max = -INFINITY;
    for (int64_t i = 0; i < 2 * n; i++) {
        out->y_min = fmin(out->y_min, ys[i]);
        out->y_max = fmax(out->y_max, ys[i]);
    }
    int ranked = 1;
    for (int64_t i = 0; i < 2 * n; i++)
        ranked &= !isnan(ys[i]);
    if (ranked && (rc = rg_avg_ranks(ys, 2 * n, ry)))
        goto fail;
    for (int i = 0; i < k; i++) {
        for (int64_t j = 0; j < n; j++)
            for (int b = 0; b < 2; b++)
                col[2 * j + b] = out->x[((size_t)j * (size_t)(k + 2) + (size_t)b) * (size_t)k + (size_t)i];
        mean_std(col, 2 * n, &out->mean[i], &out->std[i]);
        // Spearman's rho: Pearson's correlation of the ranks (the objective's ranked once).
        if (!ranked)
            out->spearman[i] = NAN;
        else if ((rc = rg_avg_ranks(col, 2 * n, rx)))
            goto fail;
        else
            out->spearman[i] = rg_pearson(rx, ry, 2 * n);
    }
    out->best = 0;
    for (size_t f = 1; f < flights; f++)
        if (out->y[f] > out->y[out->best] || (isnan(out->y[out->best]) && !isnan(out->y[f])))
            out->best = (int64_t)f;
    free(col);
    free(ys);
    free(rx);
    free(ry);
    return RG_OK;
fail:
    free(col);
    free(ys);
    free(rx);
    free(ry);
    rg_sens_result_free(out);
    return rc;
}

void rg_sens_result_free(rg_sens_result *r)
{
    if (!r)
        return;
    free(r->x);
    free(r->y);
    memset(r, 0, sizeof *r);
}
