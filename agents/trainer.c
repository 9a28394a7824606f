/* The training driver: budget, progress rows, evaluations, checkpoints and the final outputs.
 * It reaches the agent only through its rg_agent_ops (agent.h). */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "io.h"
#include "policy_io.h"
#include "recorded_schedules.h"
#include "rocketgym/env.h"
#include "rocketgym/error.h"
#include "rundir.h"
#include "trainer_internal.h"

const char *const rg_baseline_names[RG_N_BASELINES] = {"idle",       "random",     "pd",        "situation1",
                                                       "situation2", "situation3", "situation4"};

int64_t rg_train_conf_min_episodes(const rg_train_conf *o)
{
    const rg_agent_ops *a = rg_agent_of(o->agent);
    return a ? a->round_cost(o) + (int64_t)(1 + RG_N_BASELINES) * o->eval_episodes : INT64_MAX;
}

int rg_count_baselines(const rg_model *m)
{
    int n = 0;
    for (int k = 0; k < RG_N_BASELINES; k++) {
        rg_policy *p;
        if (rg_policy_baseline(m, rg_baseline_names[k], &p, NULL, 0) == RG_OK)
            n++;
        rg_policy_free(p);
    }
    return n;
}

int64_t rg_trainer_final_cost(const rg_trainer *t) { return (int64_t)(1 + t->n_baselines) * t->o.eval_episodes; }

/* Returns 1 on the process that writes files. */
static int writer(const rg_trainer *t) { return !t->comm || t->comm->rank == 0; }

const char *rg_trainer_header(const rg_agent_ops *agent, char *buf, size_t len)
{
    snprintf(buf, len, "episode,return,max_altitude,success,bound,%s,phase", agent->measure_name);
    return buf;
}

/* A row leaving the ring's sums makes them summed afresh when it was more than this many times
 * what is left (the additions of smaller rows beside it lost their digits). */
#define RG_RECENT_CANCEL 0x1p20

/* Training rows in the ring. */
static int64_t recent_rows(const rg_trainer *t) { return t->nrecent < RG_RECENT_ROWS ? t->nrecent : RG_RECENT_ROWS; }

void rg_trainer_note_row(rg_trainer *t, const rg_prow *r)
{
    t->nrows++;
    if (r->phase)
        return;
    size_t k = (size_t)(t->nrecent % RG_RECENT_ROWS);
    int afresh = 0;
    double *const ring[2] = {t->recent_ret, t->recent_bound};
    const double row[2] = {r->ret, r->bound};
    for (int c = 0; c < 2; c++) {
        double left = t->nrecent >= RG_RECENT_ROWS ? ring[c][k] : 0.0; // the oldest row leaves
        t->recent_sum[c] = t->recent_sum[c] - left + row[c];
        ring[c][k] = row[c];
        // A row much larger than what is left (a failure penalty of 1e140, say) took the smaller
        // rows' digits with it when it left: sum again.
        afresh |= fabs(left) > RG_RECENT_CANCEL * fabs(t->recent_sum[c]) || !isfinite(t->recent_sum[c]);
    }
    t->nrecent++;
    // Summed afresh once a ring too: the rounding of the additions and subtractions does not
    // build up.
    if (afresh || t->nrecent % RG_RECENT_ROWS == 0) {
        const int64_t n = recent_rows(t);
        t->recent_sum[0] = t->recent_sum[1] = 0.0;
        for (int64_t i = 0; i < n; i++) {
            t->recent_sum[0] += t->recent_ret[i];
            t->recent_sum[1] += t->recent_bound[i];
        }
    }
}

/* The progress row of training episode e, the episode-th used, under measure. */
static rg_prow training_row(const rg_episode *e, int64_t episode, double measure)
{
    return (rg_prow){episode, e->ret, e->max_alt, e->bound, measure, e->success, 0};
}

/* Writes the last round's progress rows, if not written yet. Returns 0 or the error of the first
 * that fails (its message in err). */
static int write_pending(rg_trainer *t, char *err, size_t errlen)
{
    int rc = RG_OK;
    const int64_t n = t->pend ? t->agent->round_cost(&t->o) : 0;
    for (int64_t g = 0; !rc && g < n; g++) {
        rg_prow r = training_row(&t->pend[g], t->pend_first + g + 1, t->pend_measure);
        rc = rg_plog_row(&t->log, &r, err, errlen);
    }
    t->pend = NULL;
    return rc;
}

/* write_pending as a round's side work. */
static void pending_side(void *ctx)
{
    rg_trainer *t = ctx;
    t->pend_rc = write_pending(t, t->pend_err, sizeof t->pend_err);
}

/* Appends a progress row for the episode that just ended (t->used counts it). */
static int add_row(rg_trainer *t, double ret, double max_alt, double bound, int success, double measure, int phase,
                   char *err, size_t errlen)
{
    rg_prow r = {t->used, ret, max_alt, bound, measure, success, phase};
    rg_trainer_note_row(t, &r);
    return rg_plog_row(&t->log, &r, err, errlen);
}

static int fail(char *err, size_t errlen, int code, const char *msg)
{
    if (err && errlen)
        snprintf(err, errlen, "%s", msg);
    return code;
}

int rg_train_validate(const rg_train_conf *o, const rg_model *m, const char *file, const char *prefix, char *err,
                      size_t errlen)
{
    const rg_agent_ops *a = rg_agent_of(o->agent);
    rg_jctx ctx = {file ? file : "options", err, errlen};
    char path[96];
    int rc;
    if (!a)
        return rg_jfail(&ctx, RG_EINVAL, rg_jpath(path, sizeof path, prefix, "agent"), "unknown agent %d", o->agent);
    if ((rc = rg_options_check(rg_common_options, rg_n_common_options, o, &ctx, prefix)) ||
        (rc = rg_options_check(a->options, a->noptions, o, &ctx, prefix)) ||
        (a->check && (rc = a->check(o, m, &ctx, prefix))))
        return rc;
    if (o->episodes < rg_train_conf_min_episodes(o)) {
        char msg[RG_ERRLEN];
        snprintf(msg, sizeof msg,
                 "%s %" PRId64 " is too few: these settings need at least %" PRId64 " (one %s of %" PRId64
                 " and a final evaluation of %d episodes for the policy and each baseline)",
                 file ? "episodes" : "--episodes", o->episodes, rg_train_conf_min_episodes(o), a->round_name,
                 a->round_cost(o), o->eval_episodes);
        return file ? rg_jfail(&ctx, RG_EINVAL, rg_jpath(path, sizeof path, prefix, "episodes"), "%s", msg)
                    : fail(err, errlen, RG_EINVAL, msg);
    }
    // What train writes, evaluate --schedule must read back: refuse up front a final evaluation
    // whose schedules.json could pass the readers' limit.
    if (rg_schedules_max_bytes(m, o->eval_episodes) > RG_MAX_POLICY_BYTES) {
        int most = (int)((double)o->eval_episodes * RG_MAX_POLICY_BYTES / rg_schedules_max_bytes(m, o->eval_episodes));
        while (most > 1 && rg_schedules_max_bytes(m, most) > RG_MAX_POLICY_BYTES)
            most--;
        char msg[RG_ERRLEN];
        snprintf(msg, sizeof msg,
                 "%s %d could write a schedules.json of up to %.0f bytes (%d steps an episode at most), over the %u "
                 "bytes evaluate --schedule reads: at most %d for this config",
                 file ? "eval_episodes" : "--eval-episodes", o->eval_episodes,
                 rg_schedules_max_bytes(m, o->eval_episodes), (int)rg_model_max_steps(m), RG_MAX_POLICY_BYTES, most);
        return file ? rg_jfail(&ctx, RG_ELIMIT, rg_jpath(path, sizeof path, prefix, "eval_episodes"), "%s", msg)
                    : fail(err, errlen, RG_ELIMIT, msg);
    }
    return RG_OK;
}

rg_trainer *rg_trainer_alloc(void)
{
    rg_trainer *t = calloc(1, sizeof *t);
    if (!t)
        return NULL;
    t->lock_fd = -1;
    rg_plog_none(&t->log);
    return t;
}

int rg_trainer_setup(rg_trainer *t, const rg_jctx *ctx)
{
    int rc = t->agent->create(t->m, &t->o, &t->rng, &t->pol, &t->state, ctx);
    if (rc)
        return rc;
    t->round_out = malloc(2 * (size_t)t->agent->round_cost(&t->o) * sizeof *t->round_out);
    return t->round_out ? RG_OK : rg_jfail(ctx, RG_ENOMEM, NULL, "out of memory");
}

int rg_train_create_conf(const rg_model *m, const rg_train_conf *opts, rg_trainer **out, char *err, size_t errlen)
{
    *out = NULL;
    int rc = rg_train_validate(opts, m, NULL, NULL, err, errlen);
    if (rc)
        return rc;
    rg_trainer *t = rg_trainer_alloc();
    if (!t)
        return fail(err, errlen, RG_ENOMEM, "out of memory");
    t->m = m;
    t->o = *opts;
    t->agent = rg_agent_of(opts->agent);
    rg_rng_seed(&t->rng, opts->seed);
    t->next_eval = opts->eval_every > 0 ? opts->eval_every : INT64_MAX;
    t->n_baselines = rg_count_baselines(m);
    rg_jctx ctx = {"options", err, errlen};
    if ((rc = rg_trainer_setup(t, &ctx))) {
        rg_train_free(t);
        return rc;
    }
    *out = t;
    return RG_OK;
}

void rg_train_free(rg_trainer *t)
{
    if (!t)
        return;
    rg_evaluator_free(t->ev); // first: it may hold the agent's pool
    if (t->agent && t->state)
        t->agent->destroy(t->state);
    rg_policy_free(t->pol);
    free(t->round_out);
    rg_plog_close(&t->log);
    free(t->evals);
    if (t->lock_fd >= 0)
        close(t->lock_fd);
    free(t->lock_dir);
    rg_model_free(t->owned);
    free(t);
}

int rg_train_set_comm(rg_trainer *t, const rg_comm *comm)
{
    // (An agent whose rounds are spread refuses a new comm once it has flown a round.)
    if (!t || (comm && (comm->size < 1 || comm->rank < 0 || comm->rank >= comm->size || !comm->allgather)))
        return RG_EINVAL;
    const rg_comm *c = comm && comm->size > 1 ? comm : NULL;
    // The evaluations are sharded over c; an agent without set_comm flies its (deterministic)
    // rounds whole on every process.
    int rc = t->agent->set_comm ? t->agent->set_comm(t->state, c) : RG_OK;
    if (!rc)
        t->comm = c;
    return rc;
}

int rg_train_set_overwrite(rg_trainer *t, int overwrite)
{
    if (!t || t->resumed)
        return RG_EINVAL;
    t->overwrite = overwrite != 0;
    return RG_OK;
}

const rg_train_conf *rg_train_conf_of(const rg_trainer *t) { return &t->o; }
const rg_model *rg_train_model(const rg_trainer *t) { return t->m; }
int rg_train_done(const rg_trainer *t) { return t->done; }

/* ---- checkpoints: the trainer's state inside policy.json ---- */

static cJSON *u64_string(uint64_t v)
{
    char buf[24];
    snprintf(buf, sizeof buf, "%" PRIu64, v);
    return cJSON_CreateString(buf);
}

static cJSON *hyperparameters(const rg_trainer *t)
{
    const rg_train_conf *o = &t->o;
    cJSON *h = cJSON_CreateObject();
    if (!h || t->agent->describe(o, h)) {
        cJSON_Delete(h);
        return NULL;
    }
    rg_jadd_num(h, "episodes", (double)o->episodes);
    cJSON_AddItemToObject(h, "seed", u64_string(o->seed));
    rg_jadd_num(h, "eval_every", (double)o->eval_every);
    rg_jadd_num(h, "eval_episodes", o->eval_episodes);
    return h;
}

static cJSON *trainer_state(const rg_trainer *t)
{
    cJSON *s = cJSON_CreateObject();
    if (!s)
        return NULL;
    cJSON_AddStringToObject(s, "agent", t->agent->name);
    cJSON *opts = cJSON_AddObjectToObject(s, "opts");
    if (!opts || rg_options_save(rg_common_options, rg_n_common_options, &t->o, opts) ||
        rg_options_save(t->agent->options, t->agent->noptions, &t->o, opts)) {
        cJSON_Delete(s);
        return NULL;
    }
    cJSON_AddItemToObject(opts, "seed", u64_string(t->o.seed));
    // The config's label (builtin:NAME or its path), so a resumed run's summary.json names it too.
    cJSON_AddStringToObject(s, "config_label", rg_model_label(t->m));
    cJSON *rng = cJSON_AddArrayToObject(s, "rng");
    for (int k = 0; rng && k < 4; k++)
        cJSON_AddItemToArray(rng, u64_string(t->rng.s[k]));
    rg_jadd_num(s, "used", (double)t->used);
    rg_jadd_num(s, "rounds", (double)t->rounds);
    rg_jadd_num(s, "steps", (double)t->steps);
    rg_jadd_num(s, "next_eval", t->next_eval == INT64_MAX ? -1.0 : (double)t->next_eval);
    rg_jadd_num(s, "rows", (double)t->nrows);
    rg_jadd_num(s, "progress_bytes", (double)t->log.bytes);
    cJSON_AddBoolToObject(s, "done", t->done);
    cJSON *ev = cJSON_AddArrayToObject(s, "evaluations");
    for (size_t i = 0; ev && i < t->nevals; i++) {
        cJSON *e = cJSON_CreateArray();
        cJSON_AddItemToArray(ev, e);
        cJSON_AddItemToArray(e, rg_jnum((double)t->evals[i].episode));
        cJSON_AddItemToArray(e, rg_jnum(t->evals[i].mean_return));
        cJSON_AddItemToArray(e, rg_jnum(t->evals[i].bound_fraction));
    }
    if (t->agent->save && t->agent->save(t->state, s)) {
        cJSON_Delete(s);
        return NULL;
    }
    return s;
}

static int join(char *path, size_t len, const char *dir, const char *name, char *err, size_t errlen)
{
    if (snprintf(path, len, "%s/%s", dir, name) >= (int)len) {
        snprintf(err, errlen, "%s: path too long", dir);
        return RG_EINVAL;
    }
    return RG_OK;
}

int rg_trainer_checkpoint(rg_trainer *t, const char *dir, char *err, size_t errlen)
{
    char path[4096];
    int rc = write_pending(t, err, errlen);
    if (!rc && !writer(t))
        t->saved = t->used; // rank 0 writes it
    if (rc || !writer(t))
        return rc;
    rc = rg_plog_sync(&t->log, err, errlen); // the rows first: the checkpoint counts them
    if (rc || (rc = join(path, sizeof path, dir, "policy.json", err, errlen)))
        return rc;
    cJSON *doc = rg_policy_to_json(t->pol), *h = hyperparameters(t), *s = trainer_state(t);
    if (!doc || !h || !s) {
        cJSON_Delete(doc);
        cJSON_Delete(h);
        cJSON_Delete(s);
        return fail(err, errlen, RG_ENOMEM, "out of memory");
    }
    cJSON_AddItemToObject(doc, "hyperparameters", h);
    cJSON_AddItemToObject(doc, "trainer", s);
    rc = rg_json_write_atomic(doc, path, err, errlen);
    cJSON_Delete(doc);
    if (!rc)
        t->saved = t->used;
    return rc;
}

int rg_trainer_lock(rg_trainer *t, const char *dir, char *err, size_t errlen)
{
    if (t->lock_dir && strcmp(t->lock_dir, dir) != 0) {
        snprintf(err, errlen, "%s: this trainer runs in %s", dir, t->lock_dir);
        return RG_EINVAL;
    }
    if (t->lock_fd >= 0)
        return RG_OK;
    if (!t->lock_dir && !(t->lock_dir = strdup(dir)))
        return fail(err, errlen, RG_ENOMEM, "out of memory");
    char path[4096];
    struct stat st;
    int rc = join(path, sizeof path, dir, RG_RUNDIR_LOCK, err, errlen);
    if (rc)
        return rc;
    int existed = lstat(path, &st) == 0, fd = rg_rundir_lock(dir, err, errlen);
    if (fd < 0)
        return fd;
    t->lock_fd = fd;
    t->made_lock = !existed;
    return RG_OK;
}

/* After a failure of a fresh run that wrote no checkpoint: nothing there can be resumed, so the
 * files this trainer made (progress.csv, the lock file) go, and the directory is as it found it. */
static void drop_unsaved(rg_trainer *t)
{
    char path[4096];
    if (t->resumed || t->saved || !t->lock_dir || t->lock_fd < 0)
        return;
    if (t->log.fd >= 0 && snprintf(path, sizeof path, "%s", t->log.path) < (int)sizeof path) {
        rg_plog_close(&t->log);
        unlink(path);
    }
    if (t->made_lock && snprintf(path, sizeof path, "%s/%s", t->lock_dir, RG_RUNDIR_LOCK) < (int)sizeof path)
        unlink(path); // still held until the trainer is freed
}

/* ---- the run ---- */

static cJSON *stats_json(const rg_eval_stats *s)
{
    cJSON *o = cJSON_CreateObject();
    for (int i = 0; i < RG_EVAL_STATS_COUNT; i++)
        rg_jadd_num(o, rg_eval_stats_name(i), rg_eval_stats_value(s, i));
    return o;
}

/* Evaluates policy p on the M held-out seeds (this process's share under a comm) into st, infos
 * and fired (may be NULL), on the trainer's evaluator, made at the first call: its vectors serve
 * every evaluation of the run, on the agent's threads when it has as many as the settings ask
 * (awake after a round), else on a pool of its own. */
static int evaluate(rg_trainer *t, const rg_policy *p, rg_eval_stats *st, rg_info *infos, rg_schedule *fired)
{
    if (!t->ev) {
        rg_pool *lend = t->agent->pool ? t->agent->pool(t->state) : NULL;
        if (lend && lend->parts < t->o.threads) // a round of few slices has fewer threads than asked
            lend = NULL;
        int rc = rg_evaluator_new(t->m, rg_eval_share(t->o.eval_episodes, t->comm), t->o.threads, lend, &t->ev);
        if (rc)
            return rc;
    }
    rg_eval_opts o = RG_EVAL_OPTS_INIT;
    o.threads = t->o.threads;
    o.comm = t->comm;
    o.infos = infos;
    o.fired = fired;
    return rg_evaluator_eval(t->ev, p, t->m, t->o.eval_episodes, t->o.seed, &o, st);
}

/* Evaluates the current policy on the held-out seeds and records the episodes as rows. */
static int periodic_eval(rg_trainer *t, rg_eval_stats *st, char *err, size_t errlen)
{
    int M = t->o.eval_episodes, rc = write_pending(t, err, errlen); // the training rows before these
    if (rc)
        return rc;
    rg_info *infos = malloc((size_t)M * sizeof *infos);
    if (!infos)
        return fail(err, errlen, RG_ENOMEM, "out of memory");
    rc = evaluate(t, t->pol, st, infos, NULL);
    rg_eval_point *e = rc ? NULL : realloc(t->evals, (t->nevals + 1) * sizeof *e);
    if (!rc && !e)
        rc = RG_ENOMEM;
    if (!rc) {
        t->evals = e;
        e[t->nevals].episode = t->used + M;
        e[t->nevals].mean_return = st->mean_return;
        e[t->nevals].bound_fraction = st->bound_fraction;
        t->nevals++;
    }
    for (int j = 0; !rc && j < M; j++) {
        t->used++;
        t->steps += infos[j].steps;
        rc = add_row(t, infos[j].episode_return, infos[j].max_altitude, infos[j].bound,
                     infos[j].failure == RG_FAILURE_NONE, t->agent->measure(&t->o, t->used, t->rounds), 1, err, errlen);
    }
    free(infos);
    if (rc == RG_ENOMEM)
        fail(err, errlen, rc, "out of memory");
    else if (rc && rc != RG_EIO)
        fail(err, errlen, rc, rg_strerror(rc));
    return rc;
}

static int final_outputs(rg_trainer *t, const char *dir, char *err, size_t errlen)
{
    char path[4096];
    int M = t->o.eval_episodes, rc;
    rg_eval_stats st;
    rg_info *infos = malloc((size_t)M * sizeof *infos), *binfos = malloc((size_t)M * sizeof *binfos);
    rg_schedule *fired = calloc((size_t)M, sizeof *fired);
    uint64_t *seeds = malloc((size_t)M * sizeof *seeds);
    cJSON *summary = cJSON_CreateObject(), *sched = NULL;
    if (!infos || !binfos || !fired || !seeds || !summary) {
        rc = fail(err, errlen, RG_ENOMEM, "out of memory");
        goto done;
    }
    // A progress.csv gone from under the run is noticed before the final files are written.
    if ((rc = rg_plog_sync(&t->log, err, errlen)))
        goto done;
    if ((rc = evaluate(t, t->pol, &st, infos, fired))) {
        fail(err, errlen, rc, "final evaluation failed");
        goto done;
    }
    t->used += M;
    for (int j = 0; j < M; j++) {
        seeds[j] = rg_eval_seed(t->o.seed, j);
        t->steps += infos[j].steps;
    }
    cJSON_AddStringToObject(summary, "agent", rg_policy_kind(t->pol));
    cJSON_AddStringToObject(summary, "config", rg_model_label(t->m));
    cJSON_AddItemToObject(summary, "seed", u64_string(t->o.seed));
    rg_jadd_num(summary, "eval_episodes", M);
    cJSON_AddItemToObject(summary, "policy", stats_json(&st));
    cJSON *base = cJSON_AddObjectToObject(summary, "baselines");
    for (int k = 0; k < RG_N_BASELINES; k++) {
        rg_policy *b;
        rg_eval_stats bs;
        if (rg_policy_baseline(t->m, rg_baseline_names[k], &b, NULL, 0) != RG_OK)
            continue;
        rc = evaluate(t, b, &bs, binfos, NULL);
        rg_policy_free(b);
        if (rc) {
            fail(err, errlen, rc, "baseline evaluation failed");
            goto done;
        }
        t->used += M;
        for (int j = 0; j < M; j++)
            t->steps += binfos[j].steps;
        cJSON_AddItemToObject(base, rg_baseline_names[k], stats_json(&bs));
    }
    cJSON *bound = cJSON_AddObjectToObject(base, "bound");
    rg_jadd_num(bound, "mean_return", st.mean_bound);
    rg_jadd_num(bound, "bound_fraction", 1.0);
    cJSON *evals = cJSON_AddArrayToObject(summary, "evaluations");
    for (size_t i = 0; i < t->nevals; i++) {
        cJSON *e = cJSON_CreateObject();
        rg_jadd_num(e, "episode", (double)t->evals[i].episode);
        rg_jadd_num(e, "mean_return", t->evals[i].mean_return);
        rg_jadd_num(e, "bound_fraction", t->evals[i].bound_fraction);
        cJSON_AddItemToArray(evals, e);
    }
    rg_jadd_num(summary, "episodes_budget", (double)t->o.episodes);
    rg_jadd_num(summary, "episodes_used", (double)t->used);
    rg_jadd_num(summary, "iterations", (double)t->rounds);
    rg_jadd_num(summary, "environment_steps", (double)t->steps);
    if (writer(t)) {
        if (!(sched = rg_schedules_to_json(t->m, M, fired, seeds, infos))) {
            rc = fail(err, errlen, RG_ENOMEM, "out of memory");
            goto done;
        }
        snprintf(path, sizeof path, "%s/schedules.json", dir);
        if ((rc = rg_json_write_atomic(sched, path, err, errlen)))
            goto done;
        snprintf(path, sizeof path, "%s/summary.json", dir);
        if ((rc = rg_json_write_atomic(summary, path, err, errlen)))
            goto done;
    }
    t->done = 1;
    rc = rg_trainer_checkpoint(t, dir, err, errlen);
done:
    for (int j = 0; fired && j < M; j++)
        rg_schedule_free(&fired[j]);
    free(fired);
    free(infos);
    free(binfos);
    free(seeds);
    cJSON_Delete(summary);
    cJSON_Delete(sched);
    return rc;
}

static void fill_progress(const rg_trainer *t, rg_train_progress *p, int final)
{
    const int64_t k = recent_rows(t);
    p->episodes_done = t->used;
    p->episodes_total = t->o.episodes;
    p->recent_return = k ? t->recent_sum[0] / (double)k : 0.0;
    p->recent_bound = k ? t->recent_sum[1] / (double)k : 0.0;
    p->measure_name = t->agent->measure_name;
    p->measure = t->agent->measure(&t->o, t->used, t->rounds);
    p->final = final;
    p->checkpoint = t->saved;
}

/* Opens progress.csv: a resumed run appends after its checkpoint's bytes; a fresh run refuses a
 * directory holding another run's checkpoint (unless overwrite) and starts the file. */
static int open_progress(rg_trainer *t, const char *dir, char *err, size_t errlen)
{
    static const char *const finals[] = {"schedules.json", "summary.json", "policy.json"};
    char path[4096], header[128];
    int rc = join(path, sizeof path, dir, "progress.csv", err, errlen);
    if (rc)
        return rc;
    if (t->resumed)
        return rg_plog_reopen(&t->log, path, t->log.bytes, err, errlen);
    for (size_t k = 0; k < sizeof finals / sizeof finals[0]; k++) {
        char old[4096];
        if ((rc = join(old, sizeof old, dir, finals[k], err, errlen)))
            return rc;
        struct stat st;
        if (lstat(old, &st) != 0)
            continue;
        if (!t->overwrite)
            return rg_jfail(&(rg_jctx){dir, err, errlen}, RG_EINVAL, NULL,
                            "already holds a run (%s): resume it, or overwrite it", finals[k]);
        if (unlink(old) != 0)
            return rg_jfail(&(rg_jctx){old, err, errlen}, RG_EIO, NULL, "cannot remove: %s", strerror(errno));
    }
    return rg_plog_create(&t->log, path, rg_trainer_header(t->agent, header, sizeof header), err, errlen);
}

/* Takes the directory (made if missing), removes what a killed writer left half-written (the
 * lock is held, so no live process owns those files), and opens progress.csv. */
static int own_directory(rg_trainer *t, const char *dir, char *err, size_t errlen)
{
    static const char *const outputs[] = {"policy.json", "progress.csv", "schedules.json", "summary.json"};
    int rc;
    if ((rc = rg_mkdirs(dir, err, errlen)) || (rc = rg_trainer_lock(t, dir, err, errlen)))
        return rc;
    for (size_t k = 0; k < sizeof outputs / sizeof outputs[0]; k++) {
        char path[4096];
        if ((rc = join(path, sizeof path, dir, outputs[k], err, errlen)))
            return rc;
        rg_ofile_clean(path);
    }
    if (t->done || t->log.fd >= 0)
        return RG_OK;
    return open_progress(t, dir, err, errlen);
}

/* Runs one round, which writes the round before's rows meanwhile (its side work), and counts its
 * episodes; their rows are written by the next round or before what follows them. */
static int one_round(rg_trainer *t, char *err, size_t errlen)
{
    const double measure = t->agent->measure(&t->o, t->used, t->rounds);
    const int64_t n = t->agent->round_cost(&t->o);
    rg_episode *out = t->round_out + (size_t)(t->rounds % 2) * (size_t)n; // the other half is pending
    const rg_side side = {pending_side, t};
    t->pend_rc = RG_OK;
    int rc = t->agent->round(t->state, t->used, out, t->pend ? &side : NULL);
    if (t->pend) // the agent did not run it
        pending_side(t);
    if (t->pend_rc) {
        snprintf(err, errlen, "%s", t->pend_err);
        return t->pend_rc;
    }
    if (rc)
        return fail(err, errlen, rc, rg_strerror(rc));
    t->pend = out;
    t->pend_first = t->used;
    t->pend_measure = measure;
    for (int64_t g = 0; g < n; g++) {
        t->steps += out[g].steps;
        rg_prow r = training_row(&out[g], ++t->used, measure);
        rg_trainer_note_row(t, &r);
    }
    t->rounds++;
    return RG_OK;
}

static int run_rounds(rg_trainer *t, const char *dir, rg_train_progress_fn progress, void *user, char *err,
                      size_t errlen)
{
    int rc;
    if (t->done) // a complete run writes nothing (its directory may be read-only)
        return RG_OK;
    if (writer(t) && (rc = own_directory(t, dir, err, errlen)))
        return rc;
    const int64_t round = t->agent->round_cost(&t->o), reserve = rg_trainer_final_cost(t), M = t->o.eval_episodes;
    rg_train_progress pr;
    while (t->used + round + reserve <= t->o.episodes) {
        if ((rc = one_round(t, err, errlen)))
            return rc;
        if (t->used >= t->next_eval) {
            // the first multiple of eval_every past used (next_eval is one, at most used)
            t->next_eval = (t->used / t->o.eval_every + 1) * t->o.eval_every;
            if (t->used + M + reserve <= t->o.episodes) {
                rg_eval_stats st;
                if ((rc = periodic_eval(t, &st, err, errlen)))
                    return rc;
            }
            if ((rc = rg_trainer_checkpoint(t, dir, err, errlen)))
                return rc;
        }
        if (progress) {
            fill_progress(t, &pr, 0);
            if ((rc = progress(user, &pr)))
                return rc;
        }
    }
    if ((rc = final_outputs(t, dir, err, errlen)))
        return rc;
    if (progress) {
        fill_progress(t, &pr, 1);
        progress(user, &pr);
    }
    return RG_OK;
}

int rg_train_run(rg_trainer *t, const char *dir, rg_train_progress_fn progress, void *user, char *err, size_t errlen)
{
    int rc = run_rounds(t, dir, progress, user, err, errlen);
    // The last round's rows into the buffer, whatever stopped the run (as if written at once).
    int wrote = write_pending(t, rc ? NULL : err, rc ? 0 : errlen);
    if (rc < 0 || (!rc && wrote))
        drop_unsaved(t);
    return rc ? rc : wrote;
}
