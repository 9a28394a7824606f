/* Internal: a persistent pthread pool. A job of P parts on T threads gives every thread, the
 * caller included, a share of about P / T consecutive parts; a thread runs its own share front to
 * back, then takes parts from the back of the other shares. So when all threads run, each runs
 * the same parts job after job (its cache keeps its data), and a thread that the system does not
 * schedule holds up at most the one part it has started: the others run the rest of its share.
 * Part 0 always runs on the caller. Waiting threads spin briefly (a vector step can be a few
 * microseconds, less than a sleep-and-wake costs), then yield the core (sched_yield: on a loaded
 * machine the thread that has the work runs sooner), then sleep on a condition variable.
 *
 * A part in progress on a thread the system has parked cannot be taken over, so on a machine
 * whose other cores are busy more threads can be slower than one. rg_pool_run_paced measures
 * both and runs a recurring job on the faster (rg_pool_pace). */
#ifndef RG_POOL_H
#define RG_POOL_H

#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>

typedef void (*rg_pool_fn)(void *ctx, int part, int parts);

/* The parts of one thread's share of the current job: its number (high 32 bits), the end of the
 * share (bits 16-31) and its next part (low 16 bits), in one word so that a claim is one
 * compare-and-swap of the job it saw. Alone on its cache line. */
typedef struct rg_pool_share {
    _Alignas(64) _Atomic uint64_t word;
} rg_pool_share;

typedef struct rg_pool {
    int parts;             // threads, the caller included
    pthread_t *threads;    // parts - 1 workers
    rg_pool_share *shares; // [parts]: share k is thread k's (0: the caller's)
    pthread_mutex_t mu;    // guards the sleeping side of the handoffs
    pthread_cond_t go;
    pthread_cond_t done;
    // The current job: its number (high 32 bits), its threads (bits 16-31) and parts (low 16
    // bits). Storing it publishes the job (fn, ctx, shares, pending).
    _Atomic uint64_t ticket;
    _Atomic int pending;       // parts not finished yet
    _Atomic int sleepers;      // workers asleep on go
    _Atomic int caller_asleep; // the caller is asleep on done
    _Atomic int quit;
    rg_pool_fn fn; // the current job (published by ticket)
    void *ctx;
    void (*side)(void *ctx); // its side work, or NULL (published by ticket)
    void *side_ctx;
    // RG_POOL_SIDE | the job's number while its side work is not taken yet, else 0: taken by
    // one compare-and-swap of the job the taker saw (a worker late for a job takes nothing of
    // the next one's).
    _Atomic uint64_t side_job;
} rg_pool;

/* The flag of rg_pool.side_job that tells a job number from "none". */
#define RG_POOL_SIDE (UINT64_C(1) << 32)

/* Largest number of parts of one job. */
#define RG_POOL_MAX_PARTS 0xffff

/* Starts parts - 1 workers. Returns 0, RG_ETHREAD or RG_ENOMEM. */
int rg_pool_init(rg_pool *p, int parts);

/* Runs fn(ctx, k, parts) for every k in [0, parts) with parts = p->parts, k = 0 on the calling
 * thread, the others on any thread of the pool; returns when all are done. */
void rg_pool_run(rg_pool *p, rg_pool_fn fn, void *ctx);

/* rg_pool_run with parts in [1, RG_POOL_MAX_PARTS] (clamped) on all the pool's threads (at most
 * parts): more parts than threads balance the threads, fewer leave some threads out. */
void rg_pool_run_parts(rg_pool *p, rg_pool_fn fn, void *ctx, int parts);

/* rg_pool_run_parts that also runs side(side_ctx) once (side may be NULL): on the first thread to
 * find no part left to take, so in time it would spend waiting for the others' parts (on one
 * thread: after the parts). It runs beside parts still in progress, so it must not touch what
 * they touch. Returns when the parts and side are all done. */
void rg_pool_run_parts_side(rg_pool *p, rg_pool_fn fn, void *ctx, int parts, void (*side)(void *), void *side_ctx);

/* Stops and joins the workers. */
void rg_pool_free(rg_pool *p);

/* Returns how many parts to cut n >= 1 items into: one per per_part items (rounded up), but no
 * more than per_thread for each of threads threads. */
int rg_pool_parts(int n, int per_part, int per_thread, int threads);

/* Writes the k-th of parts slices of [0, n), boundaries rounded to multiples of align. */
void rg_pool_slice(int n, int k, int parts, int align, int *lo, int *hi);

/* How a recurring job of constant size runs fastest, learned from its timing: on the caller alone
 * (level 0) or on all the threads it is given (level 1). Each level is timed over windows of
 * jobs (wall time per job); the job runs at the faster level, and the other is measured again
 * after a hold that doubles each time it loses and halves each time it wins (between
 * RG_POOL_HOLD_MIN and RG_POOL_HOLD_MAX, env/pool.c: one lucky window does not undo a run of
 * losses). The caller alone is also measured at once when the threads get slower than its last
 * figure. Zero-initialize it ({0}) for a new job; it belongs to one caller. */
typedef struct rg_pool_pace {
    int64_t ns[2]; // mean wall time of a job at each level in its last window (0: not yet measured)
    int64_t sum;   // ns, the current window's jobs so far
    int64_t next;  // ns on CLOCK_MONOTONIC: when to measure the other level again
    int64_t hold;  // ns: the wait before the next measure of the other level
    int jobs;      // jobs in the current window
    int level;     // the level running now
    int trial;     // the current window measures a level that is not the faster one
} rg_pool_pace;

/* Runs a job split into parts as the pace says: on the caller alone as fn(ctx, 0, 1), or as
 * fn(ctx, k, parts) for every k in [0, parts) on up to threads threads (clamped to the pool's);
 * so fn must give the same results for every split. Times the job and updates pace. */
void rg_pool_run_paced(rg_pool *p, rg_pool_pace *pace, rg_pool_fn fn, void *ctx, int parts, int threads);

#endif
