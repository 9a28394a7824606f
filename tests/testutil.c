/* Helpers shared by the C tests: see testutil.h. */
#include "testutil.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

/* ---- files and directories ---- */

char *tu_tmpdir(char *buf, size_t len, const char *tag)
{
    snprintf(buf, len, "%s/../test-%s-XXXXXX", RG_BIN_DIR, tag);
    if (!mkdtemp(buf))
        fail_msg("mkdtemp %s: %s", buf, strerror(errno));
    return buf;
}

int tu_remove_tree(const char *path)
{
    struct stat st;
    if (lstat(path, &st) != 0)
        return errno == ENOENT ? 0 : -1;
    if (S_ISDIR(st.st_mode)) {
        DIR *d = opendir(path);
        struct dirent *e;
        char sub[4096];
        while (d && (e = readdir(d))) {
            if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
                continue;
            snprintf(sub, sizeof sub, "%s/%s", path, e->d_name);
            tu_remove_tree(sub);
        }
        if (d)
            closedir(d);
        return rmdir(path) == 0 ? 0 : -1;
    }
    return unlink(path) == 0 ? 0 : -1;
}

char *tu_read_file(const char *path, size_t *len)
{
    if (len)
        *len = 0;
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    size_t cap = 1 << 16, n = 0, k;
    char *buf = malloc(cap);
    assert_non_null(buf);
    while ((k = fread(buf + n, 1, cap - n - 1, f)) > 0) {
        n += k;
        if (cap - n - 1 == 0) {
            buf = realloc(buf, cap *= 2);
            assert_non_null(buf);
        }
    }
    fclose(f);
    buf[n] = '\0';
    if (len)
        *len = n;
    return buf;
}

void tu_write_file(const char *path, const char *text, size_t len)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        fail_msg("cannot write %s: %s", path, strerror(errno));
    if (len && fwrite(text, 1, len, f) != len)
        fail_msg("cannot write %s", path);
    assert_int_equal(fclose(f), 0);
}

int tu_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

int tu_mount_tmpfs(const char *path, const char *size)
{
    char opts[64];
    snprintf(opts, sizeof opts, "size=%s", size);
    assert_int_equal(mkdir(path, 0777), 0);
    return geteuid() == 0 && mount("tmpfs", path, "tmpfs", 0, opts) == 0;
}

int tu_dir_entries(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d)
        fail_msg("cannot open directory %s: %s", dir, strerror(errno));
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)))
        n += strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
    closedir(d);
    return n;
}

/* ---- running a tool ---- */

/* The capture file names of capture: CAPTURE.stdout and CAPTURE.stderr. */
static void capture_paths(const char *capture, char *out, char *err, size_t len)
{
    if ((size_t)snprintf(out, len, "%s.stdout", capture) >= len ||
        (size_t)snprintf(err, len, "%s.stderr", capture) >= len)
        fail_msg("capture path %s is too long", capture);
}

pid_t tu_spawn(const char *tool, const char *const *args, const char *capture)
{
    const char *argv[256];
    const char *base = strrchr(tool, '/');
    int n = 0;
    argv[n++] = base ? base + 1 : tool;
    for (; args[n - 1]; n++) {
        if (n == 255)
            fail_msg("%s: too many arguments", tool);
        argv[n] = args[n - 1];
    }
    argv[n] = NULL;
    char out_path[4096], err_path[4096];
    capture_paths(capture, out_path, err_path, sizeof out_path);
    int fo = open(out_path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    int fe = open(err_path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    int fi = open("/dev/null", O_RDONLY | O_CLOEXEC);
    if (fo < 0 || fe < 0 || fi < 0)
        fail_msg("cannot create %s or %s: %s", out_path, err_path, strerror(errno));
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        if (dup2(fo, 1) < 0 || dup2(fe, 2) < 0 || dup2(fi, 0) < 0)
            _exit(127);
        execvp(tool, (char *const *)argv);
        _exit(127);
    }
    close(fo);
    close(fe);
    close(fi);
    return pid;
}

tu_result tu_wait(pid_t pid, const char *capture)
{
    char out_path[4096], err_path[4096];
    capture_paths(capture, out_path, err_path, sizeof out_path);
    int st = 0;
    assert_int_equal(waitpid(pid, &st, 0), pid);
    tu_result r = {WIFEXITED(st) ? WEXITSTATUS(st) : -1, WIFSIGNALED(st) ? WTERMSIG(st) : 0,
                   tu_read_file(out_path, NULL), tu_read_file(err_path, NULL)};
    unlink(out_path);
    unlink(err_path);
    assert_non_null(r.out);
    assert_non_null(r.err);
    return r;
}

tu_result tu_run(const char *tool, const char *const *args, const char *capture)
{
    return tu_wait(tu_spawn(tool, args, capture), capture);
}

void tu_result_free(tu_result *r)
{
    free(r->out);
    free(r->err);
    r->out = r->err = NULL;
}

/* ---- the library ---- */

rg_model *tu_load_model(const char *spec)
{
    char err[RG_ERRLEN];
    rg_model *m = NULL;
    int rc = rg_model_load(spec, &m, err, sizeof err);
    TU_CHECK(rc == RG_OK && m, "rg_model_load(%s): %d %s", spec, rc, err);
    return m;
}

rg_train_opts tu_train_opts(int agent, int64_t episodes, int64_t eval_every, int eval_episodes, uint64_t seed)
{
    rg_train_opts o;
    rg_train_defaults(&o, agent);
    o.episodes = episodes;
    o.eval_every = eval_every;
    o.eval_episodes = eval_episodes;
    o.seed = seed;
    o.threads = 1;
    return o;
}

rg_trainer *tu_trainer(const rg_model *m, const rg_train_opts *o)
{
    char err[RG_ERRLEN];
    rg_trainer *t = NULL;
    if (rg_train_create(m, o, &t, err, sizeof err))
        fail_msg("rg_train_create: %s", err);
    return t;
}

rg_model *tu_model_with_precision(const char *json, const char *precision)
{
    const char *key = "\"sim\": {", *at = strstr(json, key);
    TU_CHECK(at != NULL, "the config has no %s", key);
    size_t head = (size_t)(at - json) + strlen(key), n = strlen(json) + strlen(precision) + 32;
    char *text = malloc(n), err[RG_ERRLEN];
    TU_CHECK(text != NULL, "out of memory");
    snprintf(text, n, "%.*s\"precision\": \"%s\", %s", (int)head, json, precision, json + head);
    rg_model *m = NULL;
    int rc = rg_model_parse(text, strlen(text), "precision", &m, err, sizeof err);
    free(text);
    TU_CHECK(rc == RG_OK && m, "the config with precision %s: %d %s", precision, rc, err);
    return m;
}

rg_env *tu_make_env(const rg_model *m)
{
    char err[RG_ERRLEN];
    rg_env *env = NULL;
    int rc = rg_env_create(m, &env, err, sizeof err);
    TU_CHECK(rc == RG_OK && env, "rg_env_create: %d %s", rc, err);
    return env;
}

int tu_infos_equal(const rg_info *a, const rg_info *b)
{
    return memcmp(&a->altitude, &b->altitude, sizeof(double)) == 0 &&
           memcmp(&a->max_altitude, &b->max_altitude, sizeof(double)) == 0 &&
           memcmp(&a->time, &b->time, sizeof(double)) == 0 && memcmp(&a->tilt, &b->tilt, sizeof(double)) == 0 &&
           memcmp(&a->bound, &b->bound, sizeof(double)) == 0 && memcmp(&a->ceiling, &b->ceiling, sizeof(double)) == 0 &&
           memcmp(&a->horizon, &b->horizon, sizeof(double)) == 0 &&
           memcmp(&a->episode_return, &b->episode_return, sizeof(double)) == 0 && a->fired == b->fired &&
           a->steps == b->steps && a->failure == b->failure && a->episodes == b->episodes;
}

int tu_evaluate(const rg_policy *p, const rg_model *m, int episodes, uint64_t seed, int threads, rg_eval_stats *out,
                double *returns, rg_info *infos, rg_schedule *fired)
{
    rg_eval_opts o = RG_EVAL_OPTS_INIT;
    o.threads = threads;
    o.returns = returns;
    o.infos = infos;
    o.fired = fired;
    return rg_evaluate(p, m, episodes, seed, &o, out);
}

rg_action_space tu_discrete_space(const rg_model *m)
{
    rg_action_space space;
    assert_int_equal(rg_model_action_space(m, &space), RG_OK);
    assert_int_equal(space.kind, RG_ACTION_DISCRETE);
    return space;
}

int tu_action_count(const rg_model *m) { return tu_discrete_space(m).count; }

int tu_step(rg_env *env, int32_t a, float *obs, float *reward, uint8_t *terminated, uint8_t *truncated, rg_info *info)
{
    return rg_env_step(env, &a, obs, reward, terminated, truncated, info);
}

int32_t tu_act(const rg_policy *p, const float *obs, uint64_t episode_key, int32_t step)
{
    int32_t a = -1;
    assert_int_equal(rg_policy_act(p, obs, episode_key, step, &a), RG_OK);
    return a;
}
