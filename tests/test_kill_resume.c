/* Durability of train's run directory under SIGKILL.
 *
 * train_survives_four_sigkills_and_resumes_bit_identical: an uninterrupted reference run, then
 * the same run killed with SIGKILL at pseudo-random points (a fixed seed): once a few ms after
 * the start, then three times at points of its progress (a fraction of the reference's
 * progress.csv, plus a random part of a checkpoint interval), resumed in between. After every kill each
 * file present is whole: policy.json parses and is a checkpoint (its rows are in progress.csv),
 * progress.csv is a byte prefix of the reference's (so whole lines only), schedules.json and
 * summary.json are absent or equal the reference's. A kill before the first checkpoint leaves
 * no policy.json, and the run starts again. The last `train --resume` finishes the run: no
 * temporary file is left, and every file is byte-identical to the reference's.
 * A kill during a write leaves a "NAME.tmp.XXXXXX"; the resume removes it.
 *
 * train_resume_removes_stale_temporary_files: a run stopped at a checkpoint (through the API,
 * deterministically) with "*.tmp.*" files planted as a kill during a write leaves them; the
 * resumed run must finish with none left, identical to an uninterrupted run. */
#include <dirent.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "rocketgym/rocketgym.h"
#include "testutil.h"

#define TRAIN RG_BIN_DIR "/train"
#define EPISODES "30000"
#define EVAL_EVERY "300"
#define EVAL_EPISODES "10"
#define SEED "5"

static const char *const run_files[] = {"policy.json", "progress.csv", "schedules.json", "summary.json"};

/* ---- helpers ---- */

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Number of "*.tmp.*" entries in dir. */
static int temp_files(const char *dir)
{
    DIR *d = opendir(dir);
    int n = 0;
    struct dirent *e;
    while (d && (e = readdir(d)))
        n += strstr(e->d_name, ".tmp.") != NULL;
    if (d)
        closedir(d);
    return n;
}

/* Where train's stdout and stderr go: LOG_DIR/train.stdout and LOG_DIR/train.stderr. */
static void capture_of(char *buf, size_t len, const char *log_dir) { snprintf(buf, len, "%s/train", log_dir); }

/* Starts train with args (NULL-terminated), stdout and stderr to files in log_dir. */
static pid_t spawn_train(const char *log_dir, const char *const *args)
{
    char capture[1200];
    capture_of(capture, sizeof capture, log_dir);
    return tu_spawn(TRAIN, args, capture);
}

/* Waits for pid, started by spawn_train in log_dir; returns its exit status, or -signal. */
static int wait_for(pid_t pid, const char *log_dir)
{
    char capture[1200];
    capture_of(capture, sizeof capture, log_dir);
    tu_result r = tu_wait(pid, capture);
    int rc = r.signal ? -r.signal : r.status;
    tu_result_free(&r);
    return rc;
}

static void run_train_ok(const char *log_dir, const char *const *args)
{
    char capture[1200];
    capture_of(capture, sizeof capture, log_dir);
    tu_result r = tu_run(TRAIN, args, capture);
    int rc = r.signal ? -r.signal : r.status;
    if (rc != 0)
        fail_msg("train exited with %d: %s", rc, r.err);
    tu_result_free(&r);
}

static void assert_same_file(const char *a_dir, const char *b_dir, const char *name)
{
    char pa[1300], pb[1300];
    size_t na = 0, nb = 0;
    snprintf(pa, sizeof pa, "%s/%s", a_dir, name);
    snprintf(pb, sizeof pb, "%s/%s", b_dir, name);
    char *a = tu_read_file(pa, &na), *b = tu_read_file(pb, &nb);
    if (!a || !b)
        fail_msg("%s is missing", !a ? pa : pb);
    if (na != nb || memcmp(a, b, na) != 0)
        fail_msg("%s differs from the uninterrupted run's (%zu vs %zu bytes)", pb, nb, na);
    free(a);
    free(b);
}

/* Names of the "*.tmp.*" entries of dir, one per line, into buf. */
static void temp_names(const char *dir, char *buf, size_t len)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    size_t used = 0;
    buf[0] = '\0';
    while (d && (e = readdir(d)))
        if (strstr(e->d_name, ".tmp.") && used + strlen(e->d_name) + 2 < len)
            used += (size_t)snprintf(buf + used, len - used, "%s\n", e->d_name);
    if (d)
        closedir(d);
}

/* The whole run directory equals the reference: the four files byte for byte, the lock file,
 * nothing else, no temporary file. Temporary files that were there before the resume (named in `before`) and
 * survived it are counted and returned (the callers require none); any other entry fails. */
static int assert_same_run(const char *ref, const char *dir, const char *before)
{
    for (size_t k = 0; k < sizeof run_files / sizeof run_files[0]; k++)
        assert_same_file(ref, dir, run_files[k]);
    DIR *d = opendir(dir);
    assert_non_null(d);
    struct dirent *e;
    int n = 0, stale = 0;
    while ((e = readdir(d)))
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) {
            char line[300];
            snprintf(line, sizeof line, "%s\n", e->d_name);
            if (strstr(e->d_name, ".tmp.") && before && strstr(before, line)) {
                stale++;
                continue;
            }
            n++;
            if (strstr(e->d_name, ".tmp."))
                fail_msg("%s/%s: the resumed run left a temporary file", dir, e->d_name);
        }
    closedir(d);
    char lock[1300];
    snprintf(lock, sizeof lock, "%s/.lock", dir);
    if (n != 5 || !tu_exists(lock))
        fail_msg("%s holds %d entries, expected the 4 run files and .lock", dir, n);
    if (stale)
        print_message("%d stale temporary file(s) from before the resume survived it in %s "
                      "(a resume must remove the NAME.tmp.XXXXXX a kill during a write left)\n",
                      stale, dir);
    return stale;
}

/* Checks a killed run directory against the reference run. Returns 1 when it holds a
 * checkpoint (policy.json), 0 when it holds none. */
static int check_killed_dir(const char *ref, const char *dir, int *temps)
{
    char path[1300], rpath[1300];
    size_t n = 0, rn = 0;
    *temps = temp_files(dir);
    // progress.csv: a prefix of the reference's (rows are appended as they come; a kill may cut
    // the last one, past the checkpoint, which a resume cuts off).
    snprintf(path, sizeof path, "%s/progress.csv", dir);
    snprintf(rpath, sizeof rpath, "%s/progress.csv", ref);
    char *csv = tu_read_file(path, &n), *rcsv = tu_read_file(rpath, &rn);
    size_t csv_len = n;
    assert_non_null(rcsv);
    if (csv && (n > rn || memcmp(csv, rcsv, n) != 0))
        fail_msg("%s (%zu bytes) is not a prefix of the uninterrupted run's", path, n);
    free(rcsv);
    // policy.json: whole JSON, a checkpoint whose rows progress.csv holds, in whole lines.
    snprintf(path, sizeof path, "%s/policy.json", dir);
    char *pol = tu_read_file(path, &n);
    int checkpoint = pol != NULL;
    if (pol) {
        cJSON *j = cJSON_ParseWithLength(pol, n);
        if (!j)
            fail_msg("%s does not parse", path);
        const cJSON *t = cJSON_GetObjectItemCaseSensitive(j, "trainer");
        double rows = cJSON_GetNumberValue(cJSON_GetObjectItemCaseSensitive(t, "rows"));
        double bytes = cJSON_GetNumberValue(cJSON_GetObjectItemCaseSensitive(t, "progress_bytes"));
        long lines = 0;
        for (size_t i = 0; csv && i < (size_t)bytes && i < csv_len; i++)
            lines += csv[i] == '\n';
        if (!csv || !(bytes >= 1) || bytes > (double)csv_len || csv[(size_t)bytes - 1] != '\n' ||
            rows != (double)(lines - 1))
            fail_msg("%s: %g rows in %g bytes, but progress.csv has %ld lines in them (%zu bytes)", path, rows, bytes,
                     lines, csv_len);
        cJSON_Delete(j);
    }
    free(pol);
    free(csv);
    // The final outputs: absent, or whole and final.
    for (int k = 2; k < 4; k++) {
        snprintf(path, sizeof path, "%s/%s", dir, run_files[k]);
        if (tu_exists(path))
            assert_same_file(ref, dir, run_files[k]);
    }
    return checkpoint;
}

/* Directories removed at exit, also after a failure or skip (which leave the test early). */
static char cleanup_dirs[4][1024];

static void cleanup(void)
{
    for (int i = 0; i < 4; i++)
        if (cleanup_dirs[i][0])
            tu_remove_tree(cleanup_dirs[i]);
}

static void atexit_remove(const char *dir)
{
    static int registered;
    if (!registered)
        atexit(cleanup), registered = 1;
    for (int i = 0; i < 4; i++)
        if (!cleanup_dirs[i][0]) {
            snprintf(cleanup_dirs[i], sizeof cleanup_dirs[i], "%s", dir);
            return;
        }
    tu_remove_tree(dir);
}

/* ---- tests ---- */

static void train_survives_four_sigkills_and_resumes_bit_identical(void **state)
{
    (void)state;
    char tmp[1024], ref[1100], dir[1100];
    tu_tmpdir(tmp, sizeof tmp, "kill-resume");
    snprintf(ref, sizeof ref, "%s/ref", tmp);
    snprintf(dir, sizeof dir, "%s/run", tmp);
    const char *fresh_ref[] = {"--episodes", EPISODES, "--eval-every", EVAL_EVERY, "--eval-episodes", EVAL_EPISODES,
                               "--seed",     SEED,     "--out",        ref,        "--quiet",         NULL};
    const char *fresh[] = {"--episodes", EPISODES, "--eval-every", EVAL_EVERY, "--eval-episodes", EVAL_EPISODES,
                           "--seed",     SEED,     "--out",        dir,        "--quiet",         NULL};
    const char *resume[] = {"--resume", dir, "--quiet", NULL};

    double t0 = now();
    run_train_ok(tmp, fresh_ref);
    double full = now() - t0;

    // Kill points, from a fixed seed. Kill 0 comes a few ms after the start, before the first
    // checkpoint as a rule. Kills 1-3 are points of the run's progress, not times, so that a slow
    // or loaded machine moves them not: wait until progress.csv holds a fraction f of the
    // reference's bytes (f in [0.05, 0.3), [0.35, 0.6), [0.65, 0.9)), then a further random
    // 0 to 1.5 checkpoint intervals (of wall time), so a kill lands anywhere in the cycle of
    // training, evaluating and writing.
    rg_rng rng;
    rg_rng_seed(&rng, 20240601);
    char csv_path[1200], ref_csv[1200];
    snprintf(csv_path, sizeof csv_path, "%s/progress.csv", dir);
    snprintf(ref_csv, sizeof ref_csv, "%s/progress.csv", ref);
    struct stat rst;
    assert_int_equal(stat(ref_csv, &rst), 0);
    const double interval = full * 300.0 / 30000.0; // s of wall time per checkpoint
    int kills = 0, temps_seen = 0, checkpoints = 0;
    for (int k = 0; k < 4; k++) {
        int ignored, have = tu_exists(dir) && check_killed_dir(ref, dir, &ignored) == 1;
        double frac = k == 0 ? 0 : 0.05 + 0.3 * (k - 1) + 0.25 * rg_rng_uniform(&rng);
        double extra = k == 0 ? 1e-3 + 4e-3 * rg_rng_uniform(&rng) : 1.5 * interval * rg_rng_uniform(&rng);
        pid_t pid = spawn_train(tmp, have ? resume : fresh);
        int rc = 1, st;
        double t_start = now();
        while (k > 0 && rc) { // until progress.csv reaches frac, or the run ends
            struct stat cst;
            if (stat(csv_path, &cst) == 0 && (double)cst.st_size >= frac * (double)rst.st_size)
                break;
            pid_t w = waitpid(pid, &st, WNOHANG);
            if (w == pid) {
                rc = WIFSIGNALED(st) ? -WTERMSIG(st) : WEXITSTATUS(st);
                fail_msg("train (%s) exited with %d before reaching %.2f of the run", have ? "resume" : "fresh", rc,
                         frac);
            }
            if (now() - t_start > 100 * full + 10)
                fail_msg("train made no progress to %.2f of the run", frac);
            struct timespec nap = {0, 200000};
            nanosleep(&nap, NULL);
        }
        struct timespec nap = {(time_t)extra, (long)(1e9 * (extra - (double)(time_t)extra))};
        nanosleep(&nap, NULL);
        kill(pid, SIGKILL);
        rc = wait_for(pid, tmp);
        if (rc == -SIGKILL)
            kills++;
        else if (rc != 0)
            fail_msg("train (%s) exited with %d before the kill", have ? "resume" : "fresh", rc);
        int temps = 0;
        int ck = check_killed_dir(ref, dir, &temps);
        checkpoints += ck;
        temps_seen += temps;
        print_message("kill %d at %.2f of the run + %.1f ms: %s, %s, %d temporary file(s)\n", k, frac, 1e3 * extra,
                      rc == -SIGKILL ? "killed" : "had already finished", ck ? "a checkpoint" : "no checkpoint", temps);
    }
    // The last resume (or, with no checkpoint yet, a fresh start) finishes the run.
    int temps = 0;
    char before[4096];
    temp_names(dir, before, sizeof before);
    run_train_ok(tmp, tu_exists(dir) && check_killed_dir(ref, dir, &temps) ? resume : fresh);
    print_message("%d kills, %d left a checkpoint, %d temporary files seen after them (counted per kill)\n", kills,
                  checkpoints, temps_seen);
    assert_true(kills >= 3); // kills 1-3 come before 0.9 of the run (+ 1.5 checkpoints): it cannot finish first
    if (!getenv("RG_TEST_KEEP"))
        atexit_remove(tmp);
    assert_int_equal(assert_same_run(ref, dir, before), 0); // no stale temporary file survives a resume
}

typedef struct stopper {
    int64_t after;
} stopper;

static int stop_at(void *user, const rg_train_progress *p)
{
    const stopper *s = user;
    return p->episodes_done >= s->after ? 9 : 0;
}

static void train_resume_removes_stale_temporary_files(void **state)
{
    (void)state;
    const char *agents[] = {"linear", "tabular"};
    int stale = 0;
    for (int a = 0; a < 2; a++) {
        char tmp[1024], ref[1100], dir[1100], path[1300], err[RG_ERRLEN];
        tu_tmpdir(tmp, sizeof tmp, "stale-temp");
        snprintf(ref, sizeof ref, "%s/ref", tmp);
        snprintf(dir, sizeof dir, "%s/run", tmp);
        const char *fresh_ref[] = {"--agent",         agents[a], "--episodes", "6000", "--eval-every", "500",
                                   "--eval-episodes", "10",      "--seed",     "8",    "--out",        ref,
                                   "--quiet",         NULL};
        run_train_ok(tmp, fresh_ref);

        rg_model *m;
        if (rg_model_load("builtin:takeoff", &m, err, sizeof err))
            fail_msg("%s", err);
        rg_train_opts o = tu_train_opts(a ? RG_AGENT_TABULAR : RG_AGENT_LINEAR, 6000, 500, 10, 8);
        rg_trainer *t = tu_trainer(m, &o);
        stopper s = {2600};
        assert_int_equal(rg_train_run(t, dir, stop_at, &s, err, sizeof err), 9);
        rg_train_free(t);
        rg_model_free(m);
        // What a SIGKILL during a write leaves: mkstemp's "NAME.tmp.XXXXXX", partly written.
        for (size_t k = 0; k < sizeof run_files / sizeof run_files[0]; k++) {
            snprintf(path, sizeof path, "%s/%s.tmp.Ab3dE%zu", dir, run_files[k], k);
            FILE *f = fopen(path, "wb");
            assert_non_null(f);
            fputs("{\"format\": \"rocketgym-pol", f);
            assert_int_equal(fclose(f), 0);
        }
        int temps = 0;
        assert_int_equal(check_killed_dir(ref, dir, &temps), 1);
        assert_int_equal(temps, 4);
        char before[4096];
        temp_names(dir, before, sizeof before);
        const char *resume[] = {"--resume", dir, "--quiet", NULL};
        run_train_ok(tmp, resume);
        atexit_remove(tmp);
        stale += assert_same_run(ref, dir, before);
    }
    assert_int_equal(stale, 0);
}

typedef struct remover {
    const char *dir;
    int replace, done;
} remover;

/* At the first progress report, removes DIR/progress.csv, or replaces it by a copy. */
static int remove_progress(void *user, const rg_train_progress *p)
{
    remover *r = user;
    (void)p;
    if (r->done++)
        return 0;
    char path[1300], copy[1400];
    snprintf(path, sizeof path, "%s/progress.csv", r->dir);
    snprintf(copy, sizeof copy, "%s/copy.csv", r->dir);
    if (r->replace) {
        size_t n;
        char *text = tu_read_file(path, &n);
        assert_non_null(text);
        tu_write_file(copy, text, n);
        free(text);
        assert_int_equal(rename(copy, path), 0);
    } else {
        assert_int_equal(unlink(path), 0);
    }
    return 0;
}

/* progress.csv removed (or replaced) under a running train: the next checkpoint stops the run
 * with RG_EIO naming the file, instead of counting rows no file holds; with --eval-every 0, before
 * the final files are written. */
static void train_stops_when_progress_csv_is_removed_or_replaced_under_it(void **state)
{
    (void)state;
    for (int k = 0; k < 3; k++) {
        const int replace = k == 1, every = k == 2 ? 0 : 500;
        char tmp[1024], dir[1100], err[RG_ERRLEN], want[1300], summary[1200];
        tu_tmpdir(tmp, sizeof tmp, "progress-gone");
        snprintf(dir, sizeof dir, "%s/run", tmp);
        snprintf(summary, sizeof summary, "%s/summary.json", dir);
        rg_model *m = tu_load_model("builtin:takeoff");
        rg_train_opts o = tu_train_opts(RG_AGENT_LINEAR, 6000, every, 10, 8);
        rg_trainer *t = tu_trainer(m, &o);
        remover r = {dir, replace, 0};
        int rc = rg_train_run(t, dir, remove_progress, &r, err, sizeof err), finals = tu_exists(summary);
        rg_train_free(t);
        rg_model_free(m);
        tu_remove_tree(tmp);
        snprintf(want, sizeof want, "%s/progress.csv: was removed or replaced during the run", dir);
        TU_CHECK(rc == RG_EIO && strstr(err, want) == err && !finals, "%s, --eval-every %d: rc %d, '%s'%s",
                 replace ? "replaced" : "removed", every, rc, rc ? err : "", finals ? ", summary.json written" : "");
    }
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(train_survives_four_sigkills_and_resumes_bit_identical),
    cmocka_unit_test(train_resume_removes_stale_temporary_files),
    cmocka_unit_test(train_stops_when_progress_csv_is_removed_or_replaced_under_it),
};

RG_TEST_MAIN(tests)
