/* Progress of a parallel loop, told to its callback one call at a time. */
#include "progress.h"
#include "rocketgym/error.h"

int rg_progress_start(rg_progress *p, rg_progress_fn fn, void *user, const char *what, int64_t total)
{
    p->fn = fn;
    p->user = user;
    p->what = what;
    p->total = total;
    atomic_init(&p->done, 0);
    return pthread_mutex_init(&p->lock, NULL) ? RG_ETHREAD : RG_OK;
}

void rg_progress_add(rg_progress *p, int64_t n)
{
    atomic_fetch_add(&p->done, n);
    if (p->fn && pthread_mutex_trylock(&p->lock) == 0) {
        // Read under the lock: a later caller never reports less than an earlier one.
        p->fn(p->user, p->what, atomic_load(&p->done), p->total, 0);
        pthread_mutex_unlock(&p->lock);
    }
}

void rg_progress_end(rg_progress *p, int ok)
{
    if (ok && p->fn)
        p->fn(p->user, p->what, p->total, p->total, 1);
    pthread_mutex_destroy(&p->lock);
}
