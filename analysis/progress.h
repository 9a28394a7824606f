/* Internal: an rg_progress_fn fed from the threads of a parallel loop, one call at a time. */
#ifndef RG_PROGRESS_H
#define RG_PROGRESS_H

#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>

#include "rocketgym/analysis.h"

typedef struct rg_progress {
    rg_progress_fn fn; // NULL: nothing is told
    void *user;
    const char *what; // the unit, as the callback sees it
    int64_t total;
    atomic_long done;
    pthread_mutex_t lock; // held while fn runs
} rg_progress;

/* Starts counting total units of what for fn (may be NULL). Returns 0 or RG_ETHREAD. */
int rg_progress_start(rg_progress *p, rg_progress_fn fn, void *user, const char *what, int64_t total);

/* Counts n more units done and tells fn, unless another thread is telling it now. Any thread. */
void rg_progress_add(rg_progress *p, int64_t n);

/* Tells fn the end (done = total, final = 1) when ok, and releases p. The calling thread. */
void rg_progress_end(rg_progress *p, int ok);

#endif
