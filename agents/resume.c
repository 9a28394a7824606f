/* Resuming a run from its last checkpoint: DIR/policy.json's trainer state and DIR/progress.csv.
 * A checkpoint is untrusted input: each option goes through the same list and checks as fresh
 * settings (train_options.h, rg_train_validate), and the counters through the rules that hold
 * between them; every violation is "FILE: trainer.KEY: what is wrong". */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include "jsonutil.h"
#include "policy_io.h"
#include "rocketgym/error.h"
#include "rocketgym/vec.h"
#include "rundir.h"
#include "trainer_internal.h"

/* Largest exactly representable counter. */
#define RG_MAX_COUNTER 9007199254740992.0 // 2^53

static int u64_field(const rg_jctx *ctx, const cJSON *v, const char *path, uint64_t *out)
{
    char *end;
    if (!cJSON_IsString(v) || !*v->valuestring || !strchr("0123456789", v->valuestring[0]))
        return rg_jfail(ctx, RG_ECONFIG, path, "expected a decimal string");
    errno = 0;
    unsigned long long x = strtoull(v->valuestring, &end, 10);
    if (*end || errno)
        return rg_jfail(ctx, RG_ECONFIG, path, "expected a decimal string of at most 64 bits");
    *out = (uint64_t)x;
    return RG_OK;
}

/* Reads trainer.KEY, a whole number in [lo, hi] (hi_name describes hi in the message). */
static int counter(const rg_jctx *ctx, const cJSON *st, const char *key, double lo, double hi, const char *hi_name,
                   int64_t *out)
{
    char path[64];
    double v;
    snprintf(path, sizeof path, "trainer.%s", key);
    int rc = rg_jnumber(ctx, st, key, "trainer", 1, 0, &v);
    if (rc)
        return rc;
    if (v != floor(v) || !(v >= lo && v <= hi))
        return rg_jfail(ctx, RG_ECONFIG, path, "must be a whole number from %.17g to %s (%.17g), got %.17g", lo,
                        hi_name, hi, v);
    *out = (int64_t)v;
    return RG_OK;
}

static int read_opts(const rg_jctx *ctx, const cJSON *st, const rg_model *m, int threads, rg_train_conf *o)
{
    const char *name;
    int rc = rg_jstring(ctx, st, "agent", "trainer", 1, NULL, &name);
    if (rc)
        return rc;
    int id = rg_train_agent(name);
    if (id < 0)
        return rg_jfail(ctx, RG_ECONFIG, "trainer.agent", "unknown agent '%s'", name);
    const rg_agent_ops *a = rg_agent_of(id);
    const cJSON *obj = cJSON_GetObjectItemCaseSensitive(st, "opts");
    if ((rc = rg_jobject(ctx, obj, "trainer.opts")))
        return rc;
    rg_train_conf_defaults(o, id, m);
    if ((rc = rg_options_load(rg_common_options, rg_n_common_options, o, obj, ctx, "trainer.opts")) ||
        (rc = rg_options_load(a->options, a->noptions, o, obj, ctx, "trainer.opts")) ||
        (rc = u64_field(ctx, cJSON_GetObjectItemCaseSensitive(obj, "seed"), "trainer.opts.seed", &o->seed)))
        return rc;
    o->threads = threads > 0 ? threads : 1; // results do not depend on it, so it is not saved
    rc = rg_train_validate(o, m, ctx->file, "trainer.opts", ctx->err, ctx->errlen);
    return rc ? RG_ECONFIG : RG_OK;
}

/* The counters, and the rules between them and the settings. */
static int read_counters(rg_trainer *t, const rg_jctx *ctx, const cJSON *st)
{
    const rg_train_conf *o = &t->o;
    int64_t next_eval = -1, bytes = 0;
    int rc;
    if ((rc = rg_jbool(ctx, st, "done", "trainer", 0, &t->done)) ||
        (rc = counter(ctx, st, "used", 0, (double)o->episodes, "episodes", &t->used)) ||
        (rc = counter(ctx, st, "rounds", 0, (double)t->used, "used", &t->rounds)) ||
        (rc = counter(ctx, st, "steps", 0, RG_MAX_COUNTER, "2^53", &t->steps)) ||
        (rc = counter(ctx, st, "next_eval", -1, (double)t->used + (double)o->eval_every, "used + eval_every",
                      &next_eval)) ||
        (rc = counter(ctx, st, "progress_bytes", 0, RG_MAX_COUNTER, "2^53", &bytes)) ||
        (rc = counter(ctx, st, "rows", 0, (double)t->used, "used", &t->nrows)))
        return rc;
    // Every episode is a row, except those of the final evaluation and its baselines.
    int64_t rows = t->used - (t->done ? rg_trainer_final_cost(t) : 0);
    if (t->nrows != rows)
        return rg_jfail(ctx, RG_ECONFIG, "trainer.rows", "must be %" PRId64 " (used%s), got %" PRId64, rows,
                        t->done ? " less the final evaluations" : "", t->nrows);
    if (o->eval_every == 0 && next_eval != -1)
        return rg_jfail(ctx, RG_ECONFIG, "trainer.next_eval", "must be -1 (eval_every is 0), got %" PRId64, next_eval);
    if (o->eval_every > 0 && (next_eval < o->eval_every || next_eval % o->eval_every != 0 ||
                              (!t->done && next_eval <= t->used - o->eval_episodes)))
        return rg_jfail(ctx, RG_ECONFIG, "trainer.next_eval",
                        "must be a multiple of eval_every (%" PRId64 ") past the last evaluation, got %" PRId64,
                        o->eval_every, next_eval);
    t->next_eval = next_eval < 0 ? INT64_MAX : next_eval;
    t->log.bytes = bytes;
    t->saved = t->used; // the checkpoint read
    const cJSON *rng = cJSON_GetObjectItemCaseSensitive(st, "rng");
    if (!cJSON_IsArray(rng) || cJSON_GetArraySize(rng) != 4)
        return rg_jfail(ctx, RG_ECONFIG, "trainer.rng", "expected 4 state words");
    for (int k = 0; k < 4; k++)
        if ((rc = u64_field(ctx, cJSON_GetArrayItem(rng, k), "trainer.rng", &t->rng.s[k])))
            return rc;
    if (!(t->rng.s[0] | t->rng.s[1] | t->rng.s[2] | t->rng.s[3]))
        return rg_jfail(ctx, RG_ECONFIG, "trainer.rng", "the state must not be all zero");
    return RG_OK;
}

/* The periodic evaluations: [episode, mean_return, bound_fraction], episodes increasing within
 * the budget used, at most one per round; a non-finite figure was written as null. */
static int read_evals(rg_trainer *t, const rg_jctx *ctx, const cJSON *st)
{
    const cJSON *ev = cJSON_GetObjectItemCaseSensitive(st, "evaluations");
    char path[64];
    if (!cJSON_IsArray(ev))
        return rg_jfail(ctx, RG_ECONFIG, "trainer.evaluations", "expected an array");
    int n = cJSON_GetArraySize(ev);
    if (n > t->rounds)
        return rg_jfail(ctx, RG_ECONFIG, "trainer.evaluations", "%d evaluations in %" PRId64 " rounds", n, t->rounds);
    t->evals = calloc((size_t)n + 1, sizeof *t->evals);
    if (!t->evals)
        return rg_jfail(ctx, RG_ENOMEM, NULL, "out of memory");
    int i = 0;
    int64_t last = 0;
    for (const cJSON *e = ev->child; e; e = e->next, i++) {
        double v[3];
        rg_jpath_index(path, sizeof path, "trainer.evaluations", i);
        if (!cJSON_IsArray(e) || cJSON_GetArraySize(e) != 3)
            return rg_jfail(ctx, RG_ECONFIG, path, "expected [episode, mean_return, bound_fraction]");
        int k = 0;
        for (const cJSON *x = e->child; x; x = x->next, k++) {
            if (cJSON_IsNull(x) && k > 0)
                v[k] = NAN;
            else if (cJSON_IsNumber(x) && isfinite(x->valuedouble))
                v[k] = x->valuedouble;
            else
                return rg_jfail(ctx, RG_ECONFIG, path, "expected numbers (null for a non-finite figure)");
        }
        if (v[0] != floor(v[0]) || !(v[0] > (double)last && v[0] <= (double)t->used))
            return rg_jfail(ctx, RG_ECONFIG, path,
                            "episode must be a whole number from %" PRId64 " to used (%" PRId64 "), got %.17g",
                            last + 1, t->used, v[0]);
        last = (int64_t)v[0];
        t->evals[i] = (rg_eval_point){last, v[1], v[2]};
    }
    t->nevals = (size_t)n;
    return RG_OK;
}

static void note_row(void *user, const rg_prow *r)
{
    rg_trainer *t = user;
    rg_trainer_note_row(t, r);
}

/* The model of the embedded config, under the label the run had (summary.json names it). */
static int read_model(const rg_jctx *ctx, const cJSON *root, const cJSON *st, rg_model **out)
{
    const char *label;
    int rc = rg_jstring(ctx, st, "config_label", "trainer", 1, NULL, &label);
    if (rc)
        return rc;
    return rg_embedded_config(ctx, root, label, out);
}

/* Resumes from dir; lock_it: take the directory's lock (a process of a group whose process 0
 * holds it does not). */
static int resume(const char *dir, int threads, int lock_it, rg_trainer **out, char *err, size_t errlen)
{
    char path[4096], rows_path[4096], header[128];
    cJSON *root = NULL;
    rg_model *model = NULL;
    rg_trainer *t = NULL;
    int rc;
    *out = NULL;
    if (snprintf(path, sizeof path, "%s/policy.json", dir) >= (int)sizeof path ||
        snprintf(rows_path, sizeof rows_path, "%s/progress.csv", dir) >= (int)sizeof rows_path) {
        snprintf(err, errlen, "%s: path too long", dir);
        return RG_EINVAL;
    }
    rg_jctx ctx = {path, err, errlen};
    // The directory's owner first: nothing is read, or cut back, while another process runs there.
    // Every run train makes has its lock file from the start; a directory without one (copied, or
    // made by hand) gets it when the run starts (rg_train_run), and none is made here, so a
    // refused resume leaves the directory as it was.
    char lock_path[4096];
    struct stat sb;
    struct statvfs vfs;
    int lock = -1, readonly = 0;
    if (lock_it && snprintf(lock_path, sizeof lock_path, "%s/" RG_RUNDIR_LOCK, dir) < (int)sizeof lock_path &&
        lstat(lock_path, &sb) == 0 && (lock = rg_rundir_lock(dir, err, errlen)) < 0) {
        // On a read-only file system no process writes the run: it is read without the lock, to
        // say whether it is complete (nothing is left to write then).
        if (statvfs(dir, &vfs) != 0 || !(vfs.f_flag & ST_RDONLY))
            return lock;
        readonly = 1;
    }
    if ((rc = rg_policy_read_json(path, &root, err, errlen)))
        goto fail;
    const cJSON *st = cJSON_GetObjectItemCaseSensitive(root, "trainer");
    if (!cJSON_IsObject(st)) { // a policy file's own faults first, then the missing state
        rg_policy *p = NULL;
        if (!(rc = rg_embedded_config(&ctx, root, NULL, &model)))
            rc = rg_policy_from_json(&ctx, root, model, &p);
        rg_policy_free(p);
        rg_model_free(model);
        model = NULL;
        if (!rc)
            rc = rg_jfail(&ctx, RG_ECONFIG, "trainer", "no trainer state: not a train run's checkpoint");
        goto fail;
    }
    if ((rc = read_model(&ctx, root, st, &model)))
        goto fail;
    if (!(t = rg_trainer_alloc())) {
        rg_model_free(model);
        rc = rg_jfail(&ctx, RG_ENOMEM, NULL, "out of memory");
        goto fail;
    }
    t->owned = model;
    t->m = model;
    t->lock_fd = lock; // the trainer holds it from here
    lock = -1;
    if ((rc = rg_policy_from_json(&ctx, root, model, &t->pol)) || (rc = read_opts(&ctx, st, t->m, threads, &t->o)))
        goto fail;
    t->agent = rg_agent_of(t->o.agent);
    if (strcmp(rg_policy_kind(t->pol), t->agent->policy_kind) != 0) {
        rc = rg_jfail(&ctx, RG_EMISMATCH, "trainer.agent", "is %s, which learns a %s policy, but the policy is %s",
                      t->agent->name, t->agent->policy_kind, rg_policy_kind(t->pol));
        goto fail;
    }
    t->n_baselines = rg_count_baselines(t->m);
    if ((rc = read_counters(t, &ctx, st)) || (rc = rg_trainer_setup(t, &ctx)) ||
        (t->agent->load && (rc = t->agent->load(t->state, st, &ctx))) || (rc = read_evals(t, &ctx, st)))
        goto fail;
    int64_t rows = t->nrows;
    t->nrows = 0; // counted again as the rows are read
    if ((rc = rg_plog_scan(rows_path, rg_trainer_header(t->agent, header, sizeof header), rows, t->log.bytes, note_row,
                           t, err, errlen)))
        goto fail;
    if (readonly && !t->done) {
        rc = rg_jfail(&(rg_jctx){dir, err, errlen}, RG_EINVAL, NULL,
                      "is on a read-only file system, and its run is not complete (%" PRId64 " of %" PRId64
                      " episodes): it cannot go on there",
                      t->used, t->o.episodes);
        goto fail;
    }
    t->resumed = 1;
    if (!(t->lock_dir = strdup(dir))) { // it runs there, and only there
        rc = rg_jfail(&ctx, RG_ENOMEM, NULL, "out of memory");
        goto fail;
    }
    cJSON_Delete(root);
    *out = t;
    return RG_OK;
fail:
    if (lock >= 0)
        close(lock);
    cJSON_Delete(root);
    rg_train_free(t);
    return rc;
}

/* Gathers every process's code; returns the first failure (naming its process in err when this
 * process did not fail), or 0. */
static int first_failure(const rg_comm *comm, const char *dir, int rc, char *err, size_t errlen)
{
    double mine = rc, *got = malloc((size_t)comm->size * sizeof *got);
    if (!got) // this process cannot take part: the caller brings the group down
        return rc ? rc : RG_ENOMEM;
    int grc = comm->allgather(comm->ctx, &mine, 1, got);
    for (int r = 0; !grc && !rc && r < comm->size; r++)
        if (got[r] != 0) {
            rc = (int)got[r];
            if (err && errlen)
                snprintf(err, errlen, "%s: process %d of the group could not resume", dir, r);
        }
    free(got);
    return rc ? rc : grc;
}

int rg_train_resume(const char *dir, int threads, const rg_comm *comm, rg_trainer **out, char *err, size_t errlen)
{
    if (!comm || comm->size <= 1)
        return resume(dir, threads, 1, out, err, errlen);
    *out = NULL;
    if (comm->rank < 0 || comm->rank >= comm->size || !comm->allgather)
        return RG_EINVAL;
    // Process 0 owns the directory first; the others read it only once it does.
    int rc = comm->rank == 0 ? resume(dir, threads, 1, out, err, errlen) : RG_OK;
    if ((rc = first_failure(comm, dir, rc, err, errlen)) == RG_OK && comm->rank != 0)
        rc = resume(dir, threads, 0, out, err, errlen);
    // Every process has read the checkpoint before process 0 runs (and cuts progress.csv back).
    if ((rc = first_failure(comm, dir, rc, err, errlen))) {
        rg_train_free(*out);
        *out = NULL;
    }
    return rc;
}
