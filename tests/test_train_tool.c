/* The train and evaluate tools end to end: determinism for a seed and across thread counts,
 * resume equal to an uninterrupted run (after a stop at a checkpoint and after SIGKILL), a small
 * budget beating the random baseline, the documented output files, schedule replay, every policy
 * file error exiting 2 with one line naming the file and key, and usage errors. */
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <cjson/cJSON.h>
#include <zlib.h>

#include "codec.h"
#include "rocketgym/rocketgym.h"
#include "testutil.h"
#include "train_options.h"

#define TRAIN RG_BIN_DIR "/train"
#define EVALUATE RG_BIN_DIR "/evaluate"
#define FULL_HEADER "t,x,y,z,vx,vy,vz,psi,theta,phi,dpsi,dtheta,dphi,ax,ay,az,ddpsi,ddtheta,ddphi,engines"
#define PROGRESS_HEADER "episode,return,max_altitude,success,bound,MEASURE,phase"
#define PROGRESS_HEADER_LINEAR "episode,return,max_altitude,success,bound,iteration,phase"

static const char *const OUTPUTS[] = {"policy.json", "progress.csv", "schedules.json", "summary.json"};

/* ---- helpers ---- */

static void copy_file(const char *from, const char *to)
{
    size_t n;
    char *t = tu_read_file(from, &n);
    if (!t)
        fail_msg("no file %s", from);
    tu_write_file(to, t, n);
    free(t);
}

static cJSON *read_json(const char *path)
{
    char *t = tu_read_file(path, NULL);
    if (!t)
        fail_msg("no file %s", path);
    cJSON *j = cJSON_Parse(t);
    free(t);
    if (!j)
        fail_msg("%s is not JSON", path);
    return j;
}

/* Fails unless files a and b have the same bytes, naming the first line that differs. */
static void assert_same_file(const char *a, const char *b)
{
    size_t na, nb;
    char *ta = tu_read_file(a, &na), *tb = tu_read_file(b, &nb);
    if (!ta || !tb)
        fail_msg("missing %s", ta ? b : a);
    if (na != nb || memcmp(ta, tb, na) != 0) {
        size_t i = 0, line = 1;
        while (i < na && i < nb && ta[i] == tb[i])
            line += ta[i++] == '\n';
        fail_msg("%s and %s differ (%zu and %zu bytes) from line %zu", a, b, na, nb, line);
    }
    free(ta);
    free(tb);
}

/* Fails unless run directories a and b hold the same four output files. */
static void assert_same_run(const char *a, const char *b)
{
    char pa[1300], pb[1300];
    for (size_t k = 0; k < 4; k++) {
        snprintf(pa, sizeof pa, "%s/%s", a, OUTPUTS[k]);
        snprintf(pb, sizeof pb, "%s/%s", b, OUTPUTS[k]);
        assert_same_file(pa, pb);
    }
}

/* Runs tool with args; stdout and stderr go through files in tmp (which must not be a run dir). */
static tu_result tool(const char *path, const char *tmp, const char *const *args)
{
    char capture[1200];
    snprintf(capture, sizeof capture, "%s/tool", tmp);
    return tu_run(path, args, capture);
}

/* Runs tool and requires exit 0. */
static tu_result tool_ok(const char *path, const char *tmp, const char *const *args)
{
    tu_result r = tool(path, tmp, args);
    if (r.status != 0)
        fail_msg("%s %s... exited %d: %s", path, args[0], r.status, r.err);
    return r;
}

/* train --agent A --episodes N --eval-every K --eval-episodes M --seed S --threads T --out DIR --quiet
 * [extra...], requiring exit 0 and DIR on stdout. */
static void train(const char *tmp, const char *dir, const char *agent, const char *episodes, const char *every,
                  const char *seed, const char *threads, const char *extra1, const char *extra2)
{
    const char *args[] = {"--agent",         agent, "--episodes", episodes, "--eval-every", every,
                          "--eval-episodes", "20",  "--seed",     seed,     "--threads",    threads,
                          "--out",           dir,   "--quiet",    extra1,   extra2,         NULL};
    tu_result r = tool_ok(TRAIN, tmp, args);
    char want[1200];
    snprintf(want, sizeof want, "%s\n", dir);
    assert_string_equal(r.out, want);
    assert_string_equal(r.err, ""); // --quiet
    tu_result_free(&r);
}

static double jnum(const cJSON *obj, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(obj, key);
    if (!cJSON_IsNumber(v))
        fail_msg("no number %s", key);
    return v->valuedouble;
}

static const cJSON *jobj(const cJSON *obj, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(obj, key);
    if (!v)
        fail_msg("no key %s", key);
    return v;
}

/* Fails unless obj has exactly the keys in order. */
static void assert_keys(const cJSON *obj, const char *const *keys, const char *what)
{
    const cJSON *c = obj->child;
    for (size_t k = 0; keys[k]; k++, c = c->next)
        if (!c || strcmp(c->string, keys[k]) != 0)
            fail_msg("%s: key %zu is '%s', expected '%s'", what, k, c ? c->string : "(none)", keys[k]);
    if (c)
        fail_msg("%s: unexpected key '%s'", what, c->string);
}

/* ---- determinism ---- */

static void check_deterministic(const char *agent, const char *extra)
{
    char tmp[1024], a[1200], b[1200], c[1200], d[1200], e[1200];
    tu_tmpdir(tmp, sizeof tmp, "train");
    snprintf(a, sizeof a, "%s/a", tmp);
    snprintf(b, sizeof b, "%s/b", tmp);
    snprintf(c, sizeof c, "%s/c", tmp);
    snprintf(d, sizeof d, "%s/d", tmp);
    snprintf(e, sizeof e, "%s/e", tmp);
    train(tmp, a, agent, "3000", "1000", "11", "1", extra, NULL);
    train(tmp, b, agent, "3000", "1000", "11", "1", extra, NULL);
    train(tmp, c, agent, "3000", "1000", "11", "2", extra, NULL);
    train(tmp, e, agent, "3000", "1000", "11", "3", extra, NULL); // slices of unequal sizes
    assert_same_run(a, b);
    assert_same_run(a, c); // the thread count changes nothing, the policy file included
    assert_same_run(a, e);
    // The comparison can fail: another seed gives another policy.
    train(tmp, d, agent, "3000", "1000", "12", "1", extra, NULL);
    char pa[1300], pd[1300];
    snprintf(pa, sizeof pa, "%s/policy.json", a);
    snprintf(pd, sizeof pd, "%s/policy.json", d);
    size_t na, nd;
    char *ta = tu_read_file(pa, &na), *td = tu_read_file(pd, &nd);
    assert_true(na != nd || memcmp(ta, td, na) != 0);
    free(ta);
    free(td);
    tu_remove_tree(tmp);
}

static void train_is_deterministic_for_a_seed_linear(void **state)
{
    (void)state;
    check_deterministic("linear", NULL);
}

static void train_is_deterministic_for_a_seed_tabular(void **state)
{
    (void)state;
    check_deterministic("tabular", NULL);
}

static void train_is_deterministic_for_a_seed_tabular_mc(void **state)
{
    (void)state;
    check_deterministic("tabular", "--set=method=mc");
}

/* 29 environments: four slices of 7 or 8, which 2 and 3 threads claim unevenly. */
static void train_is_deterministic_for_a_seed_tabular_29_envs(void **state)
{
    (void)state;
    check_deterministic("tabular", "--set=envs=29");
}

/* 9 bins an element: 105,000 cells, many more than a round's updates, so on several threads the
 * round publishes the cells it updated rather than copying the whole table (tabular.c). */
static void train_is_deterministic_for_a_seed_tabular_large_table(void **state)
{
    (void)state;
    check_deterministic("tabular", "--set=bins=9");
}

/* ---- progress ---- */

typedef struct progress_log {
    int n;
    rg_train_progress p[512];
} progress_log;

static int keep_progress(void *user, const rg_train_progress *p)
{
    progress_log *l = user;
    if (l->n < 512)
        l->p[l->n++] = *p;
    return 0;
}

/* The progress callback's recent means are those of the last (up to) 1000 training rows of
 * progress.csv at each call, across the ring's wraps (2,800 training rows; the rows print 6
 * decimals, hence the tolerance), on one thread and on two (where the rows are written during the
 * next round). */
static void check_progress_means(int threads)
{
    char tmp[1024], dir[1200], err[RG_ERRLEN], path[1300];
    tu_tmpdir(tmp, sizeof tmp, "train");
    snprintf(dir, sizeof dir, "%s/run", tmp);
    rg_model *m = tu_load_model("builtin:takeoff");
    rg_train_opts o = tu_train_opts(RG_AGENT_TABULAR, 3000, 500, 20, 5);
    o.threads = threads;
    rg_trainer *t = tu_trainer(m, &o);
    static progress_log got;
    got.n = 0;
    assert_int_equal(rg_train_run(t, dir, keep_progress, &got, err, sizeof err), RG_OK);
    rg_train_free(t);
    rg_model_free(m);
    // The training rows, in order, with the episode count at each.
    snprintf(path, sizeof path, "%s/progress.csv", dir);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    static double ret[4000], bound[4000];
    static int64_t at[4000];
    int n = 0;
    char line[512];
    assert_non_null(fgets(line, sizeof line, f)); // the header
    while (fgets(line, sizeof line, f)) {
        long long ep;
        double r, alt, b, measure;
        int ok;
        char phase[16];
        assert_int_equal(sscanf(line, "%lld,%lf,%lf,%d,%lf,%lf,%15s", &ep, &r, &alt, &ok, &b, &measure, phase), 7);
        if (strcmp(phase, "train") == 0 && n < 4000) {
            at[n] = ep;
            ret[n] = r;
            bound[n++] = b;
        }
    }
    fclose(f);
    assert_true(n > 2 * 1000);
    assert_true(got.n > 50);
    for (int c = 0; c < got.n; c++) {
        int upto = 0; // training rows written by this call
        while (upto < n && at[upto] <= got.p[c].episodes_done)
            upto++;
        int first = upto > 1000 ? upto - 1000 : 0;
        double sr = 0, sb = 0;
        for (int j = first; j < upto; j++) {
            sr += ret[j];
            sb += bound[j];
        }
        assert_true(upto > first);
        assert_true(fabs(got.p[c].recent_return - sr / (upto - first)) < 1e-6);
        assert_true(fabs(got.p[c].recent_bound - sb / (upto - first)) < 1e-6);
    }
    assert_true(got.p[got.n - 1].final);
    tu_remove_tree(tmp);
}

static void train_progress_recent_means_are_those_of_the_last_1000_training_rows(void **state)
{
    (void)state;
    check_progress_means(1);
    check_progress_means(2);
}

/* ---- resume ---- */

typedef struct stopper {
    int64_t stop_after; // episodes
    int calls;
} stopper;

static int stop_at(void *user, const rg_train_progress *p)
{
    stopper *s = user;
    s->calls++;
    return p->episodes_done >= s->stop_after ? 7 : 0;
}

/* Runs A uninterrupted with the tool; runs B through the API, stopping it from the progress
 * callback after `stop` episodes (as if killed after its last checkpoint), then resumes B with the
 * tool (on 2 threads) and requires the four files to equal A's. */
static void check_resume(int agent, const char *method, int threads)
{
    char tmp[1024], a[1200], b[1200], err[RG_ERRLEN], path[1300];
    const char *name = agent == RG_AGENT_LINEAR ? "linear" : "tabular";
    char set[64] = "";
    if (method)
        snprintf(set, sizeof set, "--set=method=%s", method);
    tu_tmpdir(tmp, sizeof tmp, "train");
    snprintf(a, sizeof a, "%s/a", tmp);
    snprintf(b, sizeof b, "%s/b", tmp);
    train(tmp, a, name, "3000", "500", "21", "1", method ? set : NULL, NULL);

    rg_model *m = tu_load_model("builtin:takeoff");
    rg_train_opts o = tu_train_opts(agent, 3000, 500, 20, 21);
    o.threads = threads;
    const char *kv[1] = {set + strlen("--set=")};
    o.set = kv;
    o.nset = method ? 1 : 0;
    rg_trainer *t = tu_trainer(m, &o);
    stopper s = {1300, 0};
    assert_int_equal(rg_train_run(t, b, stop_at, &s, err, sizeof err), 7);
    assert_false(rg_train_done(t));
    rg_train_free(t);
    rg_model_free(m);
    // Killed between checkpoints: a checkpoint, and no final outputs.
    snprintf(path, sizeof path, "%s/policy.json", b);
    assert_true(tu_exists(path));
    snprintf(path, sizeof path, "%s/summary.json", b);
    assert_false(tu_exists(path));
    snprintf(path, sizeof path, "%s/schedules.json", b);
    assert_false(tu_exists(path));
    // The checkpoint is not the end: it differs from A's policy file.
    char pa[1300], pb[1300];
    snprintf(pa, sizeof pa, "%s/policy.json", a);
    snprintf(pb, sizeof pb, "%s/policy.json", b);
    size_t na, nb;
    char *ta = tu_read_file(pa, &na), *tb = tu_read_file(pb, &nb);
    assert_true(na != nb || memcmp(ta, tb, na) != 0);
    free(ta);
    free(tb);

    // As if killed between writing the next checkpoint's progress.csv and its policy.json: rows
    // past the checkpoint's count are ignored.
    snprintf(path, sizeof path, "%s/progress.csv", b);
    FILE *f = fopen(path, "ab");
    assert_non_null(f);
    fputs("999999,1.000000,2.000000,1,3.000000,4,train\n999999,1.0", f);
    assert_int_equal(fclose(f), 0);

    const char *resume[] = {"--resume", b, "--threads", "2", "--quiet", NULL};
    tu_result r = tool_ok(TRAIN, tmp, resume);
    tu_result_free(&r);
    assert_same_run(a, b);

    // Resuming a complete run changes nothing.
    const char *again[] = {"--resume", b, NULL};
    r = tool_ok(TRAIN, tmp, again);
    assert_non_null(strstr(r.err, "already complete"));
    tu_result_free(&r);
    assert_same_run(a, b);
    tu_remove_tree(tmp);
}

/* A run directory on a read-only file system (a tmpfs remounted read-only; needs root, skipped
 * otherwise): --resume of a complete run says so and exits 0, of a run that is not complete
 * exits 2 saying why, and neither changes a byte. */
static void train_resume_on_a_read_only_file_system_says_whether_the_run_is_complete(void **state)
{
    (void)state;
    char tmp[1024], mnt[1100], done[1200], part[1200], err[RG_ERRLEN];
    tu_tmpdir(tmp, sizeof tmp, "train-ro");
    snprintf(mnt, sizeof mnt, "%s/mnt", tmp);
    if (!tu_mount_tmpfs(mnt, "8m")) {
        tu_remove_tree(tmp);
        print_message("no tmpfs here (needs root): skipped\n");
        skip();
    }
    snprintf(done, sizeof done, "%s/done", mnt);
    snprintf(part, sizeof part, "%s/part", mnt);
    train(tmp, done, "linear", "1200", "400", "10", "1", NULL, NULL);
    rg_model *m = tu_load_model("builtin:takeoff");
    rg_train_opts o = tu_train_opts(RG_AGENT_LINEAR, 3000, 500, 20, 21);
    rg_trainer *t = tu_trainer(m, &o);
    stopper s = {1300, 0};
    assert_int_equal(rg_train_run(t, part, stop_at, &s, err, sizeof err), 7);
    rg_train_free(t);
    rg_model_free(m);
    int ro = mount(NULL, mnt, NULL, MS_REMOUNT | MS_RDONLY, NULL) == 0;
    char why[2][4096] = {"", ""};
    int status[2] = {-1, -1};
    const char *dirs[2] = {done, part};
    for (int k = 0; ro && k < 2; k++) {
        const char *resume[] = {"--resume", dirs[k], NULL};
        tu_result r = tool(TRAIN, tmp, resume);
        status[k] = r.status;
        snprintf(why[k], sizeof why[k], "%s", r.err);
        tu_result_free(&r);
    }
    umount(mnt);
    tu_remove_tree(tmp);
    TU_CHECK(ro, "cannot remount the tmpfs read-only");
    char want[1400];
    snprintf(want, sizeof want, "train: %s is already complete\n", done);
    TU_CHECK(status[0] == 0 && strstr(why[0], want) == why[0], "complete run: exit %d, '%s'", status[0], why[0]);
    snprintf(want, sizeof want, "train: %s: is on a read-only file system, and its run is not complete (", part);
    TU_CHECK(status[1] == 2 && strstr(why[1], want) == why[1], "run not complete: exit %d, '%s'", status[1], why[1]);
}

/* A fresh run that fails before its first checkpoint (progress.csv on a full 64 KiB tmpfs; needs
 * root, skipped otherwise) exits 1 naming the reason, and leaves neither its lock file nor its
 * progress.csv: nothing there could be resumed. */
static void train_failing_before_its_first_checkpoint_leaves_no_lock_or_progress_csv(void **state)
{
    (void)state;
    char tmp[1024], mnt[1100], dir[1200];
    tu_tmpdir(tmp, sizeof tmp, "train-full");
    snprintf(mnt, sizeof mnt, "%s/mnt", tmp);
    snprintf(dir, sizeof dir, "%s/run", mnt);
    if (!tu_mount_tmpfs(mnt, "64k")) {
        tu_remove_tree(tmp);
        print_message("no small tmpfs here (needs root): skipped\n");
        skip();
    }
    const char *args[] = {"--episodes", "30000", "--eval-every", "0", "--eval-episodes", "10",
                          "--out",      dir,     "--quiet",      NULL};
    tu_result r = tool(TRAIN, tmp, args);
    int status = r.status, left = tu_exists(dir) ? tu_dir_entries(dir) : 0;
    char why[4096];
    snprintf(why, sizeof why, "%s", r.err);
    tu_result_free(&r);
    umount(mnt);
    tu_remove_tree(tmp);
    TU_CHECK(status == 1 && strstr(why, "progress.csv: write failed: No space left on device"), "exit %d, '%s'", status,
             why);
    TU_CHECK(left == 0, "%d files left in the run directory", left);
}

static void train_resume_after_a_stop_equals_an_uninterrupted_run_linear(void **state)
{
    (void)state;
    check_resume(RG_AGENT_LINEAR, NULL, 1);
}

static void train_resume_after_a_stop_equals_an_uninterrupted_run_tabular(void **state)
{
    (void)state;
    check_resume(RG_AGENT_TABULAR, NULL, 1);
}

/* Stopped on 2 threads, where each round writes the round before's rows as it flies. */
static void train_resume_after_a_stop_on_2_threads_equals_an_uninterrupted_run_tabular(void **state)
{
    (void)state;
    check_resume(RG_AGENT_TABULAR, NULL, 2);
}

static void train_resume_after_a_stop_equals_an_uninterrupted_run_tabular_sarsa(void **state)
{
    (void)state;
    check_resume(RG_AGENT_TABULAR, "sarsa", 1);
}

/* Starts train, SIGKILLs it as soon as its first checkpoint exists, resumes, and compares with
 * an uninterrupted run. */
static void train_resume_after_sigkill_equals_an_uninterrupted_run(void **state)
{
    (void)state;
    const char *agents[] = {"linear", "tabular"};
    for (int k = 0; k < 2; k++) {
        char tmp[1024], a[1200], b[1200], ckpt[1300], summary[1300];
        tu_tmpdir(tmp, sizeof tmp, "train");
        snprintf(a, sizeof a, "%s/a", tmp);
        snprintf(b, sizeof b, "%s/b", tmp);
        snprintf(ckpt, sizeof ckpt, "%s/policy.json", b);
        snprintf(summary, sizeof summary, "%s/summary.json", b);
        train(tmp, a, agents[k], "8000", "400", "3", "1", NULL, NULL);
        const char *args[] = {"--agent",         agents[k], "--episodes", "8000", "--eval-every", "400",
                              "--eval-episodes", "20",      "--seed",     "3",    "--out",        b,
                              "--quiet",         NULL};
        char capture[1200];
        snprintf(capture, sizeof capture, "%s/tool", tmp);
        pid_t pid = tu_spawn(TRAIN, args, capture);
        struct timespec nap = {0, 200000}; // 0.2 ms
        for (int i = 0; i < 100000 && !tu_exists(ckpt); i++)
            nanosleep(&nap, NULL);
        assert_true(tu_exists(ckpt));
        kill(pid, SIGKILL);
        tu_result r = tu_wait(pid, capture);
        int killed = r.status == -1;
        tu_result_free(&r);
        if (killed) // (it may have finished first on a fast machine; the resume must then change nothing)
            assert_false(tu_exists(summary));
        const char *resume[] = {"--resume", b, "--quiet", NULL};
        r = tool_ok(TRAIN, tmp, resume);
        tu_result_free(&r);
        assert_same_run(a, b);
        tu_remove_tree(tmp);
    }
}

/* ---- outputs ---- */

static void check_beats_random(const char *agent)
{
    char tmp[1024], dir[1200], path[1300];
    tu_tmpdir(tmp, sizeof tmp, "train");
    snprintf(dir, sizeof dir, "%s/run", tmp);
    train(tmp, dir, agent, "3000", "0", "0", "2", NULL, NULL);
    snprintf(path, sizeof path, "%s/summary.json", dir);
    cJSON *s = read_json(path);
    double mine = jnum(jobj(s, "policy"), "bound_fraction");
    double rnd = jnum(jobj(jobj(s, "baselines"), "random"), "bound_fraction");
    double idle = jnum(jobj(jobj(s, "baselines"), "idle"), "bound_fraction");
    if (!(mine > rnd + 0.2 && mine > idle + 0.2))
        fail_msg("%s: bound fraction %.3f, random %.3f, idle %.3f", agent, mine, rnd, idle);
    // ... on the same held-out seeds: evaluate gives the random baseline's numbers exactly.
    char seed_arg[8] = "0";
    const char *args[] = {"--baseline", "random", "--episodes", "20", "--seed", seed_arg, "--json", NULL};
    tu_result r = tool_ok(EVALUATE, tmp, args);
    cJSON *e = cJSON_Parse(r.out);
    assert_non_null(e);
    assert_true(jnum(e, "bound_fraction") == rnd);
    assert_true(jnum(e, "mean_return") == jnum(jobj(jobj(s, "baselines"), "random"), "mean_return"));
    cJSON_Delete(e);
    tu_result_free(&r);
    cJSON_Delete(s);
    tu_remove_tree(tmp);
}

static void train_small_budget_beats_random_linear(void **state)
{
    (void)state;
    check_beats_random("linear");
}

static void train_small_budget_beats_random_tabular(void **state)
{
    (void)state;
    check_beats_random("tabular");
}

/* progress.csv, summary.json and schedules.json hold what the README says. */
static void train_outputs_have_the_documented_format(void **state)
{
    (void)state;
    char tmp[1024], dir[1200], path[1300];
    tu_tmpdir(tmp, sizeof tmp, "train");
    snprintf(dir, sizeof dir, "%s/run", tmp);
    train(tmp, dir, "linear", "2000", "700", "9", "1", NULL, NULL);
    snprintf(path, sizeof path, "%s/summary.json", dir);
    cJSON *s = read_json(path);
    static const char *const top[] = {
        "agent",           "config",        "seed",       "eval_episodes",     "policy", "baselines", "evaluations",
        "episodes_budget", "episodes_used", "iterations", "environment_steps", NULL};
    static const char *const stats[] = {"episodes",          "mean_return",    "std_return",
                                        "mean_max_altitude", "success_rate",   "mean_bound",
                                        "mean_ceiling",      "bound_fraction", NULL};
    static const char *const bases[] = {"idle",       "random",     "pd",    "situation1", "situation2",
                                        "situation3", "situation4", "bound", NULL};
    static const char *const bound[] = {"mean_return", "bound_fraction", NULL};
    static const char *const evkeys[] = {"episode", "mean_return", "bound_fraction", NULL};
    assert_keys(s, top, "summary.json");
    assert_string_equal(jobj(s, "agent")->valuestring, "linear");
    assert_string_equal(jobj(s, "config")->valuestring, "builtin:takeoff");
    assert_string_equal(jobj(s, "seed")->valuestring, "9");
    assert_true(jnum(s, "eval_episodes") == 20);
    assert_keys(jobj(s, "policy"), stats, "summary.json policy");
    assert_true(jnum(jobj(s, "policy"), "episodes") == 20);
    assert_keys(jobj(s, "baselines"), bases, "summary.json baselines");
    for (int k = 0; k < 7; k++)
        assert_keys(jobj(jobj(s, "baselines"), bases[k]), stats, bases[k]);
    assert_keys(jobj(jobj(s, "baselines"), "bound"), bound, "bound");
    assert_true(jnum(jobj(jobj(s, "baselines"), "bound"), "mean_return") == jnum(jobj(s, "policy"), "mean_bound"));
    const cJSON *evals = jobj(s, "evaluations");
    assert_int_equal(cJSON_GetArraySize(evals), 2); // at 700 and 1400 episodes
    for (const cJSON *e = evals->child; e; e = e->next)
        assert_keys(e, evkeys, "evaluations[]");
    double budget = jnum(s, "episodes_budget"), used = jnum(s, "episodes_used");
    assert_true(budget == 2000);
    assert_true(used <= budget && used > budget - 32); // stops when the next iteration no longer fits
    // progress.csv: one row per training rollout and periodic-evaluation episode.
    snprintf(path, sizeof path, "%s/progress.csv", dir);
    char *csv = tu_read_file(path, NULL), *line = csv;
    assert_non_null(csv);
    assert_memory_equal(csv, PROGRESS_HEADER_LINEAR "\n", strlen(PROGRESS_HEADER_LINEAR) + 1);
    line = strchr(csv, '\n') + 1;
    long rows = 0, evals_rows = 0, last_iter = -1;
    const cJSON *ev = evals->child;
    for (; *line; rows++) {
        char *end = strchr(line, '\n');
        assert_non_null(end);
        *end = '\0';
        long ep;
        double ret, alt, bnd, extra;
        int succ, n = 0;
        char phase[16];
        assert_int_equal(
            sscanf(line, "%ld,%lf,%lf,%d,%lf,%lf,%15[a-z]%n", &ep, &ret, &alt, &succ, &bnd, &extra, phase, &n), 7);
        assert_int_equal(line[n], '\0');
        assert_int_equal(ep, rows + 1);
        assert_true(succ == 0 || succ == 1);
        assert_true(ret <= alt + 1e-6 && bnd > 0);
        assert_true(extra == floor(extra) && extra >= (double)last_iter); // the iteration
        if (strcmp(phase, "train") == 0)
            last_iter = (long)extra;
        if (strcmp(phase, "eval") == 0) {
            evals_rows++;
            if (evals_rows % 20 == 0) { // the evaluation ends at its last row
                assert_non_null(ev);
                assert_true(jnum(ev, "episode") == (double)ep);
                ev = ev->next;
            }
        } else {
            assert_string_equal(phase, "train");
        }
        line = end + 1;
    }
    assert_int_equal(evals_rows, 40);
    // The final evaluation of the policy and the 7 baselines (20 episodes each) are not rows.
    assert_true((double)rows == used - 8 * 20);
    assert_true(jnum(s, "iterations") == (double)(last_iter + 1));
    free(csv);
    // schedules.json: one schedule per held-out seed, rg_eval_seed(seed, j), matching the policy's results.
    snprintf(path, sizeof path, "%s/schedules.json", dir);
    cJSON *sc = read_json(path);
    static const char *const sckeys[] = {"format", "version", "dt", "schedules", "config", NULL};
    static const char *const entry[] = {"seed",  "altitude", "return",   "max_altitude",
                                        "steps", "failure",  "segments", NULL};
    assert_keys(sc, sckeys, "schedules.json");
    assert_string_equal(jobj(sc, "format")->valuestring, "rocketgym-schedules");
    const cJSON *list = jobj(sc, "schedules");
    assert_int_equal(cJSON_GetArraySize(list), 20);
    double sum = 0;
    int j = 0;
    for (const cJSON *e = list->child; e; e = e->next, j++) {
        assert_keys(e, entry, "schedules[]");
        char want[32];
        snprintf(want, sizeof want, "%llu", (unsigned long long)rg_eval_seed(9, j));
        assert_string_equal(jobj(e, "seed")->valuestring, want);
        sum += jnum(e, "return");
        const cJSON *seg = jobj(e, "segments");
        assert_true(cJSON_GetArraySize(seg) >= 1);
        assert_true(jnum(seg->child, "t") == 0);
    }
    assert_true(fabs(sum / 20 - jnum(jobj(s, "policy"), "mean_return")) < 1e-9);
    cJSON_Delete(sc);
    // policy.json: the documented top-level keys.
    snprintf(path, sizeof path, "%s/policy.json", dir);
    cJSON *p = read_json(path);
    static const char *const pkeys[] = {"format",          "version",        "kind",   "obs_size",
                                        "action_count",    "action_engines", "config", "linear",
                                        "hyperparameters", "trainer",        NULL};
    assert_keys(p, pkeys, "policy.json");
    assert_string_equal(jobj(p, "format")->valuestring, "rocketgym-policy");
    assert_true(jnum(p, "version") == RG_POLICY_VERSION);
    cJSON_Delete(p);
    cJSON_Delete(s);
    tu_remove_tree(tmp);
}

/* ---- schedule replay ---- */

static void evaluate_schedule_replay_reproduces_recorded_altitudes(void **state)
{
    (void)state;
    char tmp[1024], dir[1200], path[1300], err[RG_ERRLEN];
    tu_tmpdir(tmp, sizeof tmp, "train");
    snprintf(dir, sizeof dir, "%s/run", tmp);
    train(tmp, dir, "tabular", "2000", "0", "4", "1", NULL, NULL);
    snprintf(path, sizeof path, "%s/schedules.json", dir);
    const char *args[] = {"--schedule", path, "--episodes", "30", NULL};
    tu_result r = tool_ok(EVALUATE, tmp, args);
    assert_non_null(strstr(r.out, "replay: 20 of 20 recorded schedules reproduce their altitude exactly"));
    assert_non_null(strstr(r.out, "open-loop"));
    assert_non_null(strstr(r.out, "tabular")); // the closed loop: policy.json beside the schedules
    tu_result_free(&r);

    // The C API: every recorded seed replays its schedule to the recorded final altitude, bit for bit,
    // and that is also where the trained policy ends on that seed.
    rg_model *m;
    rg_policy *p, *pol;
    if (rg_schedules_config(path, &m, err, sizeof err) || rg_policy_schedules(path, m, &p, err, sizeof err))
        fail_msg("%s", err);
    char pp[1300];
    snprintf(pp, sizeof pp, "%s/policy.json", dir);
    if (rg_policy_load(pp, m, &pol, err, sizeof err))
        fail_msg("%s", err);
    rg_info infos[20];
    rg_eval_stats st;
    assert_int_equal(tu_evaluate(pol, m, 20, 4, 1, &st, NULL, infos, NULL), RG_OK);
    rg_env *env;
    assert_int_equal(rg_env_create(m, &env, err, sizeof err), RG_OK);
    float obs[64];
    int n = 0, moved = 0;
    for (int j = 0;; j++) {
        uint64_t seed;
        double alt;
        if (rg_policy_schedule_record(p, j, &seed, &alt))
            break;
        assert_true(seed == rg_eval_seed(4, j));
        rg_info info;
        uint8_t te = 0, tr = 0;
        rg_env_reset(env, seed, obs, &info);
        for (int32_t k = 0; !te && !tr; k++)
            tu_step(env, tu_act(p, obs, seed, k), obs, NULL, &te, &tr, &info);
        if (memcmp(&info.altitude, &alt, sizeof alt) != 0)
            fail_msg("schedule %d: replayed altitude %.17g, recorded %.17g", j, info.altitude, alt);
        assert_memory_equal(&infos[j].altitude, &alt, sizeof alt);
        moved += alt > 1;
        n++;
    }
    assert_int_equal(n, 20);
    assert_true(moved > 0);
    uint64_t sd;
    double al;
    assert_int_equal(rg_policy_schedule_record(p, 20, &sd, &al), RG_EINVAL);
    assert_int_equal(rg_policy_schedule_record(p, -1, &sd, &al), RG_EINVAL);
    assert_int_equal(rg_policy_schedule_record(pol, 0, &sd, &al), RG_EINVAL);
    rg_env_free(env);
    rg_policy_free(pol);
    rg_policy_free(p);
    rg_model_free(m);

    // The check can fail: a recorded altitude off by one ulp does not reproduce: exit 1, named. (The
    // number is replaced in the text: cJSON's printer would round others to 15 digits.)
    size_t len;
    char *text = tu_read_file(path, &len), *at = text;
    for (int k = 0; k < 4; k++) {
        at = strstr(at, "\"altitude\":");
        assert_non_null(at);
        at += strlen("\"altitude\":");
    }
    char *end;
    double a3 = strtod(at, &end);
    char bad[1300], num[40];
    snprintf(num, sizeof num, " %.17g", nextafter(a3, INFINITY));
    snprintf(bad, sizeof bad, "%s/tampered.json", dir);
    FILE *f = fopen(bad, "wb");
    assert_non_null(f);
    fwrite(text, 1, (size_t)(at - text), f);
    fputs(num, f);
    fputs(end, f);
    assert_int_equal(fclose(f), 0);
    free(text);
    const char *args2[] = {"--schedule", bad, "--episodes", "5", NULL};
    r = tool(EVALUATE, tmp, args2);
    if (r.status != 1 || !strstr(r.out, "replay: 19 of 20"))
        fail_msg("tampered schedules: exit %d, stdout '%s', stderr '%s'", r.status, r.out, r.err);
    assert_non_null(strstr(r.err, "schedules[3]"));
    tu_result_free(&r);
    tu_remove_tree(tmp);
}

/* ---- evaluate's outputs ---- */

static void evaluate_json_prints_the_documented_keys(void **state)
{
    (void)state;
    char tmp[1024], dir[1200], path[1300], err[RG_ERRLEN];
    tu_tmpdir(tmp, sizeof tmp, "train");
    snprintf(dir, sizeof dir, "%s/run", tmp);
    train(tmp, dir, "linear", "1000", "0", "2", "1", NULL, NULL);
    snprintf(path, sizeof path, "%s/policy.json", dir);
    static const char *const keys[] = {"episodes",          "mean_return",    "std_return",
                                       "mean_max_altitude", "success_rate",   "mean_bound",
                                       "mean_ceiling",      "bound_fraction", NULL};
    const char *a1[] = {"--policy", path, "--episodes", "300", "--seed", "77", "--json", NULL};
    const char *a2[] = {"--policy", path, "--episodes", "300", "--seed", "77", "--json", "--threads", "2", NULL};
    tu_result r1 = tool_ok(EVALUATE, tmp, a1), r2 = tool_ok(EVALUATE, tmp, a2);
    assert_string_equal(r1.out, r2.out); // threads change nothing
    assert_string_equal(r1.err, "");
    assert_int_equal(strchr(r1.out, '\n') - r1.out + 1, (long)strlen(r1.out)); // one line
    cJSON *j = cJSON_Parse(r1.out);
    assert_non_null(j);
    assert_keys(j, keys, "evaluate --json");
    assert_true(jnum(j, "episodes") == 300);
    // The numbers are rg_evaluate's, printed exactly.
    rg_policy *p = NULL;
    rg_model *pm = NULL;
    if (rg_policy_config(path, &pm, err, sizeof err) || rg_policy_load(path, pm, &p, err, sizeof err))
        fail_msg("%s", err);
    rg_eval_stats s;
    assert_int_equal(tu_evaluate(p, rg_policy_model(p), 300, 77, 1, &s, NULL, NULL, NULL), RG_OK);
    assert_true(jnum(j, "mean_return") == s.mean_return);
    assert_true(jnum(j, "std_return") == s.std_return);
    assert_true(jnum(j, "success_rate") == s.success_rate);
    assert_true(jnum(j, "mean_bound") == s.mean_bound);
    assert_true(jnum(j, "mean_ceiling") == s.mean_ceiling && s.mean_ceiling >= s.mean_return);
    assert_true(jnum(j, "bound_fraction") == s.bound_fraction);
    assert_true(jnum(j, "mean_max_altitude") == s.mean_max_altitude);
    rg_policy_free(p);
    rg_model_free(pm);
    cJSON_Delete(j);
    tu_result_free(&r1);
    tu_result_free(&r2);
    // A baseline and a schedules file print the same keys.
    char sp[1300];
    snprintf(sp, sizeof sp, "%s/schedules.json", dir);
    const char *a3[] = {"--baseline", "pd", "--episodes", "10", "--json", NULL};
    const char *a4[] = {"--schedule", sp, "--episodes", "10", "--json", NULL};
    const char *const *more[] = {a3, a4};
    for (int k = 0; k < 2; k++) {
        tu_result r = tool_ok(EVALUATE, tmp, more[k]);
        cJSON *o = cJSON_Parse(r.out);
        if (!o)
            fail_msg("not JSON: %s", r.out);
        assert_keys(o, keys, "evaluate --json");
        cJSON_Delete(o);
        tu_result_free(&r);
    }
    // Without --json: a table with the baselines and the bound beside the policy.
    const char *a5[] = {"--policy", path, "--episodes", "10", NULL};
    tu_result r = tool_ok(EVALUATE, tmp, a5);
    const char *rows[] = {"10 held-out episodes, seed 0",
                          "linear",
                          "idle",
                          "random",
                          "pd",
                          "situation1",
                          "situation4",
                          "bound",
                          "ceiling"};
    for (size_t k = 0; k < sizeof rows / sizeof rows[0]; k++)
        if (!strstr(r.out, rows[k]))
            fail_msg("no '%s' in:\n%s", rows[k], r.out);
    tu_result_free(&r);
    tu_remove_tree(tmp);
}

/* Reads the row "name MEAN +- STD ..." of an evaluate table. */
static void table_row(const char *out, const char *name, double *mean, double *std)
{
    char want[64];
    snprintf(want, sizeof want, "\n%s ", name);
    const char *row = strstr(out, want);
    if (!row || sscanf(row + strlen(want), "%lf +- %lf", mean, std) != 2)
        fail_msg("no row %s in:\n%s", name, out);
}

static void evaluate_bound_and_ceiling_rows_show_their_mean_and_spread_over_the_episodes(void **state)
{
    (void)state;
    char tmp[1024];
    tu_tmpdir(tmp, sizeof tmp, "train");
    const char *args[] = {"--baseline", "pd", "--config", "builtin:takeoff-hard", "--episodes", "60",
                          "--seed",     "5",  NULL};
    tu_result r = tool_ok(EVALUATE, tmp, args);
    rg_model *m = tu_load_model("builtin:takeoff-hard");
    rg_policy *p = NULL;
    assert_int_equal(rg_policy_baseline(m, "pd", &p, NULL, 0), RG_OK);
    rg_info infos[60];
    rg_eval_stats st;
    rg_eval_opts o = RG_EVAL_OPTS_INIT;
    o.infos = infos;
    assert_int_equal(rg_evaluate(p, m, 60, 5, &o, &st), RG_OK);
    for (int k = 0; k < 2; k++) { // the bound, then the ceiling
        double sum = 0, var = 0, mean, std;
        for (int j = 0; j < 60; j++)
            sum += k ? infos[j].ceiling : infos[j].bound;
        for (int j = 0; j < 60; j++)
            var += pow((k ? infos[j].ceiling : infos[j].bound) - sum / 60, 2);
        table_row(r.out, k ? "ceiling" : "bound", &mean, &std);
        assert_true(fabs(mean - sum / 60) <= 0.005 && fabs(std - sqrt(var / 60)) <= 0.005);
        assert_true(std > 1); // the episodes' rockets and horizons differ
    }
    rg_policy_free(p);
    rg_model_free(m);
    tu_result_free(&r);
    tu_remove_tree(tmp);
}

static void evaluate_tasks_continuous_scores_each_rungs_continuous_form_as_its_config_would(void **state)
{
    (void)state;
    char tmp[1024];
    tu_tmpdir(tmp, sizeof tmp, "train");
    // --tasks continuous: one object keyed by each rung's continuous form, each what --config gives.
    const char *all[] = {"--baseline", "pd",     "--tasks", "continuous", "--episodes",
                         "20",         "--seed", "9",       "--json",     NULL};
    tu_result r = tool_ok(EVALUATE, tmp, all);
    cJSON *j = cJSON_Parse(r.out);
    assert_non_null(j);
    int forms = 0;
    for (const rg_rung *g; (g = rg_ladder_rung(forms)); forms++) {
        assert_non_null(g->continuous); // every rung has one today
        const char *name = g->continuous + strlen("builtin:");
        const char *one[] = {"--baseline", "pd",     "--config", g->continuous, "--episodes",
                             "20",         "--seed", "9",        "--json",      NULL};
        tu_result o = tool_ok(EVALUATE, tmp, one);
        cJSON *alone = cJSON_Parse(o.out);
        assert_true(cJSON_Compare(jobj(j, name), alone, 1));
        cJSON_Delete(alone);
        tu_result_free(&o);
    }
    assert_int_equal(cJSON_GetArraySize(j), forms);
    cJSON_Delete(j);
    tu_result_free(&r);
    // A form named beside a rung, in the list's order, one table each with the form's config and id.
    const char *two[] = {"--baseline", "pd", "--tasks", "takeoff-air-continuous,takeoff", "--episodes", "5", NULL};
    r = tool_ok(EVALUATE, tmp, two);
    const char *air = strstr(r.out, "takeoff-air-continuous (builtin:takeoff-air-continuous, "
                                    "RocketTakeoffAirContinuous-v0): 5 held-out"),
               *easy = strstr(r.out, "\ntakeoff (builtin:takeoff, RocketTakeoff-v0): 5 held-out");
    if (!air || !easy || easy < air)
        fail_msg("not two tables, takeoff-air-continuous first:\n%s", r.out);
    tu_result_free(&r);
    // Named twice, or unknown: exit 2, one line, nothing on stdout.
    const char *twice[] = {"--baseline", "pd", "--tasks", "takeoff-continuous,takeoff-continuous", NULL};
    const char *unknown[] = {"--baseline", "pd", "--tasks", "takeoff-hard-continuous-v0", NULL};
    const char *const *bad[] = {twice, unknown};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        r = tool(EVALUATE, tmp, bad[k]);
        assert_int_equal(r.status, 2);
        assert_string_equal(r.out, "");
        assert_non_null(strstr(r.err, "--tasks: "));
        tu_result_free(&r);
    }
    tu_remove_tree(tmp);
}

static void evaluate_tasks_scores_every_rung_as_its_own_config_would(void **state)
{
    (void)state;
    char tmp[1024];
    tu_tmpdir(tmp, sizeof tmp, "train");
    const char *list[] = {"--list-tasks", "--json", NULL};
    tu_result r = tool_ok(EVALUATE, tmp, list);
    cJSON *rungs = cJSON_Parse(r.out);
    assert_true(cJSON_IsArray(rungs));
    int n = 0;
    for (const rg_rung *g; (g = rg_ladder_rung(n)); n++) {
        const cJSON *o = cJSON_GetArrayItem(rungs, n);
        static const char *const keys[] = {"name", "config", "id", "continuous", "continuous_id", "summary", NULL};
        assert_keys(o, keys, "evaluate --list-tasks --json");
        const char *want[] = {g->name, g->config, g->gym_id, g->continuous, g->continuous_id, g->summary};
        for (int k = 0; keys[k]; k++) {
            const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, keys[k]);
            if (want[k])
                assert_string_equal(v->valuestring, want[k]);
            else
                assert_true(cJSON_IsNull(v)); // a rung without a continuous form
        }
    }
    assert_int_equal(cJSON_GetArraySize(rungs), n);
    cJSON_Delete(rungs);
    tu_result_free(&r);
    // The table: a line per rung, its fields in the JSON's order, "-" for none.
    const char *table[] = {"--list-tasks", NULL};
    r = tool_ok(EVALUATE, tmp, table);
    const char *line = strchr(r.out, '\n');
    for (int i = 0; i < n && line; i++) {
        const rg_rung *g = rg_ladder_rung(i);
        const char *cells[] = {g->name,
                               g->config,
                               g->gym_id,
                               g->continuous ? g->continuous : "-",
                               g->continuous_id ? g->continuous_id : "-",
                               g->summary};
        const char *at = line + 1;
        for (size_t k = 0; k < sizeof cells / sizeof cells[0]; k++) {
            at = strstr(at, cells[k]);
            assert_non_null(at);
            at += strlen(cells[k]);
        }
        assert_true(*at == '\n');
        line = at;
    }
    tu_result_free(&r);
    // --tasks all: one object keyed by rung, each what --config gives alone.
    const char *all[] = {"--baseline", "random", "--tasks", "all", "--episodes", "30", "--seed", "9", "--json", NULL};
    r = tool_ok(EVALUATE, tmp, all);
    cJSON *j = cJSON_Parse(r.out);
    assert_non_null(j);
    assert_int_equal(cJSON_GetArraySize(j), n);
    for (int i = 0; i < n; i++) {
        const char *one[] = {"--baseline", "random", "--config", rg_ladder_rung(i)->config,
                             "--episodes", "30",     "--seed",   "9",
                             "--json",     NULL};
        tu_result o = tool_ok(EVALUATE, tmp, one);
        cJSON *alone = cJSON_Parse(o.out);
        assert_true(cJSON_Compare(jobj(j, rg_ladder_rung(i)->name), alone, 1));
        cJSON_Delete(alone);
        tu_result_free(&o);
    }
    cJSON_Delete(j);
    tu_result_free(&r);
    // A list in its order, one table each.
    const char *two[] = {"--baseline", "pd", "--tasks", "takeoff-hard,takeoff", "--episodes", "5", NULL};
    r = tool_ok(EVALUATE, tmp, two);
    const char *hard = strstr(r.out, "takeoff-hard (builtin:takeoff-hard, RocketTakeoffHard-v0): 5 held-out"),
               *easy = strstr(r.out, "\ntakeoff (builtin:takeoff, RocketTakeoff-v0): 5 held-out");
    if (!hard || !easy || easy < hard)
        fail_msg("not two tables, takeoff-hard first:\n%s", r.out);
    tu_result_free(&r);
    // A policy of takeoff fits takeoff alone: on every rung it is refused before any output.
    char dir[1200], path[1300];
    snprintf(dir, sizeof dir, "%s/run", tmp);
    train(tmp, dir, "linear", "1000", "0", "2", "1", NULL, NULL);
    snprintf(path, sizeof path, "%s/policy.json", dir);
    const char *fits[] = {"--policy", path, "--tasks", "takeoff", "--episodes", "5", NULL};
    r = tool_ok(EVALUATE, tmp, fits);
    assert_non_null(strstr(r.out, "\nlinear "));
    assert_non_null(strstr(r.out, "\nceiling "));
    tu_result_free(&r);
    const char *misfit[] = {"--policy", path, "--tasks", "all", "--episodes", "5", "--json", NULL};
    r = tool(EVALUATE, tmp, misfit);
    if (r.status != 2 || r.out[0] || !strstr(r.err, "takeoff-hard"))
        fail_msg("exit %d, stdout '%s', stderr '%s'", r.status, r.out, r.err);
    tu_result_free(&r);
    tu_remove_tree(tmp);
}

static void evaluate_trajectory_out_writes_simulates_csv_gzipped(void **state)
{
    (void)state;
    char tmp[1024], dir[1200], path[1300], gz[1300], plain[1300];
    tu_tmpdir(tmp, sizeof tmp, "train");
    snprintf(dir, sizeof dir, "%s/run", tmp);
    train(tmp, dir, "linear", "1000", "0", "2", "1", NULL, NULL);
    snprintf(path, sizeof path, "%s/policy.json", dir);
    snprintf(gz, sizeof gz, "%s/traj.csv.gz", tmp);
    snprintf(plain, sizeof plain, "%s/traj.csv", tmp);
    const char *a1[] = {"--policy", path, "--episodes", "5", "--trajectory-out", gz, NULL};
    const char *a2[] = {"--policy", path, "--episodes", "5", "--trajectory-out", plain, "--threads", "2", NULL};
    tu_result r = tool_ok(EVALUATE, tmp, a1);
    tu_result_free(&r);
    r = tool_ok(EVALUATE, tmp, a2);
    tu_result_free(&r);
    size_t nz, np;
    char *tz = tu_read_file(gz, &nz), *tp = tu_read_file(plain, &np);
    assert_non_null(tz);
    assert_non_null(tp);
    assert_true(nz > 2 && (unsigned char)tz[0] == 0x1f && (unsigned char)tz[1] == 0x8b); // gzip magic
    gzFile g = gzopen(gz, "rb");
    assert_non_null(g);
    char *dec = malloc(np + 2);
    int got = gzread(g, dec, (unsigned)(np + 1));
    assert_int_equal(gzclose(g), Z_OK);
    assert_int_equal(got, (int)np);
    assert_memory_equal(dec, tp, np); // the same CSV
    assert_memory_equal(tp, FULL_HEADER "\n", strlen(FULL_HEADER) + 1);
    // rows: t from 0 in steps of dt, 19 numbers and the engines; the episode's steps + 1 rows
    rg_model *m = tu_load_model("builtin:takeoff");
    double dt = rg_model_dt(m);
    int rows = 0;
    for (char *line = strchr(tp, '\n') + 1; *line; rows++) {
        char *end = strchr(line, '\n'), *q = line;
        assert_non_null(end);
        for (int k = 0; k < 19; k++) {
            char *e;
            double v = strtod(q, &e);
            assert_true(e > q && *e == ',');
            if (k == 0)
                assert_true(fabs(v - rows * dt) < 1e-9);
            q = e + 1;
        }
        assert_true(end > q && !memchr(q, ',', (size_t)(end - q)));
        line = end + 1;
    }
    rg_policy *p;
    char err[RG_ERRLEN];
    if (rg_policy_load(path, m, &p, err, sizeof err))
        fail_msg("%s", err);
    rg_info info;
    rg_eval_stats st;
    assert_int_equal(tu_evaluate(p, m, 1, 0, 1, &st, NULL, &info, NULL), RG_OK);
    assert_int_equal(rows, info.steps + 1);
    rg_policy_free(p);
    rg_model_free(m);
    free(dec);
    free(tz);
    free(tp);
    tu_remove_tree(tmp);
}

/* ---- bad policy files: one table ---- */

enum { NONE, SET, DEL, FLIP, BADCHAR, CUT, NANTABLE, TRUNCATE, TEXT, MISSING };
enum { LIN, TAB };

typedef struct bad_case {
    const char *name;
    int src;            // LIN or TAB: which trained policy.json to start from
    int op;             // what to do to it
    const char *path;   // the member (a.b[1][2]) SET, DEL, FLIP, BADCHAR, CUT act on
    const char *value;  // SET: JSON text; TEXT: the whole file
    const char *config; // --config, or NULL for the embedded one
    const char *key;    // what the message must name besides the file
} bad_case;

static const bad_case BAD[] = {
    {"takeoff policy, takeoff-hard config", LIN, NONE, NULL, NULL, "builtin:takeoff-hard", "obs_size"},
    {"takeoff policy, paper config", LIN, NONE, NULL, NULL, "builtin:paper", "action_count"},
    {"tabular policy, paper config", TAB, NONE, NULL, NULL, "builtin:paper", "action_count"},
    {"tabular policy, takeoff-hard config", TAB, NONE, NULL, NULL, "builtin:takeoff-hard", "obs_size"},
    {"unknown kind", LIN, SET, "kind", "\"quadratic\"", NULL, "kind"},
    {"kind without its section", LIN, SET, "kind", "\"tabular\"", NULL, "tabular"},
    {"unknown version", LIN, SET, "version", "2", NULL, "version"},
    {"version zero", TAB, SET, "version", "0", NULL, "version"},
    {"version as a string", LIN, SET, "version", "\"1\"", NULL, "version"},
    {"wrong format string", LIN, SET, "format", "\"rocketgym-schedules\"", NULL, "format"},
    {"format not a string", LIN, SET, "format", "3", NULL, "format"},
    {"unknown top-level key", LIN, SET, "weights", "[]", NULL, "weights"},
    {"unknown key in linear", LIN, SET, "linear.bias", "[]", NULL, "linear.bias"},
    {"unknown key in tabular", TAB, SET, "tabular.table", "\"\"", NULL, "tabular.table"},
    {"corrupted zlib table", TAB, FLIP, "tabular.table_float32_zlib_base64", NULL, NULL,
     "tabular.table_float32_zlib_base64"},
    {"non-base64 character in the table", TAB, BADCHAR, "tabular.table_float32_zlib_base64", NULL, NULL,
     "tabular.table_float32_zlib_base64"},
    {"truncated table text", TAB, CUT, "tabular.table_float32_zlib_base64", NULL, NULL,
     "tabular.table_float32_zlib_base64"},
    {"empty table text", TAB, SET, "tabular.table_float32_zlib_base64", "\"\"", NULL,
     "tabular.table_float32_zlib_base64"},
    {"table not a string", TAB, SET, "tabular.table_float32_zlib_base64", "7", NULL,
     "tabular.table_float32_zlib_base64"},
    {"table holding a NaN", TAB, NANTABLE, "tabular.table_float32_zlib_base64", NULL, NULL,
     "tabular.table_float32_zlib_base64"},
    {"values count of other bins", TAB, SET, "tabular.values", "100", NULL, "tabular.values"},
    {"bins that change the table size", TAB, SET, "tabular.bins[0]", "6", NULL, "tabular.values"},
    {"zero bins", TAB, SET, "tabular.bins[0]", "0", NULL, "tabular.bins[0]"},
    {"fractional bins", TAB, SET, "tabular.bins[2]", "6.5", NULL, "tabular.bins[2]"},
    {"low above high", TAB, SET, "tabular.low[1]", "1", NULL, "tabular.low[1]"},
    {"unknown observation element", TAB, SET, "tabular.elements[1]", "\"warp\"", NULL, "tabular.elements[1]"},
    {"bins of other length", TAB, DEL, "tabular.bins[3]", NULL, NULL, "tabular.bins"},
    {"truncated file", LIN, TRUNCATE, NULL, NULL, NULL, "line"},
    {"truncated tabular file", TAB, TRUNCATE, NULL, NULL, NULL, "line"},
    {"empty file", LIN, TEXT, NULL, "", NULL, "empty file"},
    {"not an object", LIN, TEXT, NULL, "[1, 2]\n", NULL, "top level"},
    {"trailing garbage", LIN, TEXT, NULL, "{\"format\": \"rocketgym-policy\"} x\n", NULL, "line 1"},
    {"non-number weight", LIN, SET, "linear.weights[0][3]", "\"abc\"", NULL, "linear.weights[0][3]"},
    {"null weight", LIN, SET, "linear.weights[2][0]", "null", NULL, "linear.weights[2][0]"},
    {"weight as an array", LIN, SET, "linear.weights[1][1]", "[1]", NULL, "linear.weights[1][1]"},
    {"short weight row", LIN, DEL, "linear.weights[1][0]", NULL, NULL, "linear.weights[1]"},
    {"a weight row too few", LIN, DEL, "linear.weights[3]", NULL, NULL, "linear.weights"},
    {"non-number mean", LIN, SET, "linear.obs_mean[5]", "true", NULL, "linear.obs_mean[5]"},
    {"zero std", LIN, SET, "linear.obs_std[2]", "0", NULL, "linear.obs_std[2]"},
    {"negative std", LIN, SET, "linear.obs_std[0]", "-1", NULL, "linear.obs_std[0]"},
    {"short mean", LIN, DEL, "linear.obs_mean[0]", NULL, NULL, "linear.obs_mean"},
    {"missing weights", LIN, DEL, "linear.weights", NULL, NULL, "linear.weights"},
    {"missing obs_std", LIN, DEL, "linear.obs_std", NULL, NULL, "linear.obs_std"},
    {"missing linear section", LIN, DEL, "linear", NULL, NULL, "linear"},
    {"missing tabular section", TAB, DEL, "tabular", NULL, NULL, "tabular"},
    {"missing format", LIN, DEL, "format", NULL, NULL, "format"},
    {"missing version", LIN, DEL, "version", NULL, NULL, "version"},
    {"missing kind", LIN, DEL, "kind", NULL, NULL, "kind"},
    {"missing obs_size", LIN, DEL, "obs_size", NULL, NULL, "obs_size"},
    {"missing action_count", TAB, DEL, "action_count", NULL, NULL, "action_count"},
    {"missing embedded config", LIN, DEL, "config", NULL, NULL, "config"},
    {"bad embedded config", LIN, SET, "config.warp_drive", "1", NULL, "warp_drive"},
    {"missing values", TAB, DEL, "tabular.values", NULL, NULL, "tabular.values"},
    {"missing table", TAB, DEL, "tabular.table_float32_zlib_base64", NULL, NULL, "tabular.table_float32_zlib_base64"},
    {"missing elements", TAB, DEL, "tabular.elements", NULL, NULL, "tabular.elements"},
    {"missing file", LIN, MISSING, NULL, NULL, NULL, ""},
};

/* Finds the member at path ("a.b[1][2]"); *parent gets its container. NULL when absent. */
static cJSON *find_member(cJSON *root, const char *path, cJSON **parent, char *last, size_t lastlen, int *index)
{
    cJSON *cur = root, *par = NULL;
    const char *p = path;
    *index = -1;
    while (*p) {
        par = cur;
        if (*p == '[') {
            *index = atoi(p + 1);
            cur = cur ? cJSON_GetArrayItem(cur, *index) : NULL;
            p = strchr(p, ']') + 1;
        } else {
            if (*p == '.')
                p++;
            size_t n = strcspn(p, ".[");
            snprintf(last, lastlen, "%.*s", (int)n, p);
            *index = -1;
            cur = cur ? cJSON_GetObjectItemCaseSensitive(cur, last) : NULL;
            p += n;
        }
    }
    *parent = par;
    return cur;
}

/* Writes the bad file of case c (from the linear or tabular source text) to out. */
static void make_bad_file(const bad_case *c, const char *src, const char *out)
{
    size_t n = strlen(src);
    if (c->op == MISSING)
        return;
    if (c->op == NONE) {
        tu_write_file(out, src, n);
        return;
    }
    if (c->op == TRUNCATE) {
        tu_write_file(out, src, n / 2);
        return;
    }
    if (c->op == TEXT) {
        tu_write_file(out, c->value, strlen(c->value));
        return;
    }
    cJSON *root = cJSON_Parse(src), *parent, *item;
    assert_non_null(root);
    char last[128];
    int index;
    item = find_member(root, c->path, &parent, last, sizeof last, &index);
    assert_non_null(parent);
    if (c->op == SET) {
        cJSON *v = cJSON_Parse(c->value);
        assert_non_null(v);
        if (!item)
            cJSON_AddItemToObject(parent, last, v);
        else if (index >= 0)
            cJSON_ReplaceItemInArray(parent, index, v);
        else
            cJSON_ReplaceItemInObjectCaseSensitive(parent, last, v);
    } else if (c->op == DEL) {
        assert_non_null(item);
        if (index >= 0)
            cJSON_DeleteItemFromArray(parent, index);
        else
            cJSON_DeleteItemFromObjectCaseSensitive(parent, last);
    } else {
        assert_true(cJSON_IsString(item));
        char *s = item->valuestring;
        size_t len = strlen(s);
        assert_true(len > 64);
        static const char b64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        if (c->op == FLIP) { // other valid base64 characters in the middle
            for (size_t i = len / 2; i < len / 2 + 6; i++)
                s[i] = b64[(strchr(b64, s[i]) - b64 + 17) % 64];
        } else if (c->op == BADCHAR) {
            s[len / 3] = '!';
        } else if (c->op == CUT) {
            s[len - 5] = '\0';
        } else { // NANTABLE: a well-formed table of the right size with one NaN
            const cJSON *values = cJSON_GetObjectItemCaseSensitive(parent, "values");
            size_t nv = (size_t)values->valuedouble;
            float *q = calloc(nv, sizeof *q);
            q[nv / 2] = NAN;
            char *packed = rg_pack(q, nv * sizeof *q);
            assert_non_null(packed);
            cJSON_ReplaceItemInObjectCaseSensitive(parent, last, cJSON_CreateString(packed));
            free(packed);
            free(q);
        }
    }
    char *text = cJSON_Print(root);
    tu_write_file(out, text, strlen(text));
    free(text);
    cJSON_Delete(root);
}

static void evaluate_bad_policy_files_exit_2_with_one_line_naming_file_and_key(void **state)
{
    (void)state;
    char tmp[1024], lin[1200], tab[1200], path[1300], traj[1300];
    tu_tmpdir(tmp, sizeof tmp, "train");
    snprintf(lin, sizeof lin, "%s/lin", tmp);
    snprintf(tab, sizeof tab, "%s/tab", tmp);
    train(tmp, lin, "linear", "200", "0", "1", "1", "--eval-episodes=5", NULL);
    train(tmp, tab, "tabular", "200", "0", "1", "1", "--eval-episodes=5", NULL);
    char p1[1300], p2[1300];
    snprintf(p1, sizeof p1, "%s/policy.json", lin);
    snprintf(p2, sizeof p2, "%s/policy.json", tab);
    char *src[2] = {tu_read_file(p1, NULL), tu_read_file(p2, NULL)};
    assert_non_null(src[0]);
    assert_non_null(src[1]);
    snprintf(traj, sizeof traj, "%s/traj.csv", tmp);
    int failed = 0;
    for (size_t k = 0; k < sizeof BAD / sizeof BAD[0]; k++) {
        const bad_case *c = &BAD[k];
        snprintf(path, sizeof path, "%s/bad-%02zu.json", tmp, k);
        make_bad_file(c, src[c->src], path);
        // The library: an error naming the file and the key, and no policy.
        // (Without a config: the file's own, as evaluate builds it.)
        rg_model *m = c->config ? tu_load_model(c->config) : NULL;
        rg_policy *p = (rg_policy *)&failed;
        char err[RG_ERRLEN] = "";
        int rc = m ? RG_OK : rg_policy_config(path, &m, err, sizeof err);
        if (rc)
            p = NULL; // (no load to report on)
        else
            rc = rg_policy_load(path, m, &p, err, sizeof err);
        if (rc == 0 || p || strncmp(err, path, strlen(path)) != 0 || !strstr(err, c->key) || strchr(err, '\n')) {
            fprintf(stderr, "case '%s': rg_policy_load returned %d, policy %p, message '%s'\n", c->name, rc, (void *)p,
                    err);
            failed++;
        }
        rg_policy_free(p == (rg_policy *)&failed ? NULL : p);
        rg_model_free(m);
        // The tool: exit 2, nothing on stdout, no trajectory file, one line on stderr naming both.
        const char *args[] = {
            "--policy", path, "--episodes", "3", "--trajectory-out", traj, c->config ? "--config" : NULL,
            c->config,  NULL};
        tu_result r = tool(EVALUATE, tmp, args);
        size_t el = strlen(r.err);
        int one_line = el > 0 && r.err[el - 1] == '\n' && strchr(r.err, '\n') == r.err + el - 1;
        if (r.status != 2 || r.out[0] || tu_exists(traj) || !one_line || strncmp(r.err, "evaluate: ", 10) != 0 ||
            !strstr(r.err, path) || !strstr(r.err, c->key)) {
            fprintf(stderr, "case '%s': evaluate exited %d, stdout '%s', stderr '%s'\n", c->name, r.status, r.out,
                    r.err);
            failed++;
        }
        tu_result_free(&r);
        unlink(traj);
    }
    free(src[0]);
    free(src[1]);
    assert_int_equal(failed, 0);
    tu_remove_tree(tmp);
}

/* ---- usage errors ---- */

static void train_usage_errors_exit_2_without_output(void **state)
{
    (void)state;
    char tmp[1024], out[1200], empty[1200], plain[1200], done[1200], path[1300];
    tu_tmpdir(tmp, sizeof tmp, "train");
    snprintf(out, sizeof out, "%s/out", tmp);
    snprintf(empty, sizeof empty, "%s/empty", tmp);
    snprintf(plain, sizeof plain, "%s/plain", tmp);
    snprintf(done, sizeof done, "%s/done", tmp);
    assert_int_equal(mkdir(empty, 0777), 0);
    // a run, and a directory whose policy.json is a policy without trainer state
    train(tmp, done, "linear", "200", "0", "1", "1", "--eval-episodes=5", NULL);
    assert_int_equal(mkdir(plain, 0777), 0);
    snprintf(path, sizeof path, "%s/policy.json", done);
    cJSON *doc = read_json(path);
    cJSON_DeleteItemFromObjectCaseSensitive(doc, "trainer");
    char *text = cJSON_Print(doc);
    snprintf(path, sizeof path, "%s/policy.json", plain);
    tu_write_file(path, text, strlen(text));
    free(text);
    cJSON_Delete(doc);
    snprintf(path, sizeof path, "%s/progress.csv", done);
    char pp[1300];
    snprintf(pp, sizeof pp, "%s/progress.csv", plain);
    copy_file(path, pp);
    struct {
        const char *args[12];
        const char *says; // in the message
    } cases[] = {
        {{"--episodes", "0", "--out", out}, "--episodes"},
        {{"--episodes", "-5", "--out", out}, "--episodes"},
        {{"--episodes", "1e99", "--out", out}, "--episodes"},
        {{"--episodes", "99999999999999999999", "--out", out}, "--episodes"},
        {{"--episodes", "3000x", "--out", out}, "--episodes"},
        {{"--episodes", "", "--out", out}, "--episodes"},
        {{"--out", out}, "--episodes N is required"},
        {{"--episodes"}, "missing value"},
        {{"--episodes", "3000", "--threads", "0", "--out", out}, "--threads"},
        {{"--episodes", "3000", "--threads", "10000", "--out", out}, "--threads"},
        {{"--episodes", "3000", "--threads", "two", "--out", out}, "--threads"},
        {{"--episodes", "3000", "--agent", "dqn", "--out", out}, "dqn"},
        {{"--episodes", "3000", "--set", "warp=1", "--out", out}, "warp"},
        {{"--episodes", "3000", "--set", "directions", "--out", out}, "KEY=VALUE"},
        {{"--episodes", "3000", "--set", "directions=0", "--out", out}, "directions"},
        {{"--episodes", "3000", "--set", "step_size=-1", "--out", out}, "step_size"},
        {{"--episodes", "3000", "--set", "top=20", "--out", out}, "top"}, // top > directions
        {{"--episodes", "3000", "--agent", "tabular", "--set", "method=dqn", "--out", out}, "method"},
        {{"--episodes", "3000", "--agent", "tabular", "--set", "gamma=2", "--out", out}, "gamma"},
        {{"--episodes", "3000", "--seed", "-1", "--out", out}, "--seed"},
        {{"--episodes", "3000", "--eval-every", "-1", "--out", out}, "--eval-every"},
        {{"--episodes", "3000", "--eval-episodes", "0", "--out", out}, "--eval-episodes"},
        {{"--episodes", "3000", "--config", "builtin:nope", "--out", out}, "nope"},
        {{"--episodes", "3000", "--out", out, "extra"}, "extra"},
        {{"--episodes", "3000", "--frobnicate", "--out", out}, "--frobnicate"},
        {{"--episodes", "100", "--out", out}, "too few"},
        {{"--episodes", "3000", "--eval-episodes", "1000", "--out", out}, "too few"},
        {{"--resume", done, "--episodes", "3000"}, "--resume"},
        {{"--resume", done, "--seed", "1"}, "--resume"},
        {{"--resume", done, "--agent", "tabular"}, "--resume"},
        {{"--resume", done, "--out", out}, "--resume"},
        {{"--resume", done, "--set", "top=2"}, "--resume"},
        {{"--resume", empty}, "policy.json"},
        {{"--resume", out}, "policy.json"},
        {{"--resume", plain}, "trainer"},
    };
    int failed = 0;
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        tu_result r = tool(TRAIN, tmp, cases[k].args);
        if (r.status != 2 || r.out[0] || tu_exists(out) || !strstr(r.err, cases[k].says) ||
            strncmp(r.err, "train: ", 7) != 0) {
            fprintf(stderr, "case %zu (%s %s): exit %d, stdout '%s', stderr '%s'\n", k, cases[k].args[0],
                    cases[k].args[1] ? cases[k].args[1] : "", r.status, r.out, r.err);
            failed++;
        }
        tu_result_free(&r);
    }
    assert_int_equal(failed, 0);
    tu_remove_tree(tmp);
}

/* A budget below the minimum names the minimum, rg_train_conf_min_episodes. */
/* ---- extreme values, and who owns a run directory ---- */

/* Writes configs/takeoff.json with its first `old` replaced by `new` into path. */
static void write_config(const char *path, const char *old, const char *new)
{
    size_t n;
    char *t = tu_read_file(RG_SOURCE_DIR "/configs/takeoff.json", &n);
    assert_non_null(t);
    char *at = strstr(t, old);
    if (!at)
        fail_msg("configs/takeoff.json has no '%s'", old);
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fwrite(t, 1, (size_t)(at - t), f);
    fputs(new, f);
    fputs(at + strlen(old), f);
    assert_int_equal(fclose(f), 0);
    free(t);
}

/* A valid config with huge forces or penalties: the rows (up to 300-digit numbers) are written
 * whole, and a run stopped at a checkpoint resumes from its own files to the uninterrupted end. */
static void check_huge_values(const char *old, const char *new)
{
    char tmp[1024], a[1200], b[1200], config[1200], err[RG_ERRLEN];
    tu_tmpdir(tmp, sizeof tmp, "train");
    snprintf(a, sizeof a, "%s/a", tmp);
    snprintf(b, sizeof b, "%s/b", tmp);
    snprintf(config, sizeof config, "%s/huge.json", tmp);
    write_config(config, old, new);
    char cfg[1300];
    snprintf(cfg, sizeof cfg, "--config=%s", config);
    train(tmp, a, "linear", "1500", "300", "4", "1", cfg, NULL);
    rg_model *m = tu_load_model(config);
    rg_train_opts o = tu_train_opts(RG_AGENT_LINEAR, 1500, 300, 20, 4);
    rg_trainer *t = tu_trainer(m, &o);
    stopper st = {700, 0};
    assert_int_equal(rg_train_run(t, b, stop_at, &st, err, sizeof err), 7);
    rg_train_free(t);
    rg_model_free(m);
    const char *resume[] = {"--resume", b, "--quiet", NULL};
    tu_result r = tool_ok(TRAIN, tmp, resume);
    tu_result_free(&r);
    assert_same_run(a, b);
    // Some row holds a number of over 100 digits, and every row is whole.
    char path[1300];
    snprintf(path, sizeof path, "%s/progress.csv", a);
    char *csv = tu_read_file(path, NULL);
    assert_non_null(csv);
    size_t longest = 0;
    for (char *line = csv, *end; (end = strchr(line, '\n')); line = end + 1)
        longest = (size_t)(end - line) > longest ? (size_t)(end - line) : longest;
    assert_true(longest > 160); // the 160-byte row buffer this used to overrun
    assert_memory_equal(strchr(csv, '\0') - 1, "\n", 1);
    free(csv);
    tu_remove_tree(tmp);
}

static void train_huge_forces_are_written_whole_and_resumed(void **state)
{
    (void)state;
    check_huge_values("[{\"triangular\": [19000, 21000, 23000]}, 0, 0]", "[1e200, 0, 0]");
}

static void train_huge_failure_penalties_are_written_whole_and_resumed(void **state)
{
    (void)state;
    check_huge_values("\"failure\": \"forfeit\"", "\"failure\": \"penalty\", \"failure_penalty\": 1e140");
}

/* A second train or --resume on a directory a live train holds exits 2 naming that process. */
static void train_refuses_a_directory_in_use_by_another_process(void **state)
{
    (void)state;
    char tmp[1024], dir[1200], ckpt[1300], lock[1300], capture[1200], want[1300];
    tu_tmpdir(tmp, sizeof tmp, "train");
    snprintf(dir, sizeof dir, "%s/run", tmp);
    snprintf(ckpt, sizeof ckpt, "%s/policy.json", dir);
    snprintf(lock, sizeof lock, "%s/.lock", dir);
    snprintf(capture, sizeof capture, "%s/first", tmp);
    const char *first[] = {"--episodes", "100000000", "--eval-every", "200", "--eval-episodes", "5",
                           "--out",      dir,         "--quiet",      NULL};
    pid_t pid = tu_spawn(TRAIN, first, capture);
    struct timespec nap = {0, 1000000}; // 1 ms
    for (int i = 0; i < 20000 && !tu_exists(ckpt); i++)
        nanosleep(&nap, NULL);
    assert_true(tu_exists(ckpt));
    snprintf(want, sizeof want, "train: %s is in use by process %d", dir, (int)pid);
    const char *second[] = {"--episodes", "3000", "--eval-episodes", "5", "--out", dir, "--quiet", NULL};
    const char *again[] = {"--episodes", "3000", "--eval-episodes", "5", "--out", dir, "--overwrite", "--quiet", NULL};
    const char *resume[] = {"--resume", dir, "--quiet", NULL};
    const char *const *cases[] = {second, again, resume};
    for (int k = 0; k < 3; k++) {
        tu_result r = tool(TRAIN, tmp, cases[k]);
        if (r.status != 2 || !strstr(r.err, want)) {
            kill(pid, SIGKILL); // never leave the 10^8-episode run behind
            tu_result w = tu_wait(pid, capture);
            tu_result_free(&w);
            fail_msg("case %d: exit %d, stderr '%s', expected exit 2 and '%s'", k, r.status, r.err, want);
        }
        tu_result_free(&r);
    }
    kill(pid, SIGKILL);
    tu_result r = tu_wait(pid, capture);
    assert_int_equal(r.signal, SIGKILL); // it was alive throughout
    tu_result_free(&r);
    // Its lock died with it: the run resumes (and is refused only by its size, not its owner).
    const char *check[] = {"--resume", dir, "--quiet", NULL};
    pid = tu_spawn(TRAIN, check, capture);
    nanosleep(&(struct timespec){0, 300000000}, NULL);
    kill(pid, SIGKILL);
    r = tu_wait(pid, capture);
    assert_int_equal(r.signal, SIGKILL); // still running: it took the directory
    tu_result_free(&r);
    tu_remove_tree(tmp);
}

/* A fresh run into a directory holding another run is refused (the run untouched), unless
 * --overwrite, which gives the same files as a run into an empty directory. */
static void train_refuses_a_directory_holding_another_run_unless_overwrite(void **state)
{
    (void)state;
    char tmp[1024], a[1200], b[1200], pa[1300], copy[1300];
    tu_tmpdir(tmp, sizeof tmp, "train");
    snprintf(a, sizeof a, "%s/a", tmp);
    snprintf(b, sizeof b, "%s/b", tmp);
    snprintf(pa, sizeof pa, "%s/policy.json", a);
    snprintf(copy, sizeof copy, "%s/before.json", tmp);
    train(tmp, a, "linear", "1200", "400", "1", "1", NULL, NULL);
    copy_file(pa, copy);
    const char *args[] = {"--episodes", "1200", "--eval-every", "400", "--eval-episodes", "20",
                          "--seed",     "2",    "--out",        a,     "--quiet",         NULL,
                          NULL};
    tu_result r = tool(TRAIN, tmp, args);
    assert_int_equal(r.status, 2);
    if (!strstr(r.err, "already holds a run"))
        fail_msg("stderr '%s'", r.err);
    tu_result_free(&r);
    assert_same_file(pa, copy);
    args[11] = "--overwrite";
    r = tool_ok(TRAIN, tmp, args);
    tu_result_free(&r);
    train(tmp, b, "linear", "1200", "400", "2", "1", NULL, NULL);
    assert_same_run(a, b);
    tu_remove_tree(tmp);
}

/* Links in a run directory are not followed: a .lock link is refused, a progress.csv link is
 * replaced by the run's own file; their targets stay untouched. */
static void train_does_not_write_through_links_in_its_run_directory(void **state)
{
    (void)state;
    char tmp[1024], dir[1200], victim[1200], link[1300];
    tu_tmpdir(tmp, sizeof tmp, "train");
    snprintf(dir, sizeof dir, "%s/run", tmp);
    snprintf(victim, sizeof victim, "%s/victim", tmp);
    tu_write_file(victim, "keep\n", 5);
    assert_int_equal(mkdir(dir, 0777), 0);
    snprintf(link, sizeof link, "%s/.lock", dir);
    assert_int_equal(symlink(victim, link), 0);
    const char *args[] = {"--episodes", "1200", "--eval-episodes", "10", "--out", dir, "--quiet", NULL};
    tu_result r = tool(TRAIN, tmp, args);
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, ".lock: cannot open"));
    tu_result_free(&r);
    assert_int_equal(unlink(link), 0);
    snprintf(link, sizeof link, "%s/progress.csv", dir);
    assert_int_equal(symlink(victim, link), 0);
    r = tool_ok(TRAIN, tmp, args);
    tu_result_free(&r);
    char *t = tu_read_file(victim, NULL);
    assert_string_equal(t, "keep\n");
    free(t);
    struct stat st;
    assert_int_equal(lstat(link, &st), 0);
    assert_true(S_ISREG(st.st_mode));
    tu_remove_tree(tmp);
}

static void train_too_small_budget_names_the_minimum(void **state)
{
    (void)state;
    char tmp[1024], out[1200], want[200];
    tu_tmpdir(tmp, sizeof tmp, "train");
    snprintf(out, sizeof out, "%s/out", tmp);
    rg_model *m = tu_load_model("builtin:takeoff");
    const char *agents[] = {"linear", "tabular"};
    for (int k = 0; k < 2; k++) {
        rg_train_conf o;
        rg_train_conf_defaults(&o, k, m);
        o.eval_episodes = 30;
        int64_t min = rg_train_conf_min_episodes(&o);
        char below[32], at[32];
        snprintf(below, sizeof below, "%lld", (long long)(min - 1));
        snprintf(at, sizeof at, "%lld", (long long)min);
        const char *args[] = {"--agent", agents[k], "--episodes", below,     "--eval-episodes",
                              "30",      "--out",   out,          "--quiet", NULL};
        tu_result r = tool(TRAIN, tmp, args);
        assert_int_equal(r.status, 2);
        assert_string_equal(r.out, "");
        snprintf(want, sizeof want, "--episodes %s is too few: these settings need at least %s", below, at);
        if (!strstr(r.err, want))
            fail_msg("expected '%s' in '%s'", want, r.err);
        assert_false(tu_exists(out));
        tu_result_free(&r);
        args[3] = at; // the minimum is enough
        r = tool_ok(TRAIN, tmp, args);
        tu_result_free(&r);
        tu_remove_tree(out);
    }
    rg_model_free(m);
    tu_remove_tree(tmp);
}

static void evaluate_usage_errors_exit_2_without_output(void **state)
{
    (void)state;
    char tmp[1024];
    tu_tmpdir(tmp, sizeof tmp, "train");
    struct {
        const char *args[10];
        const char *says;
    } cases[] = {
        {{"--episodes", "10"}, "exactly one"},
        {{"--baseline", "pd", "--baseline", "idle"}, "exactly one"},
        {{"--baseline", "pd", "--policy", "x.json"}, "exactly one"},
        {{"--baseline", "greedy"}, "greedy"},
        {{"--baseline", "pd", "--episodes", "0"}, "--episodes"},
        {{"--baseline", "pd", "--episodes", "10000001"}, "--episodes"},
        {{"--baseline", "pd", "--threads", "0"}, "--threads"},
        {{"--baseline", "pd", "--seed", "x"}, "--seed"},
        {{"--baseline", "pd", "--config", "builtin:nope"}, "nope"},
        {{"--baseline", "pd", "extra"}, "extra"},
        {{"--baseline", "situation1", "--config", RG_SOURCE_DIR "/configs/missing.json"}, "missing.json"},
        {{"--schedule", "/nonexistent/schedules.json"}, "/nonexistent/schedules.json"},
        {{"--list-tasks", "--baseline", "pd"}, "exactly one"},
        {{"--baseline", "pd", "--tasks", "takeoff,nope"}, "'nope'"},
        {{"--baseline", "pd", "--tasks", "takeoff,"}, "no task ''"},
        {{"--baseline", "pd", "--tasks", "takeoff,takeoff"}, "twice"},
        {{"--baseline", "pd", "--tasks", "all", "--config", "builtin:takeoff"}, "not with --config"},
        {{"--schedule", "s.json", "--tasks", "all"}, "not with --schedule"},
        {{"--baseline", "pd", "--tasks", "all", "--video", "v.gif"}, "not with --video"},
        {{"--baseline", "pd", "--tasks", "all", "--trajectory-out", "t.csv"}, "not with --trajectory-out"},
    };
    int failed = 0;
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        tu_result r = tool(EVALUATE, tmp, cases[k].args);
        if (r.status != 2 || r.out[0] || !strstr(r.err, cases[k].says)) {
            fprintf(stderr, "case %zu: exit %d, stdout '%s', stderr '%s'\n", k, r.status, r.out, r.err);
            failed++;
        }
        tu_result_free(&r);
    }
    assert_int_equal(failed, 0);
    tu_remove_tree(tmp);
}

static void train_and_evaluate_help_lists_every_option(void **state)
{
    (void)state;
    char tmp[1024];
    tu_tmpdir(tmp, sizeof tmp, "train");
    const char *train_opts[] = {
        "--config",       "--agent",         "--episodes",    "--seed",         "--threads",    "--out",
        "--eval-every",   "--eval-episodes", "--set",         "--resume",       "--quiet",      "--help",
        "--version",      "policy.json",     "progress.csv",  "schedules.json", "summary.json", PROGRESS_HEADER,
        "Exit status",    "--overwrite",     "linear agent:", "directions",     "top",          "step_size",
        "noise",          "tabular agent:",  "method",        "envs",           "alpha_end",    "epsilon_end",
        "decay_fraction", "gamma",           "bins",          "1 to directions"};
    const char *eval_opts[] = {"--policy",  "--schedule",  "--baseline", "--config",         "--episodes",
                               "--seed",    "--threads",   "--json",     "--trajectory-out", "--help",
                               "--version", "Exit status", "--tasks",    "--list-tasks"};
    const char *help[] = {"--help", NULL}, *version[] = {"--version", NULL};
    tu_result r = tool_ok(TRAIN, tmp, help);
    for (size_t k = 0; k < sizeof train_opts / sizeof train_opts[0]; k++)
        if (!strstr(r.out, train_opts[k]))
            fail_msg("train --help does not mention %s", train_opts[k]);
    tu_result_free(&r);
    r = tool_ok(EVALUATE, tmp, help);
    for (size_t k = 0; k < sizeof eval_opts / sizeof eval_opts[0]; k++)
        if (!strstr(r.out, eval_opts[k]))
            fail_msg("evaluate --help does not mention %s", eval_opts[k]);
    tu_result_free(&r);
    char want[64];
    snprintf(want, sizeof want, "train (rocketgym) %s\n", rg_version());
    r = tool_ok(TRAIN, tmp, version);
    assert_string_equal(r.out, want);
    tu_result_free(&r);
    snprintf(want, sizeof want, "evaluate (rocketgym) %s\n", rg_version());
    r = tool_ok(EVALUATE, tmp, version);
    assert_string_equal(r.out, want);
    tu_result_free(&r);
    tu_remove_tree(tmp);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(train_is_deterministic_for_a_seed_linear),
    cmocka_unit_test(train_is_deterministic_for_a_seed_tabular),
    cmocka_unit_test(train_is_deterministic_for_a_seed_tabular_mc),
    cmocka_unit_test(train_is_deterministic_for_a_seed_tabular_29_envs),
    cmocka_unit_test(train_is_deterministic_for_a_seed_tabular_large_table),
    cmocka_unit_test(train_progress_recent_means_are_those_of_the_last_1000_training_rows),
    cmocka_unit_test(train_failing_before_its_first_checkpoint_leaves_no_lock_or_progress_csv),
    cmocka_unit_test(train_resume_on_a_read_only_file_system_says_whether_the_run_is_complete),
    cmocka_unit_test(train_resume_after_a_stop_equals_an_uninterrupted_run_linear),
    cmocka_unit_test(train_resume_after_a_stop_equals_an_uninterrupted_run_tabular),
    cmocka_unit_test(train_resume_after_a_stop_on_2_threads_equals_an_uninterrupted_run_tabular),
    cmocka_unit_test(train_resume_after_a_stop_equals_an_uninterrupted_run_tabular_sarsa),
    cmocka_unit_test(train_resume_after_sigkill_equals_an_uninterrupted_run),
    cmocka_unit_test(train_small_budget_beats_random_linear),
    cmocka_unit_test(train_small_budget_beats_random_tabular),
    cmocka_unit_test(train_outputs_have_the_documented_format),
    cmocka_unit_test(evaluate_schedule_replay_reproduces_recorded_altitudes),
    cmocka_unit_test(evaluate_json_prints_the_documented_keys),
    cmocka_unit_test(evaluate_bound_and_ceiling_rows_show_their_mean_and_spread_over_the_episodes),
    cmocka_unit_test(evaluate_tasks_scores_every_rung_as_its_own_config_would),
    cmocka_unit_test(evaluate_tasks_continuous_scores_each_rungs_continuous_form_as_its_config_would),
    cmocka_unit_test(evaluate_trajectory_out_writes_simulates_csv_gzipped),
    cmocka_unit_test(evaluate_bad_policy_files_exit_2_with_one_line_naming_file_and_key),
    cmocka_unit_test(train_usage_errors_exit_2_without_output),
    cmocka_unit_test(train_too_small_budget_names_the_minimum),
    cmocka_unit_test(train_huge_forces_are_written_whole_and_resumed),
    cmocka_unit_test(train_huge_failure_penalties_are_written_whole_and_resumed),
    cmocka_unit_test(train_refuses_a_directory_in_use_by_another_process),
    cmocka_unit_test(train_refuses_a_directory_holding_another_run_unless_overwrite),
    cmocka_unit_test(train_does_not_write_through_links_in_its_run_directory),
    cmocka_unit_test(evaluate_usage_errors_exit_2_without_output),
    cmocka_unit_test(train_and_evaluate_help_lists_every_option),
};

RG_TEST_MAIN(tests)
