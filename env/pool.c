#include <stdlib.h>

#include "pool.h"
#include "rocketgym/error.h"

/* Polls before sleeping, about a quarter of a millisecond. */
#define RG_POOL_SPIN (1 << 13)

static inline void cpu_relax(void)
{
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
}

typedef struct worker_arg {
    rg_pool *pool;
    int part;
} worker_arg;

/* Waits for a job newer than seen (or quit); returns the new generation. */
static uint64_t wait_job(rg_pool *p, uint64_t seen)
{
    for (int i = 0; i < RG_POOL_SPIN; i++) {
        uint64_t g = atomic_load_explicit(&p->generation, memory_order_acquire);
        if (g != seen || atomic_load_explicit(&p->quit, memory_order_acquire))
            return g;
        cpu_relax();
    }
    pthread_mutex_lock(&p->mu);
    uint64_t g;
    while ((g = atomic_load_explicit(&p->generation, memory_order_acquire)) == seen &&
           !atomic_load_explicit(&p->quit, memory_order_acquire))
        pthread_cond_wait(&p->go, &p->mu);
    pthread_mutex_unlock(&p->mu);
    return g;
}

static void *worker(void *arg)
{
    worker_arg *w = arg;
    rg_pool *p = w->pool;
    int part = w->part;
    free(w);
    uint64_t seen = 0;
    for (;;) {
        seen = wait_job(p, seen);
        if (atomic_load_explicit(&p->quit, memory_order_acquire))
            break;
        p->fn(p->ctx, part, p->parts);
        if (atomic_fetch_sub_explicit(&p->pending, 1, memory_order_acq_rel) == 1) {
            pthread_mutex_lock(&p->mu); // the caller may be asleep on done
            pthread_cond_signal(&p->done);
            pthread_mutex_unlock(&p->mu);
        }
    }
    return NULL;
}

static void stop_workers(rg_pool *p, int started)
{
    pthread_mutex_lock(&p->mu);
    atomic_store_explicit(&p->quit, 1, memory_order_release);
    pthread_cond_broadcast(&p->go);
    pthread_mutex_unlock(&p->mu);
    for (int j = 0; j < started; j++)
        pthread_join(p->threads[j], NULL);
}

int rg_pool_init(rg_pool *p, int parts)
{
    p->parts = parts < 1 ? 1 : parts;
    p->threads = NULL;
    atomic_init(&p->generation, 0);
    atomic_init(&p->pending, 0);
    atomic_init(&p->quit, 0);
    p->fn = NULL;
    p->ctx = NULL;
    pthread_mutex_init(&p->mu, NULL);
    pthread_cond_init(&p->go, NULL);
    pthread_cond_init(&p->done, NULL);
    if (p->parts == 1)
        return RG_OK;
    p->threads = calloc((size_t)p->parts - 1, sizeof *p->threads);
    if (!p->threads) {
        p->parts = 1;
        return RG_ENOMEM;
    }
    for (int k = 1; k < p->parts; k++) {
        worker_arg *w = malloc(sizeof *w);
        if (w) {
            w->pool = p;
            w->part = k;
        }
        if (!w || pthread_create(&p->threads[k - 1], NULL, worker, w)) {
            free(w);
            stop_workers(p, k - 1);
            free(p->threads);
            p->threads = NULL;
            p->parts = 1;
            atomic_store(&p->quit, 0);
            return RG_ETHREAD;
        }
    }
    return RG_OK;
}

void rg_pool_run(rg_pool *p, rg_pool_fn fn, void *ctx)
{
    if (p->parts == 1) {
        fn(ctx, 0, 1);
        return;
    }
    p->fn = fn;
    p->ctx = ctx;
    atomic_store_explicit(&p->pending, p->parts - 1, memory_order_relaxed);
    atomic_fetch_add_explicit(&p->generation, 1, memory_order_release); // publishes fn, ctx, pending
    pthread_mutex_lock(&p->mu); // wakes the workers that went to sleep
    pthread_cond_broadcast(&p->go);
    pthread_mutex_unlock(&p->mu);
    fn(ctx, 0, p->parts);
    for (int i = 0; i < RG_POOL_SPIN; i++) {
        if (atomic_load_explicit(&p->pending, memory_order_acquire) == 0)
            return;
        cpu_relax();
    }
    pthread_mutex_lock(&p->mu);
    while (atomic_load_explicit(&p->pending, memory_order_acquire) > 0)
        pthread_cond_wait(&p->done, &p->mu);
    pthread_mutex_unlock(&p->mu);
}

void rg_pool_free(rg_pool *p)
{
    if (p->threads) {
        stop_workers(p, p->parts - 1);
        free(p->threads);
        p->threads = NULL;
    }
    pthread_mutex_destroy(&p->mu);
    pthread_cond_destroy(&p->go);
    pthread_cond_destroy(&p->done);
}

void rg_pool_slice(int n, int k, int parts, int align, int *lo, int *hi)
{
    long a = (long)n * k / parts, b = (long)n * (k + 1) / parts;
    a = (a + align - 1) / align * align;
    b = k == parts - 1 ? n : (b + align - 1) / align * align;
    *lo = (int)(a < n ? a : n);
    *hi = (int)(b < n ? b : n);
}
