#include <sched.h>
#include <stdlib.h>
#include <time.h>

#include "pool.h"
#include "rocketgym/error.h"

/* A waiting thread polls this many times (about a few microseconds), then yields the core this
 * many times (each returns at once when nothing else wants the core: about a millisecond in all),
 * then sleeps. */
#define RG_POOL_SPIN (1 << 8)
#define RG_POOL_YIELDS (1 << 11)

/* rg_pool_pace: a level's window lasts at least this long (ns). On all threads it is longer: the
 * cost of a parked worker comes in rare long stalls (a time slice of the other process), which a
 * short window can miss. */
#define RG_POOL_WINDOW_ALONE INT64_C(4000000)
#define RG_POOL_WINDOW_THREADS INT64_C(16000000)
/* The hold between measures of the slower level (ns): its first and its largest value. */
#define RG_POOL_HOLD_MIN INT64_C(32000000)
#define RG_POOL_HOLD_MAX INT64_C(1024000000)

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
#define TICKET_THREADS(t) ((int)(((t) >> 16) & 0xffffu))
#define TICKET_PARTS(t) ((int)((t)&0xffffu))
#define SHARE_JOB(w) ((uint32_t)((w) >> 32))
#define SHARE_END(w) ((int)(((w) >> 16) & 0xffffu))
#define SHARE_NEXT(w) ((int)((w)&0xffffu))

typedef struct worker_arg {
    rg_pool *pool;
    int self; // its share
} worker_arg;

/* Claims a part of job t for thread self: the next of its own share, else the last of another's
 * (from the next thread's on). Returns -1 when none is left. */
static int claim(rg_pool *p, uint64_t t, int self)
{
    const uint32_t job = TICKET_JOB(t);
    const int threads = TICKET_THREADS(t);
    for (int d = 0; d < threads; d++) {
        _Atomic uint64_t *s = &p->shares[(self + d) % threads].word;
        uint64_t w = atomic_load_explicit(s, memory_order_acquire);
        while (SHARE_JOB(w) == job && SHARE_NEXT(w) < SHARE_END(w)) {
            uint64_t take = d == 0 ? w + 1 : w - (1u << 16); // the front of its own, the back of others
            if (atomic_compare_exchange_weak_explicit(s, &w, take, memory_order_acq_rel, memory_order_acquire))
                return d == 0 ? SHARE_NEXT(w) : SHARE_END(w) - 1;
        }
    }
    return -1;
}

/* Runs parts of job t for thread self until none is left, then counts them done (with done,
 * parts it ran before). */
static void run_parts(rg_pool *p, uint64_t t, int self, int done)
{
    int k;
    // Once a part is claimed, the job cannot end before it is done, so fn and ctx are its own.
    while ((k = claim(p, t, self)) >= 0) {
        p->fn(p->ctx, k, TICKET_PARTS(t));
        done++;
    }
    // Then the job's side work, if no thread has taken it (the same holds for side and side_ctx).
    uint64_t side = RG_POOL_SIDE | TICKET_JOB(t);
    if (atomic_load_explicit(&p->side_job, memory_order_relaxed) == side &&
        atomic_compare_exchange_strong(&p->side_job, &side, 0)) {
        p->side(p->side_ctx);
        done++;
    }
    if (done && atomic_fetch_sub(&p->pending, done) == done && self && atomic_load(&p->caller_asleep)) {
        pthread_mutex_lock(&p->mu);
        pthread_cond_signal(&p->done);
        pthread_mutex_unlock(&p->mu);
    }
}

/* Worker self waits for a job after seen that it takes part in (or quit); returns its ticket. */
static uint64_t wait_job(rg_pool *p, uint32_t seen, int self)
{
    uint64_t t;
    for (int k = 0;; k++) {
        t = atomic_load_explicit(&p->ticket, memory_order_acquire);
        if (atomic_load_explicit(&p->quit, memory_order_acquire))
            return t;
        if (TICKET_JOB(t) != seen) {
            if (self < TICKET_THREADS(t))
                return t;
            seen = TICKET_JOB(t); // a job without this worker
        }
        if (!backoff(k))
            break;
    }
    pthread_mutex_lock(&p->mu);
    atomic_fetch_add(&p->sleepers, 1); // then the caller, having published, sees a sleeper
    for (;;) {
        t = atomic_load(&p->ticket);
        if (atomic_load(&p->quit) || (TICKET_JOB(t) != seen && self < TICKET_THREADS(t)))
            break;
        seen = TICKET_JOB(t);
        pthread_cond_wait(&p->go, &p->mu);
    }
    atomic_fetch_sub(&p->sleepers, 1);
    pthread_mutex_unlock(&p->mu);
    return t;
}

static void *worker(void *arg)
{
    worker_arg *w = arg;
    rg_pool *p = w->pool;
    const int self = w->self;
    free(w);
    uint32_t seen = 0;
    for (;;) {
        uint64_t t = wait_job(p, seen, self);
        if (atomic_load_explicit(&p->quit, memory_order_acquire))
            break;
        seen = TICKET_JOB(t);
        run_parts(p, t, self, 0);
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
    p->parts = parts < 1 ? 1 : parts > RG_POOL_MAX_PARTS ? RG_POOL_MAX_PARTS : parts;
    p->threads = NULL;
    p->shares = NULL;
    atomic_init(&p->ticket, 0);
    atomic_init(&p->pending, 0);
    atomic_init(&p->sleepers, 0);
    atomic_init(&p->caller_asleep, 0);
    atomic_init(&p->quit, 0);
    atomic_init(&p->side_job, 0);
    p->fn = NULL;
    p->ctx = NULL;
    p->side = NULL;
    p->side_ctx = NULL;
    pthread_mutex_init(&p->mu, NULL);
    pthread_cond_init(&p->go, NULL);
    pthread_cond_init(&p->done, NULL);
    if (p->parts == 1)
        return RG_OK;
    p->threads = calloc((size_t)p->parts - 1, sizeof *p->threads);
    p->shares = aligned_alloc(_Alignof(rg_pool_share), (size_t)p->parts * sizeof *p->shares);
    if (!p->threads || !p->shares) {
        free(p->threads);
        free(p->shares);
        p->threads = NULL;
        p->shares = NULL;
        p->parts = 1;
        return RG_ENOMEM;
    }
    for (int k = 0; k < p->parts; k++)
        atomic_init(&p->shares[k].word, 0);
    for (int k = 1; k < p->parts; k++) {
        worker_arg *w = malloc(sizeof *w);
        if (w)
            *w = (worker_arg){p, k};
        if (!w || pthread_create(&p->threads[k - 1], NULL, worker, w)) {
            free(w);
            stop_workers(p, k - 1);
            free(p->threads);
            free(p->shares);
            p->threads = NULL;
            p->shares = NULL;
            p->parts = 1;
            atomic_store(&p->quit, 0);
            return RG_ETHREAD;
        }
    }
    return RG_OK;
}

/* Runs fn's parts, and side when not NULL, on threads threads, in [2, p->parts] and at most
 * parts. */
static void run_job(rg_pool *p, rg_pool_fn fn, void *ctx, int parts, int threads, void (*side)(void *), void *side_ctx)
{
    p->fn = fn;
    p->ctx = ctx;
    p->side = side;
    p->side_ctx = side_ctx;
    atomic_store_explicit(&p->pending, parts + (side != NULL), memory_order_relaxed);
    uint64_t job = (uint64_t)(TICKET_JOB(atomic_load_explicit(&p->ticket, memory_order_relaxed)) + 1u);
    atomic_store_explicit(&p->side_job, side ? RG_POOL_SIDE | (uint32_t)job : 0, memory_order_relaxed);
    for (int k = 0; k < threads; k++) { // thread k's share: parts [lo, hi), part 0 already the caller's
        int lo = (int)((long)parts * k / threads), hi = (int)((long)parts * (k + 1) / threads);
        uint64_t w = job << 32 | (uint64_t)hi << 16 | (uint64_t)(k ? lo : 1);
        atomic_store_explicit(&p->shares[k].word, w, memory_order_relaxed);
    }
    // Publishes fn, ctx, side, side_ctx, pending, side_job and the shares with the job.
    uint64_t t = job << 32 | (uint64_t)threads << 16 | (uint64_t)parts;
    atomic_store(&p->ticket, t);
    if (atomic_load(&p->sleepers)) { // wakes the workers that went to sleep
        pthread_mutex_lock(&p->mu);
        pthread_cond_broadcast(&p->go);
        pthread_mutex_unlock(&p->mu);
    }
    fn(ctx, 0, parts);
    run_parts(p, t, 0, 1); // then the caller's share and what the others have not claimed yet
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

void rg_pool_run_parts_side(rg_pool *p, rg_pool_fn fn, void *ctx, int parts, void (*side)(void *), void *side_ctx)
{
    parts = parts < 1 ? 1 : parts > RG_POOL_MAX_PARTS ? RG_POOL_MAX_PARTS : parts;
    int threads = parts < p->parts ? parts : p->parts;
    if (threads > 1) {
        run_job(p, fn, ctx, parts, threads, side, side_ctx);
        return;
    }
    for (int k = 0; k < parts; k++)
        fn(ctx, k, parts);
    if (side)
        side(side_ctx);
}

void rg_pool_run_parts(rg_pool *p, rg_pool_fn fn, void *ctx, int parts)
{
    rg_pool_run_parts_side(p, fn, ctx, parts, NULL, NULL);
}

void rg_pool_run(rg_pool *p, rg_pool_fn fn, void *ctx) { rg_pool_run_parts(p, fn, ctx, p->parts); }

void rg_pool_free(rg_pool *p)
{
    if (p->threads) {
        stop_workers(p, p->parts - 1);
        free(p->threads);
        free(p->shares);
        p->threads = NULL;
        p->shares = NULL;
    }
    pthread_mutex_destroy(&p->mu);
    pthread_cond_destroy(&p->go);
    pthread_cond_destroy(&p->done);
}

int rg_pool_parts(int n, int per_part, int per_thread, int threads)
{
    int64_t parts = ((int64_t)n + per_part - 1) / per_part, most = (int64_t)per_thread * threads;
    return (int)(parts < most ? parts : most);
}

void rg_pool_slice(int n, int k, int parts, int align, int *lo, int *hi)
{
    long a = (long)n * k / parts, b = (long)n * (k + 1) / parts;
    a = (a + align - 1) / align * align;
    b = k == parts - 1 ? n : (b + align - 1) / align * align;
    *lo = (int)(a < n ? a : n);
    *hi = (int)(b < n ? b : n);
}

static int64_t now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
}

/* Ends a window of pace at time t: records its level's figure and picks the next level. */
static void pace_window(rg_pool_pace *pc, int64_t t)
{
    int level = pc->level, other = !level;
    pc->ns[level] = pc->sum / pc->jobs;
    pc->sum = 0;
    pc->jobs = 0;
    if (pc->trial) { // the other level was measured: keep the faster
        int won = pc->ns[level] < pc->ns[other];
        pc->level = won ? level : other;
        int64_t hold = won ? pc->hold / 2 : pc->hold * 2;
        pc->hold = hold < RG_POOL_HOLD_MIN ? RG_POOL_HOLD_MIN : hold > RG_POOL_HOLD_MAX ? RG_POOL_HOLD_MAX : hold;
        pc->next = t + pc->hold;
        pc->trial = 0;
    } else if (!pc->ns[other] || t >= pc->next || (level && pc->ns[level] > pc->ns[other])) {
        // Measures the other level: the first time, when due, or at once when the threads got
        // slower than the caller alone was (measuring the caller alone is cheap; the threads on a
        // loaded machine are not, so they wait for their turn).
        pc->level = other;
        pc->trial = 1;
    }
}

void rg_pool_run_paced(rg_pool *p, rg_pool_pace *pace, rg_pool_fn fn, void *ctx, int parts, int threads)
{
    parts = parts > RG_POOL_MAX_PARTS ? RG_POOL_MAX_PARTS : parts;
    threads = threads < p->parts ? threads : p->parts;
    threads = threads < parts ? threads : parts;
    if (threads < 2) {
        fn(ctx, 0, 1);
        return;
    }
    if (!pace->hold) { // a new pace: all threads first
        pace->hold = RG_POOL_HOLD_MIN;
        pace->level = 1;
    }
    int64_t t0 = now_ns();
    if (pace->level)
        run_job(p, fn, ctx, parts, threads, NULL, NULL);
    else
        fn(ctx, 0, 1);
    int64_t t1 = now_ns();
    pace->sum += t1 - t0;
    pace->jobs++;
    if (pace->sum >= (pace->level ? RG_POOL_WINDOW_THREADS : RG_POOL_WINDOW_ALONE))
        pace_window(pace, t1);
}
