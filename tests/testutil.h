/* Helpers shared by the C tests (tests/testutil.c, linked into every test by rg_cmocka in
 * tests/CMakeLists.txt): temporary directories, files, running a tool, and the library calls
 * that several tests make. Failures are reported through cmocka (fail_msg, assert_*), so call
 * these from inside a test. */
#ifndef RG_TESTUTIL_H
#define RG_TESTUTIL_H

#include <stddef.h>
#include <sys/types.h>

#include "rocketgym/agents.h"
#include "rocketgym/env.h"
#include "rocketgym/error.h"
#include "rocketgym/model.h"
#include "runner.h"

/* Fails the test with the message unless cond holds. */
#define TU_CHECK(cond, ...)        \
    do {                           \
        if (!(cond))               \
            fail_msg(__VA_ARGS__); \
    } while (0)

/* ---- files and directories ---- */

/* Makes a fresh directory "RG_BIN_DIR/../test-TAG-XXXXXX" into buf (fails the test if it cannot);
 * returns buf. The caller removes it (tu_remove_tree). */
char *tu_tmpdir(char *buf, size_t len, const char *tag);

/* Removes path and everything below it (symbolic links are not followed); returns 0 when path
 * no longer exists, -1 otherwise. */
int tu_remove_tree(const char *path);

/* Reads a whole file, NUL-terminated, its size into *len (when len is not NULL); returns NULL
 * (and *len = 0) when it cannot be opened. The caller frees the text. */
char *tu_read_file(const char *path, size_t *len);

/* Writes len bytes of text to path (created or truncated); fails the test when it cannot. */
void tu_write_file(const char *path, const char *text, size_t len);

/* Returns 1 when path exists (stat succeeds, following links), 0 otherwise. */
int tu_exists(const char *path);

/* Returns the number of entries in dir, not counting "." and ".."; fails the test when dir
 * cannot be opened. */
int tu_dir_entries(const char *dir);

/* Makes directory path and mounts a tmpfs of size bytes (mount's size= option, "64k") on it;
 * returns 1, or 0 when that cannot be done (not root, no tmpfs): the caller then skips. Unmount
 * it with umount (sys/mount.h). */
int tu_mount_tmpfs(const char *path, const char *size);

/* ---- running a tool ---- */

/* A finished tool run. */
typedef struct tu_result {
    int status; // exit status, or -1 when killed by a signal
    int signal; // the signal that killed it, or 0
    char *out;  // stdout, NUL-terminated (owned: tu_result_free)
    char *err;  // stderr, NUL-terminated (owned: tu_result_free)
} tu_result;

/* Starts tool (a path, or a name looked up in PATH) with args (NULL-terminated, without argv[0]:
 * the tool's base name is argv[0]), stdin from /dev/null, stdout and stderr into the files
 * CAPTURE.stdout and CAPTURE.stderr (created here, before the fork); returns its pid, to give
 * to tu_wait with the same capture. */
pid_t tu_spawn(const char *tool, const char *const *args, const char *capture);

/* Waits for pid started by tu_spawn with capture; returns its status and output, and removes
 * the capture files. The caller frees the result with tu_result_free. */
tu_result tu_wait(pid_t pid, const char *capture);

/* tu_spawn then tu_wait: runs tool with args to the end; the caller frees the result with
 * tu_result_free. */
tu_result tu_run(const char *tool, const char *const *args, const char *capture);

/* Frees the output texts of r (the struct itself is the caller's). */
void tu_result_free(tu_result *r);

/* ---- the library ---- */

/* Loads config spec (a path or "builtin:NAME"); fails the test when it cannot. The caller frees
 * the model (rg_model_free). */
rg_model *tu_load_model(const char *spec);

/* The agent's default settings, with the budget, the evaluations and the seed given, on one
 * thread. */
rg_train_opts tu_train_opts(int agent, int64_t episodes, int64_t eval_every, int eval_episodes, uint64_t seed);

/* A trainer of o on m (rg_train_create; fails the test with its message). Frees with
 * rg_train_free. */
rg_trainer *tu_trainer(const rg_model *m, const rg_train_opts *o);

/* rg_evaluate of episodes 0 .. episodes - 1 on threads threads, writing each of out, returns,
 * infos and fired that is not NULL. */
int tu_evaluate(const rg_policy *p, const rg_model *m, int episodes, uint64_t seed, int threads, rg_eval_stats *out,
                double *returns, rg_info *infos, rg_schedule *fired);

/* The model of config text json (a builtin's, or any with a "sim": { object) with
 * "precision": precision added to its sim section; the test fails if it does not load. */
rg_model *tu_model_with_precision(const char *json, const char *precision);

/* Creates an environment of m; fails the test when it cannot. The caller frees it (rg_env_free). */
rg_env *tu_make_env(const rg_model *m);

/* Returns 1 when the infos are equal, their doubles bit for bit, 0 otherwise. */
int tu_infos_equal(const rg_info *a, const rg_info *b);

/* m's action space (rg_model_action_space), failing the test unless it is discrete, as every test
 * model's is. */
rg_action_space tu_discrete_space(const rg_model *m);

/* The action count of m's discrete space. */
int tu_action_count(const rg_model *m);

/* rg_env_step with the discrete action a. */
int tu_step(rg_env *env, int32_t a, float *obs, float *reward, uint8_t *terminated, uint8_t *truncated, rg_info *info);

/* p's discrete action (rg_policy_act), failing the test if it refuses. */
int32_t tu_act(const rg_policy *p, const float *obs, uint64_t episode_key, int32_t step);

#endif
