/* The tools' shared exit path (apps/cli_opts.c, apps/cli_signal.c), each tool run as a process:
 * a result written to a full stdout is an error (exit 1, the reason on stderr), and SIGINT,
 * SIGTERM or SIGHUP in the middle of writing leaves no temporary file (nor a directory the tool
 * made) and ends the tool as killed by that signal; train instead stops after its round and says
 * from which checkpoint a resume continues and how many episodes are lost. */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "testutil.h"

#define BIN RG_BIN_DIR "/"

/* ---- helpers ---- */

/* Runs tool with args (NULL-terminated, after argv[0]), stdout on /dev/full, stderr into
 * DIR/err; returns the result (out is empty). */
static tu_result run_on_full(const char *dir, const char *tool, const char *const *args)
{
    char path[1300], capture[1200], bin[1200];
    const char *argv[64];
    int n = 0;
    snprintf(bin, sizeof bin, BIN "%s", tool);
    argv[n++] = tool;
    while (args[n - 1])
        argv[n] = args[n - 1], n++;
    argv[n] = NULL;
    snprintf(capture, sizeof capture, "%s/cap", dir);
    snprintf(path, sizeof path, "%s.stderr", capture);
    int fe = open(path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    int fo = open("/dev/full", O_WRONLY | O_CLOEXEC);
    assert_true(fe >= 0 && fo >= 0);
    snprintf(path, sizeof path, "%s.stdout", capture);
    tu_write_file(path, "", 0);
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        if (dup2(fo, 1) < 0 || dup2(fe, 2) < 0)
            _exit(127);
        execv(bin, (char *const *)argv);
        _exit(127);
    }
    close(fe);
    close(fo);
    return tu_wait(pid, capture);
}

/* Seconds on the monotonic clock. */
static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void nap(void)
{
    struct timespec ts = {0, 200000};
    nanosleep(&ts, NULL);
}

/* Size of the first entry of dir whose name holds part, or -1 when there is none. */
static long long entry_size(const char *dir, const char *part)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    long long size = -1;
    while (d && size < 0 && (e = readdir(d)))
        if (strstr(e->d_name, part)) {
            char path[2400];
            struct stat st;
            snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
            size = stat(path, &st) == 0 ? (long long)st.st_size : 0;
        }
    if (d)
        closedir(d);
    return size;
}

/* Waits until dir holds an entry naming part of at least min bytes (fails the test after 60 s
 * or when pid ended first). */
static void wait_for_entry(pid_t pid, const char *dir, const char *part, long long min)
{
    double t0 = now();
    while (entry_size(dir, part) < min) {
        int st;
        if (waitpid(pid, &st, WNOHANG) == pid)
            fail_msg("the tool ended (status %d) before %s/*%s* reached %lld bytes", st, dir, part, min);
        if (now() - t0 > 60) {
            kill(pid, SIGKILL);
            fail_msg("%s/*%s* did not reach %lld bytes in 60 s", dir, part, min);
        }
        nap();
    }
}

/* Sends sig to pid and checks that it ended killed by sig, leaving dir empty. */
static void kill_and_check(pid_t pid, int sig, const char *capture, const char *dir, const char *what)
{
    assert_int_equal(kill(pid, sig), 0);
    tu_result r = tu_wait(pid, capture);
    if (r.signal != sig)
        fail_msg("%s: status %d, signal %d after signal %d; stderr: %s", what, r.status, r.signal, sig, r.err);
    tu_result_free(&r);
    if (tu_dir_entries(dir) != 0) {
        char list[4096] = "";
        DIR *d = opendir(dir);
        struct dirent *e;
        while (d && (e = readdir(d)))
            if (strlen(list) + strlen(e->d_name) + 2 < sizeof list)
                strcat(strcat(list, e->d_name), " ");
        if (d)
            closedir(d);
        fail_msg("%s: signal %d left %s", what, sig, list);
    }
}

/* ---- stdout ---- */

static void every_tool_exits_1_naming_standard_output_when_it_is_full(void **state)
{
    (void)state;
    char dir[1024], sens[1200], run[1200];
    tu_tmpdir(dir, sizeof dir, "stdout-full");
    snprintf(sens, sizeof sens, "%s/sens", dir);
    snprintf(run, sizeof run, "%s/run", dir);
    const char *const help[] = {"--help", NULL}, *const version[] = {"--version", NULL};
    const char *const sim[] = {"--situation", "1", "--json", NULL};
    const char *const sim_text[] = {"--situation", "2", NULL};
    const char *const lin[] = {"--json", NULL}, *const lin_text[] = {NULL};
    const char *const ev[] = {"--baseline", "pd", "--episodes", "5", "--json", NULL};
    const char *const ev_text[] = {"--baseline", "pd", "--episodes", "5", NULL};
    const char *const bench[] = {"--steps", "1000", "--envs", "8", "--json", NULL};
    const char *const sen[] = {"--samples", "4", "--threads", "1", "--quiet", "--out", sens, NULL};
    const char *const tr[] = {"--episodes", "1200", "--eval-episodes", "10", "--quiet", "--out", run, NULL};
    const struct {
        const char *tool;
        const char *const *args;
    } cases[] = {{"simulate", help},    {"simulate", version}, {"simulate", sim},       {"simulate", sim_text},
                 {"linearize", help},   {"linearize", lin},    {"linearize", lin_text}, {"evaluate", help},
                 {"evaluate", ev},      {"evaluate", ev_text}, {"bench", help},         {"bench", bench},
                 {"sensitivity", help}, {"sensitivity", sen},  {"train", help},         {"train", tr}};
    int failed = 0;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        tu_result r = run_on_full(dir, cases[i].tool, cases[i].args);
        char want[128];
        snprintf(want, sizeof want, "%s: standard output: write failed: No space left on device", cases[i].tool);
        if (r.signal || r.status != 1 || !strstr(r.err, want)) {
            print_message("FAIL %s %s...: status %d, signal %d, stderr: %s\n", cases[i].tool,
                          cases[i].args[0] ? cases[i].args[0] : "", r.status, r.signal, r.err);
            failed++;
        }
        tu_result_free(&r);
    }
    tu_remove_tree(dir);
    assert_int_equal(failed, 0);
}

/* ---- signals ---- */

static void simulate_killed_while_writing_leaves_no_temporary_file(void **state)
{
    (void)state;
    const int sigs[] = {SIGINT, SIGTERM, SIGHUP};
    for (size_t k = 0; k < sizeof sigs / sizeof sigs[0]; k++) {
        char tmp[1024], dir[1100], out[1200], capture[1200];
        tu_tmpdir(tmp, sizeof tmp, "sim-signal");
        snprintf(dir, sizeof dir, "%s/out", tmp);
        assert_int_equal(mkdir(dir, 0777), 0);
        snprintf(out, sizeof out, "%s/flight.csv", dir);
        snprintf(capture, sizeof capture, "%s/cap", tmp);
        // 10^7 steps: a minute or more of writing rows.
        const char *args[] = {"--situation", "2", "--duration", "1e6", "--out", out, NULL};
        pid_t pid = tu_spawn(BIN "simulate", args, capture);
        wait_for_entry(pid, dir, "flight.csv.tmp.", 1);
        kill_and_check(pid, sigs[k], capture, dir, "simulate --out");
        tu_remove_tree(tmp);
    }
}

static void evaluate_killed_while_writing_its_video_leaves_no_temporary_file(void **state)
{
    (void)state;
    char tmp[1024], dir[1100], out[1200], capture[1200];
    tu_tmpdir(tmp, sizeof tmp, "video-signal");
    snprintf(dir, sizeof dir, "%s/out", tmp);
    assert_int_equal(mkdir(dir, 0777), 0);
    snprintf(out, sizeof out, "%s/flight.gif", dir);
    snprintf(capture, sizeof capture, "%s/cap", tmp);
    const char *probe[] = {"--baseline", "pd", "--episodes", "1", "--video", out, "--video-size", "32", NULL};
    tu_result r = tu_run(BIN "evaluate", probe, capture);
    if (r.status == 2 && strstr(r.err, "no renderer")) { // a build without the renderer
        tu_result_free(&r);
        tu_remove_tree(tmp);
        skip();
    }
    assert_int_equal(r.status, 0);
    tu_result_free(&r);
    assert_int_equal(unlink(out), 0);
    // Large frames: seconds of rendering and writing.
    const char *args[] = {"--baseline", "pd", "--episodes", "1", "--video", out, "--video-size", "4096", NULL};
    pid_t pid = tu_spawn(BIN "evaluate", args, capture);
    wait_for_entry(pid, dir, "flight.gif.tmp.", 1);
    kill_and_check(pid, SIGTERM, capture, dir, "evaluate --video");
    tu_remove_tree(tmp);
}

static void sensitivity_killed_leaves_neither_temporary_files_nor_its_directory(void **state)
{
    (void)state;
    char tmp[1024], dir[1100], capture[1200];
    tu_tmpdir(tmp, sizeof tmp, "sens-signal");
    snprintf(dir, sizeof dir, "%s/sens", tmp);
    snprintf(capture, sizeof capture, "%s/cap", tmp);
    // During the study: the directory it made goes again.
    const char *study[] = {"--samples", "1000000", "--threads", "1", "--quiet", "--out", dir, NULL};
    pid_t pid = tu_spawn(BIN "sensitivity", study, capture);
    wait_for_entry(pid, tmp, "sens", 0);
    kill_and_check(pid, SIGINT, capture, tmp, "sensitivity (studying)"); // its directory gone too
    // While writing its files (the signal is taken as they are done): all three or none, never a
    // temporary file. A run too short to be caught writing is tried again, larger.
    int caught = 0;
    for (long samples = 20000; !caught && samples <= 320000; samples *= 4) {
        char n[32];
        snprintf(n, sizeof n, "%ld", samples);
        const char *write[] = {"--samples", n, "--threads", "1", "--quiet", "--out", dir, NULL};
        pid = tu_spawn(BIN "sensitivity", write, capture);
        int st = 0;
        while (entry_size(dir, ".tmp.") < 0 && waitpid(pid, &st, WNOHANG) != pid)
            nap();
        caught = kill(pid, SIGINT) == 0;
        tu_result r = tu_wait(pid, capture);
        if (caught) {
            caught = r.signal == SIGINT;
            TU_CHECK(r.signal == SIGINT || r.status == 0, "sensitivity (writing): status %d, signal %d: %s", r.status,
                     r.signal, r.err);
        }
        tu_result_free(&r);
        int left = tu_exists(dir) ? tu_dir_entries(dir) : 0;
        TU_CHECK(left == 0 || left == 3, "sensitivity (writing): %d entries left in %s", left, dir);
        TU_CHECK(!tu_exists(dir) || entry_size(dir, ".tmp.") < 0, "sensitivity (writing): a temporary file is left");
        tu_remove_tree(dir);
    }
    TU_CHECK(caught, "sensitivity was never caught writing its files");
    tu_remove_tree(tmp);
}

/* Runs train with args until run/name holds more than min bytes, then SIGINT; returns its stderr
 * (the caller frees it) after checking it ended killed by SIGINT with no temporary file in run. */
static char *interrupt_train(const char *tmp, const char *run, const char *const *args, const char *name, long long min)
{
    char capture[1200], path[1200];
    snprintf(capture, sizeof capture, "%s/cap", tmp);
    snprintf(path, sizeof path, "%s/%s", run, name);
    pid_t pid = tu_spawn(BIN "train", args, capture);
    double t0 = now();
    for (struct stat st; stat(path, &st) != 0 || st.st_size <= min; nap()) {
        int s;
        if (waitpid(pid, &s, WNOHANG) == pid)
            fail_msg("train ended (status %d) before it was interrupted", s);
        if (now() - t0 > 120) {
            kill(pid, SIGKILL);
            fail_msg("%s did not grow past %lld bytes in 120 s", path, min);
        }
    }
    assert_int_equal(kill(pid, SIGINT), 0);
    tu_result r = tu_wait(pid, capture);
    TU_CHECK(r.signal == SIGINT, "train: status %d, signal %d after SIGINT: %s", r.status, r.signal, r.err);
    TU_CHECK(entry_size(run, ".tmp.") < 0, "train left a temporary file in %s", run);
    free(r.out);
    return r.err;
}

/* The episodes train's stop message names (-1: no message). */
static long long named_episodes(const char *err)
{
    const char *lead = "train: stopped by SIGINT after ", *at = strstr(err, lead);
    return at ? atoll(at + strlen(lead)) : -1;
}

/* Rows of progress.csv in run, the header not counted. */
static long long progress_rows(const char *run)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/progress.csv", run);
    char *text = tu_read_file(path, NULL);
    assert_non_null(text);
    long long n = -1;
    for (const char *c = text; *c; c++)
        n += *c == '\n';
    free(text);
    return n;
}

static void train_stopped_by_sigint_says_what_a_resume_continues_from_and_loses(void **state)
{
    (void)state;
    char tmp[1024], run[1100], want[2400];
    tu_tmpdir(tmp, sizeof tmp, "train-signal");
    snprintf(run, sizeof run, "%s/run", tmp);
    const char *args[] = {"--episodes", "300000",  "--eval-every", "3000", "--eval-episodes",
                          "10",         "--quiet", "--out",        run,    NULL};
    char *err = interrupt_train(tmp, run, args, "policy.json", 0);
    // The checkpoint's episodes; those since it are at least the rows past it (one per episode).
    char path[1200];
    snprintf(path, sizeof path, "%s/policy.json", run);
    char *pol = tu_read_file(path, NULL);
    TU_CHECK(pol != NULL, "no checkpoint in %s; train said: %s", run, err);
    cJSON *j = cJSON_Parse(pol);
    assert_non_null(j);
    long long used = (long long)cJSON_GetNumberValue(
        cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(j, "trainer"), "used"));
    cJSON_Delete(j);
    free(pol);
    long long n = named_episodes(err);
    snprintf(want, sizeof want,
             "train: stopped by SIGINT after %lld episodes; 'train --resume %s' continues from the checkpoint at "
             "episode %lld: the %lld episodes since it are lost",
             n, run, used, n - used);
    TU_CHECK(n >= progress_rows(run) && strstr(err, want) != NULL, "train said\n%s\nexpected\n%s", err, want);
    free(err);
    // The resume continues from there; stopped again, it says so again.
    const char *resume[] = {"--resume", run, "--quiet", NULL};
    err = interrupt_train(tmp, run, resume, "progress.csv", entry_size(run, "progress.csv") + 20000);
    TU_CHECK(strstr(err, "continues from the checkpoint at episode") != NULL, "the resume said: %s", err);
    free(err);
    tu_remove_tree(tmp);
}

static void train_stopped_before_any_checkpoint_says_every_episode_is_lost(void **state)
{
    (void)state;
    char tmp[1024], run[1100], want[2400];
    tu_tmpdir(tmp, sizeof tmp, "train-signal");
    snprintf(run, sizeof run, "%s/run", tmp);
    const char *args[] = {"--episodes", "300000",  "--eval-every", "0", "--eval-episodes",
                          "10",         "--quiet", "--out",        run, NULL};
    char *err = interrupt_train(tmp, run, args, "progress.csv", 20000);
    // The episodes it names: at least the rows on disk (the last rows may be unwritten).
    long long n = named_episodes(err);
    snprintf(want, sizeof want,
             "train: stopped by SIGINT after %lld episodes, before the first checkpoint (--eval-every): all %lld are "
             "lost, and %s cannot be resumed",
             n, n, run);
    TU_CHECK(n >= progress_rows(run) && strstr(err, want) != NULL, "train said\n%s\nexpected\n%s (%lld rows)", err,
             want, progress_rows(run));
    free(err);
    tu_remove_tree(tmp);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(every_tool_exits_1_naming_standard_output_when_it_is_full),
    cmocka_unit_test(simulate_killed_while_writing_leaves_no_temporary_file),
    cmocka_unit_test(evaluate_killed_while_writing_its_video_leaves_no_temporary_file),
    cmocka_unit_test(sensitivity_killed_leaves_neither_temporary_files_nor_its_directory),
    cmocka_unit_test(train_stopped_by_sigint_says_what_a_resume_continues_from_and_loses),
    cmocka_unit_test(train_stopped_before_any_checkpoint_says_every_episode_is_lost),
};

RG_TEST_MAIN(tests)
