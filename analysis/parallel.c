#include <pthread.h>
#include <stdlib.h>

#include "parallel.h"
#include "rocketgym/analysis.h"
#include "rocketgym/error.h"

typedef struct chunk {
    rg_range_fn fn;
    void *user;
    long i0, i1;
    int rc;
} chunk;

static void *run_chunk(void *arg)
{
    chunk *c = arg;
    c->rc = c->fn(c->user, c->i0, c->i1);
    return NULL;
}

int rg_parallel_for(long n, int threads, rg_range_fn fn, void *user)
{
    if (n <= 0)
        return RG_OK;
    if (threads < 1 || threads > RG_ANALYSIS_MAX_THREADS)
        return RG_EINVAL;
    if ((long)threads > n)
        threads = (int)n;
    if (threads == 1)
        return fn(user, 0, n);
    chunk *c = calloc((size_t)threads, sizeof *c);
    pthread_t *tid = calloc((size_t)threads, sizeof *tid);
    int *started = calloc((size_t)threads, sizeof *started);
    if (!c || !tid || !started) {
        free(c);
        free(tid);
        free(started);
        return RG_ENOMEM;
    }
    for (int t = 0; t < threads; t++) {
        c[t].fn = fn;
        c[t].user = user;
        long q = n / threads, r = n % threads;
        c[t].i0 = q * t + (t < r ? t : r);
        c[t].i1 = c[t].i0 + q + (t < r);
    }
    int rc = RG_OK;
    for (int t = 1; t < threads; t++) {
        if (pthread_create(&tid[t], NULL, run_chunk, &c[t]) != 0) {
            rc = RG_ETHREAD;
            break;
        }
        started[t] = 1;
    }
    if (rc == RG_OK)
        run_chunk(&c[0]);
    for (int t = 1; t < threads; t++)
        if (started[t])
            pthread_join(tid[t], NULL);
    for (int t = 0; rc == RG_OK && t < threads; t++)
        if (c[t].rc)
            rc = c[t].rc;
    free(c);
    free(tid);
    free(started);
    return rc;
}
