#include <sched.h>
#include <stdlib.h>

#include "pool.h"
#include "rocketgym/error.h"

/* A waiting thread polls this many times (about a few microseconds), then yields the core this
 * many times (each returns at once when nothing else wants the core: about a millisecond in all),
 * then sleeps. */
#define RG_POOL_SPIN (1 << 8)
#define RG_POOL_YIELDS (1 << 11)

static inline void cpu_relax(void)
{
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
}

/* Pauses the k-th time round a wait loop: spins, then yields. Returns 0 once it is time to sleep. */
static inline int backoff(int k)
{
    if (k < RG_POOL_SPIN)
        cpu_relax();
    else if (k < RG_POOL_SPIN + RG_POOL_YIELDS)
        sched_yield();
    else
        return 0;
    return 1;
}

#define TICKET_JOB(t) ((uint32_t)((t) >> 32))
#define TICKET_PARTS(t) ((int)(((t) >> 16) & 0xffffu))
#define TICKET_NEXT(t) ((int)((t) & 0xffffu))

typedef struct worker_arg {
    rg_pool *pool;
} worker_arg;

/* Claims and runs parts of the current job until none is left. */
static void run_parts(rg_pool *p)
{
    uint64_t t = atomic_load_explicit(&p->ticket, memory_order_acquire);
    while (TICKET_NEXT(t) < TICKET_PARTS(t)) {
        if (!atomic_compare_exchange_weak_explicit(&p->ticket, &t, t + 1, memory_order_acq_rel,
                                                   memory_order_acquire))
            continue; // t now holds the current word
        // The job cannot end before this part does, so fn and ctx are its own.
        p->fn(p->ctx, TICKET_NEXT(t), TICKET_PARTS(t));
        if (atomic_fetch_sub(&p->pending, 1) == 1 && atomic_load(&p->caller_asleep)) {
            pthread_mutex_lock(&p->mu);
            pthread_cond_signal(&p->done);
            pthread_mutex_unlock(&p->mu);
        }
        t = atomic_load_explicit(&p->ticket, memory_order_acquire);
    }
}

/* Waits for a job other than seen (or quit); returns its number. */
static uint32_t wait_job(rg_pool *p, uint32_t seen)
{
    for (int k = 0;; k++) {
        uint32_t j = TICKET_JOB(atomic_load_explicit(&p->ticket, memory_order_acquire));
        if (j != seen || atomic_load_explicit(&p->quit, memory_order_acquire))
            return j;
        if (!backoff(k))
            break;
    }
    pthread_mutex_lock(&p->mu);
    atomic_fetch_add(&p->sleepers, 1); // then the caller, having published, sees a sleeper
    uint32_t j;
    while ((j = TICKET_JOB(atomic_load(&p->ticket))) == seen && !atomic_load(&p->quit))
        pthread_cond_wait(&p->go, &p->mu);
    atomic_fetch_sub(&p->sleepers, 1);
    pthread_mutex_unlock(&p->mu);
    return j;
}

static void *worker(void *arg)
{
    worker_arg *w = arg;
    rg_pool *p = w->pool;
    free(w);
    uint32_t seen = 0;
    for (;;) {
        seen = wait_job(p, seen);
        if (atomic_load_explicit(&p->quit, memory_order_acquire))
            break;
        run_parts(p);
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
    p->parts = parts < 1 ? 1 : parts > 0xffff ? 0xffff : parts;
    p->threads = NULL;
    atomic_init(&p->ticket, 0);
    atomic_init(&p->pending, 0);
    atomic_init(&p->sleepers, 0);
    atomic_init(&p->caller_asleep, 0);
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
        if (w)
            w->pool = p;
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

void rg_pool_run_parts(rg_pool *p, rg_pool_fn fn, void *ctx, int parts)
{
    if (parts > p->parts)
        parts = p->parts;
    if (parts <= 1) {
        fn(ctx, 0, 1);
        return;
    }
    p->fn = fn;
    p->ctx = ctx;
    atomic_store_explicit(&p->pending, parts - 1, memory_order_relaxed);
    uint64_t job = (uint64_t)(TICKET_JOB(atomic_load_explicit(&p->ticket, memory_order_relaxed)) + 1u);
    // Publishes fn, ctx and pending with the job; part 0 is the caller's.
    atomic_store(&p->ticket, job << 32 | (uint64_t)parts << 16 | 1u);
    if (atomic_load(&p->sleepers)) { // wakes the workers that went to sleep
        pthread_mutex_lock(&p->mu);
        pthread_cond_broadcast(&p->go);
        pthread_mutex_unlock(&p->mu);
    }
    fn(ctx, 0, parts);
    run_parts(p); // the parts no worker has claimed yet
    for (int k = 0;; k++) {
        if (atomic_load_explicit(&p->pending, memory_order_acquire) == 0)
            return;
        if (!backoff(k))
            break;
    }
    pthread_mutex_lock(&p->mu);
    atomic_store(&p->caller_asleep, 1); // then the worker that finishes last sees it
    while (atomic_load(&p->pending) > 0)
        pthread_cond_wait(&p->done, &p->mu);
    atomic_store(&p->caller_asleep, 0);
    pthread_mutex_unlock(&p->mu);
}

void rg_pool_run(rg_pool *p, rg_pool_fn fn, void *ctx) { rg_pool_run_parts(p, fn, ctx, p->parts); }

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
