/* Internal: a persistent pthread pool. The caller runs part 0 of each job itself; every thread,
 * the caller included, then claims the remaining parts one at a time, so a worker that the system
 * does not schedule holds nothing up: the caller runs its part instead. Waiting threads spin
 * briefly (a vector step can be a few microseconds, less than a sleep-and-wake costs), then yield
 * the core (sched_yield: on a loaded machine the thread that has the work runs sooner), then sleep
 * on a condition variable. */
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
    // The current job: its number (high 32 bits), its parts (bits 16-31) and the next part to
    // claim (low 16 bits), in one word so that a claim is one compare-and-swap of the job it saw.
    _Atomic uint64_t ticket;
    _Atomic int pending;           // parts other than 0 not finished yet
    _Atomic int sleepers;          // workers asleep on go
    _Atomic int caller_asleep;     // the caller is asleep on done
    _Atomic int quit;
    rg_pool_fn fn;                 // the current job (published by ticket)
    void *ctx;
} rg_pool;

/* Starts parts - 1 workers. Returns 0, RG_ETHREAD or RG_ENOMEM. */
int rg_pool_init(rg_pool *p, int parts);

/* Runs fn(ctx, k, parts) for every k in [0, parts) with parts = p->parts, k = 0 on the calling
 * thread, the others on any thread of the pool; returns when all are done. */
void rg_pool_run(rg_pool *p, rg_pool_fn fn, void *ctx);

/* rg_pool_run with parts in [1, p->parts] (clamped): fewer parts than threads for a small job. */
void rg_pool_run_parts(rg_pool *p, rg_pool_fn fn, void *ctx, int parts);

/* Stops and joins the workers. */
void rg_pool_free(rg_pool *p);

/* Writes the k-th of parts slices of [0, n), boundaries rounded to multiples of align. */
void rg_pool_slice(int n, int k, int parts, int align, int *lo, int *hi);

#endif
