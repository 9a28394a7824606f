/* The thread pool (util/pool.h): every part of every job runs exactly once, part 0 on the caller,
 * on no more threads than the job asks for; a job's side work runs once, beside parts still in
 * progress, before the job returns; a held-up worker's share is run by the others; and
 * rg_pool_pace runs a recurring job on whichever of the caller alone or the threads is faster. */
#include <pthread.h>
#include <sched.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "pool.h"
#include "rocketgym/error.h"
#include "testutil.h"

enum { MAX_PARTS = 64 };

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void sleep_us(long us)
{
    struct timespec ts = {us / 1000000, us % 1000000 * 1000};
    nanosleep(&ts, NULL);
}

/* A job that counts who ran which part. */
typedef struct count_job {
    _Atomic int runs[MAX_PARTS];
    pthread_t who[MAX_PARTS];
    _Atomic int wrong_parts;
    pthread_t caller;
    _Atomic int part0_elsewhere;
    int parts;
} count_job;

static void count_part(void *ctx, int part, int parts)
{
    count_job *j = ctx;
    if (parts != j->parts || part < 0 || part >= parts) {
        atomic_fetch_add(&j->wrong_parts, 1);
        return;
    }
    atomic_fetch_add(&j->runs[part], 1);
    j->who[part] = pthread_self();
    if (part == 0 && !pthread_equal(pthread_self(), j->caller))
        atomic_fetch_add(&j->part0_elsewhere, 1);
}

static void run_and_check(rg_pool *p, int parts)
{
    count_job j;
    memset(&j, 0, sizeof j);
    j.caller = pthread_self();
    j.parts = parts;
    rg_pool_run_parts(p, count_part, &j, parts);
    TU_CHECK(atomic_load(&j.wrong_parts) == 0 && atomic_load(&j.part0_elsewhere) == 0,
             "parts %d: %d calls with a wrong part, part 0 off the caller %d times", parts, atomic_load(&j.wrong_parts),
             atomic_load(&j.part0_elsewhere));
    int threads = 0;
    for (int k = 0; k < MAX_PARTS; k++) {
        TU_CHECK(atomic_load(&j.runs[k]) == (k < parts), "parts %d: part %d ran %d times", parts, k,
                 atomic_load(&j.runs[k]));
        int first = k < parts;
        for (int i = 0; i < k && first; i++)
            first = !pthread_equal(j.who[i], j.who[k]);
        threads += first;
    }
    int most = parts < p->parts ? parts : p->parts;
    TU_CHECK(threads <= most, "parts %d: ran on %d threads, more than %d", parts, threads, most);
}

static void pool_runs_every_part_once_with_part_0_on_the_caller(void **state)
{
    (void)state;
    rg_pool p;
    assert_int_equal(rg_pool_init(&p, 4), RG_OK);
    for (int rep = 0; rep < 3000; rep++)
        run_and_check(&p, 1 + rep % 40); // fewer parts than threads, as many, and many more
    rg_pool_free(&p);
}

static void pool_finishes_jobs_after_its_workers_went_to_sleep(void **state)
{
    (void)state;
    rg_pool p;
    assert_int_equal(rg_pool_init(&p, 3), RG_OK);
    for (int rep = 0; rep < 6; rep++) {
        // Long enough for the workers to spin, yield and then sleep on the condition variable.
        sleep_us(30 * 1000);
        run_and_check(&p, 3);
        run_and_check(&p, 2);
        run_and_check(&p, 17);
    }
    rg_pool_free(&p);
}

/* A job with side work: it counts its runs, finishing after the parts it saw done. */
typedef struct side_job {
    count_job parts;
    _Atomic int side_runs;
} side_job;

static void count_side(void *ctx)
{
    side_job *j = ctx;
    sched_yield(); // late, so a job that returned before its side work ended is caught below
    atomic_fetch_add(&j->side_runs, 1);
}

/* rg_pool_run_parts_side runs the side work exactly once per job, and returns only once it is
 * done, whatever the threads and parts (one thread: after the parts). */
static void pool_runs_a_jobs_side_work_once_before_it_returns(void **state)
{
    (void)state;
    for (int threads = 1; threads <= 4; threads += 3) {
        rg_pool p;
        assert_int_equal(rg_pool_init(&p, threads), RG_OK);
        for (int rep = 0; rep < 3000; rep++) {
            static side_job j;
            memset(&j, 0, sizeof j);
            j.parts.caller = pthread_self();
            j.parts.parts = 1 + rep % 40;
            rg_pool_run_parts_side(&p, count_part, &j.parts, j.parts.parts, count_side, &j);
            TU_CHECK(atomic_load(&j.side_runs) == 1, "threads %d, parts %d: side work ran %d times", threads,
                     j.parts.parts, atomic_load(&j.side_runs));
            for (int k = 0; k < j.parts.parts; k++)
                TU_CHECK(atomic_load(&j.parts.runs[k]) == 1, "part %d ran %d times", k, atomic_load(&j.parts.runs[k]));
        }
        rg_pool_free(&p);
    }
}

/* A job whose worker's part waits for the side work: the side work runs beside a part still in
 * progress (the first thread with nothing left takes it), so the job ends without a timeout. */
typedef struct waiting_job {
    _Atomic int side_ran, timeouts;
} waiting_job;

static void part_waiting_for_side(void *ctx, int part, int parts)
{
    (void)parts;
    waiting_job *j = ctx;
    if (part == 0)
        return;
    double t0 = now_s();
    while (!atomic_load(&j->side_ran))
        if (now_s() - t0 > 5.0) {
            atomic_fetch_add(&j->timeouts, 1);
            return;
        }
}

static void mark_side(void *ctx) { atomic_store(&((waiting_job *)ctx)->side_ran, 1); }

static void pool_runs_side_work_while_parts_are_still_in_progress(void **state)
{
    (void)state;
    rg_pool p;
    assert_int_equal(rg_pool_init(&p, 2), RG_OK);
    for (int rep = 0; rep < 200; rep++) {
        waiting_job j = {0, 0};
        rg_pool_run_parts_side(&p, part_waiting_for_side, &j, 2, mark_side, &j);
        TU_CHECK(atomic_load(&j.side_ran) == 1 && atomic_load(&j.timeouts) == 0, "rep %d: side %d, timeouts %d", rep,
                 atomic_load(&j.side_ran), atomic_load(&j.timeouts));
    }
    rg_pool_free(&p);
}

/* A job whose first part off the caller waits until every other part is done: the caller must
 * run the rest of that worker's share. Part 0 waits until the worker has started, so it has. */
typedef struct held_job {
    pthread_t caller;
    _Atomic int runs[MAX_PARTS];
    _Atomic int done, worker_parts, started, timeouts;
    int parts;
} held_job;

/* Waits (5 s at most) until *flag reaches at least value; counts a timeout in j. */
static void wait_for(held_job *j, _Atomic int *flag, int value)
{
    double t0 = now_s();
    while (atomic_load(flag) < value) {
        if (now_s() - t0 > 5) {
            atomic_fetch_add(&j->timeouts, 1);
            return;
        }
        sched_yield();
    }
}

static void held_part(void *ctx, int part, int parts)
{
    held_job *j = ctx;
    (void)parts;
    if (part == 0) {
        wait_for(j, &j->started, 1);
    } else if (!pthread_equal(pthread_self(), j->caller) && atomic_fetch_add(&j->worker_parts, 1) == 0) {
        atomic_store(&j->started, 1);
        wait_for(j, &j->done, j->parts - 1);
    }
    atomic_fetch_add(&j->runs[part], 1);
    atomic_fetch_add(&j->done, 1);
}

static void pool_runs_the_rest_of_a_held_up_workers_share_on_the_other_threads(void **state)
{
    (void)state;
    rg_pool p;
    assert_int_equal(rg_pool_init(&p, 2), RG_OK);
    for (int rep = 0; rep < 20; rep++) {
        held_job j;
        memset(&j, 0, sizeof j);
        j.caller = pthread_self();
        j.parts = 16;
        rg_pool_run_parts(&p, held_part, &j, j.parts);
        TU_CHECK(atomic_load(&j.timeouts) == 0, "rep %d: %d waits timed out", rep, atomic_load(&j.timeouts));
        TU_CHECK(atomic_load(&j.worker_parts) == 1, "rep %d: the held-up worker ran %d parts", rep,
                 atomic_load(&j.worker_parts));
        for (int k = 0; k < j.parts; k++)
            TU_CHECK(atomic_load(&j.runs[k]) == 1, "rep %d: part %d ran %d times", rep, k, atomic_load(&j.runs[k]));
    }
    rg_pool_free(&p);
}

/* A job of 16 parts of 20 us each (the caller alone runs them as one part of 320 us), in which
 * either the job alone or a worker's every part takes 20 ms more (a time slice of another
 * process: far more than the noise of a loaded machine). */
typedef struct paced_job {
    pthread_t caller;
    int slow_alone;
    _Atomic long bad_parts;
} paced_job;

static void spin_us(double us)
{
    double t0 = now_s();
    while (now_s() - t0 < 1e-6 * us)
        ;
}

static void paced_part(void *ctx, int part, int parts)
{
    paced_job *j = ctx;
    if (part < 0 || part >= parts || (parts != 1 && parts != 16))
        atomic_fetch_add(&j->bad_parts, 1);
    spin_us(20.0 * 16 / parts);
    if (parts == 1 ? j->slow_alone : !j->slow_alone && !pthread_equal(pthread_self(), j->caller))
        sleep_us(20000);
}

/* Runs the job paced for 1.2 s; returns the fraction of that time it ran on the threads. */
static double threaded_share(paced_job *j)
{
    rg_pool p;
    assert_int_equal(rg_pool_init(&p, 2), RG_OK);
    rg_pool_pace pace = {0};
    j->caller = pthread_self();
    double t_threads = 0, t_all = 0;
    while (t_all < 1.2) {
        int level = pace.level || !pace.hold; // what this job runs on (a new pace: the threads)
        double t0 = now_s();
        rg_pool_run_paced(&p, &pace, paced_part, j, 16, 2);
        double dt = now_s() - t0;
        t_all += dt;
        t_threads += level ? dt : 0;
    }
    rg_pool_free(&p);
    print_message("%.0f%% of the time on the threads\n", 100 * t_threads / t_all);
    TU_CHECK(atomic_load(&j->bad_parts) == 0, "%ld calls with a wrong part", atomic_load(&j->bad_parts));
    return t_threads / t_all;
}

static void pace_runs_a_job_on_the_caller_alone_when_a_worker_holds_it_up(void **state)
{
    (void)state;
    // A worker's part takes 20 ms more (a worker the system does not schedule): the time on the
    // threads is the trials' (about 15%; under valgrind, which runs one thread at a time, 35%).
    // Without the pace it would be all of it, and alternating windows would give about 90%.
    paced_job j = {.slow_alone = 0};
    double share = threaded_share(&j);
    TU_CHECK(share < 0.5, "%.0f%% of the time on the threads", 100 * share);
}

static void pace_runs_a_job_on_its_threads_when_they_are_faster(void **state)
{
    (void)state;
    // The job alone takes 20 ms more: the time alone is the trials' (about 10%).
    paced_job j = {.slow_alone = 1};
    double share = threaded_share(&j);
    TU_CHECK(share > 0.7, "only %.0f%% of the time on the threads", 100 * share);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(pool_runs_every_part_once_with_part_0_on_the_caller),
    cmocka_unit_test(pool_finishes_jobs_after_its_workers_went_to_sleep),
    cmocka_unit_test(pool_runs_the_rest_of_a_held_up_workers_share_on_the_other_threads),
    cmocka_unit_test(pool_runs_a_jobs_side_work_once_before_it_returns),
    cmocka_unit_test(pool_runs_side_work_while_parts_are_still_in_progress),
    cmocka_unit_test(pace_runs_a_job_on_the_caller_alone_when_a_worker_holds_it_up),
    cmocka_unit_test(pace_runs_a_job_on_its_threads_when_they_are_faster),
};

RG_TEST_MAIN(tests)
