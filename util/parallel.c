/* A fork-join loop over [0, n) on the project's one thread pool (util/pool.h). */
#include <stdlib.h>

#include "parallel.h"
#include "pool.h"
#include "rocketgym/error.h"
#include "rocketgym/vec.h"

typedef struct loop {
    rg_range_fn fn;
    void *user;
    int64_t n;
    int *rc; // per part
} loop;

/* Part k of parts: the k-th contiguous chunk of [0, n), sizes differing by at most one. */
static void run_part(void *ctx, int k, int parts)
{
    loop *l = ctx;
    int64_t q = l->n / parts, r = l->n % parts;
    int64_t i0 = q * k + (k < r ? k : r), i1 = i0 + q + (k < r);
    l->rc[k] = l->fn(l->user, i0, i1);
}

int rg_parallel_for(int64_t n, int threads, rg_range_fn fn, void *user)
{
    if (n <= 0)
        return RG_OK;
    if (threads < 1 || threads > RG_MAX_THREADS)
        return RG_EINVAL;
    if ((int64_t)threads > n)
        threads = (int)n;
    if (threads == 1)
        return fn(user, 0, n);
    loop l = {fn, user, n, calloc((size_t)threads, sizeof(int))};
    if (!l.rc)
        return RG_ENOMEM;
    rg_pool pool;
    int rc = rg_pool_init(&pool, threads);
    if (rc == RG_OK) {
        rg_pool_run(&pool, run_part, &l);
        rg_pool_free(&pool);
        for (int k = 0; k < threads && rc == RG_OK; k++)
            rc = l.rc[k];
    }
    free(l.rc);
    return rc;
}
