/* Internal: a persistent pthread pool. The caller runs part 0 of each job itself; workers run
 * the others. Between jobs workers spin briefly (a vector step can be a few microseconds, less
 * than a sleep-and-wake costs), then sleep on a condition variable. */
#ifndef RG_POOL_H
#define RG_POOL_H

#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>

typedef void (*rg_pool_fn)(void *ctx, int part, int parts);

typedef struct rg_pool {
    int parts;                     // threads, the caller included
    pthread_t *threads;            // parts - 1 workers
    pthread_mutex_t mu;            // guards the sleeping side of the handoffs
    pthread_cond_t go;
    pthread_cond_t done;
    _Atomic uint64_t generation;   // job number; a change starts the workers
    _Atomic int pending;           // workers still running the current job
    _Atomic int quit;
    rg_pool_fn fn;                 // the current job (published by generation)
    void *ctx;
} rg_pool;

/* Starts parts - 1 workers. Returns 0, RG_ETHREAD or RG_ENOMEM. */
int rg_pool_init(rg_pool *p, int parts);

/* Runs fn(ctx, k, parts) for every k in [0, parts), k = 0 on the calling thread; returns when
 * all are done. */
void rg_pool_run(rg_pool *p, rg_pool_fn fn, void *ctx);

/* Stops and joins the workers. */
void rg_pool_free(rg_pool *p);

/* Writes the k-th of parts slices of [0, n), boundaries rounded to multiples of align. */
void rg_pool_slice(int n, int k, int parts, int align, int *lo, int *hi);

#endif
