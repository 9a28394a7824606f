/* The training driver: budget, evaluations, checkpoints, resume, and the final outputs. */
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "policy_io.h"
#include "rocketgym/env.h"
#include "rocketgym/error.h"
#include "io.h"
#include "schedules.h"
#include "trainer_internal.h"

const char *const rg_baseline_names[RG_N_BASELINES] = {"idle",       "random",     "pd",        "situation1",
                                                       "situation2", "situation3", "situation4"};

void rg_train_defaults(rg_train_opts *o, int agent, const rg_model *m)
{
    memset(o, 0, sizeof *o);
    o->agent = agent;
    o->episodes = 50000;
    o->seed = 0;
    o->threads = 1;
    o->eval_every = 5000;
    o->eval_episodes = 100;
    o->directions = 16;
    o->top = 8;
    o->step_size = 0.02;
    o->noise = 0.03;
    o->method = RG_TD_Q;
    o->envs = 16;
    o->alpha = 0.2;
    o->alpha_end = 0.02;
    o->epsilon = 0.5;
    o->epsilon_end = 0.0;
    o->decay_fraction = 0.8;
    o->gamma = 1.0;
    // The attitude as the thrusters see it: inertial up in body y and z, and the body rates.
    static const char *const elems[] = {"up_y", "r", "up_z", "q"};
    static const double range[] = {0.15, 0.1, 0.15, 0.1};
    o->dims = 0;
    for (int k = 0; k < 4; k++) {
        int idx = -1;
        for (int j = 0; m && j < rg_obs_size(m); j++)
            if (strcmp(rg_obs_name(m, j), elems[k]) == 0)
                idx = j;
        if (idx < 0)
            continue;
        o->elem[o->dims] = idx;
        o->bins[o->dims] = 7;
        o->low[o->dims] = -range[k];
        o->high[o->dims] = range[k];
        o->dims++;
    }
}

int64_t rg_trainer_round_cost(const rg_train_opts *o)
{
    return o->agent == RG_AGENT_LINEAR ? 2 * (int64_t)o->directions : o->envs;
}

/* Baselines that exist for m (situations need engines M1D, T1, T2). */
static int count_baselines(const rg_model *m)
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

static int64_t final_cost(const rg_trainer *t) { return (int64_t)(1 + t->n_baselines) * t->o.eval_episodes; }

int64_t rg_train_min_episodes(const rg_train_opts *o)
{
    return rg_trainer_round_cost(o) + (int64_t)(1 + RG_N_BASELINES) * o->eval_episodes;
}

/* Returns 1 on the process that writes files. */
static int writer(const rg_trainer *t) { return !t->comm || t->comm->rank == 0; }

int rg_trainer_add_row(rg_trainer *t, double ret, double max_alt, double bound, double extra, int success, int phase)
{
    if (t->nrows == t->caprows) {
        size_t cap = t->caprows ? 2 * t->caprows : 4096;
        rg_row *r = realloc(t->rows, cap * sizeof *r);
        if (!r)
            return RG_ENOMEM;
        t->rows = r;
        t->caprows = cap;
    }
    rg_row *r = &t->rows[t->nrows++];
    r->episode = t->used;
    r->ret = ret;
    r->max_alt = max_alt;
    r->bound = bound;
    r->extra = extra;
    r->success = (int8_t)success;
    r->phase = (int8_t)phase;
    char line[160];
    int n = snprintf(line, sizeof line, "%" PRId64 ",%.6f,%.6f,%d,%.6f,%.6g,%s\n", r->episode, ret, max_alt, success,
                     bound, extra, phase ? "eval" : "train");
    return rg_trainer_add_csv(t, line, (size_t)n);
}

int rg_trainer_add_csv(rg_trainer *t, const char *text, size_t len)
{
    if (t->csv_len + len > t->csv_cap) {
        size_t cap = t->csv_cap ? 2 * t->csv_cap : (1u << 20);
        while (cap < t->csv_len + len)
            cap *= 2;
        char *c = realloc(t->csv, cap);
        if (!c)
            return RG_ENOMEM;
        t->csv = c;
        t->csv_cap = cap;
    }
    memcpy(t->csv + t->csv_len, text, len);
    t->csv_len += len;
    return RG_OK;
}

static int fail(char *err, size_t errlen, int code, const char *msg)
{
    if (err && errlen)
        snprintf(err, errlen, "%s", msg);
    return code;
}

static int validate(const rg_train_opts *o, const rg_model *m, char *err, size_t errlen)
{
    char msg[RG_ERRLEN];
    if (o->agent != RG_AGENT_LINEAR && o->agent != RG_AGENT_TABULAR)
        return fail(err, errlen, RG_EINVAL, "unknown agent");
    if (o->threads < 1 || o->threads > RG_MAX_THREADS)
        return fail(err, errlen, RG_EINVAL, "threads must be 1 to 256");
    if (o->eval_episodes < 1 || o->eval_episodes > 1000000)
        return fail(err, errlen, RG_EINVAL, "eval episodes must be 1 to 1000000");
    if (o->eval_every < 0)
        return fail(err, errlen, RG_EINVAL, "eval-every must not be negative");
    if (o->agent == RG_AGENT_LINEAR &&
        (o->directions < 1 || o->directions > 256 || o->top < 1 || o->top > o->directions || !(o->step_size > 0) ||
         !(o->noise > 0)))
        return fail(err, errlen, RG_EINVAL, "linear agent: need 1 <= top <= directions <= 256, step_size > 0, noise > 0");
    if (o->agent == RG_AGENT_TABULAR) {
        if (o->envs < 1 || o->envs > 1024 || o->method < RG_TD_Q || o->method > RG_TD_MC || o->dims < 1 ||
            o->dims > RG_TRAIN_MAX_DIMS || !(o->alpha > 0) || o->alpha > 1 || o->alpha_end < 0 ||
            o->alpha_end > 1 || o->epsilon < 0 || o->epsilon > 1 || o->epsilon_end < 0 || o->epsilon_end > 1 ||
            o->decay_fraction < 0 || o->decay_fraction > 1 || o->gamma < 0 || o->gamma > 1)
            return fail(err, errlen, RG_EINVAL, "tabular agent: a setting is out of range");
        for (int k = 0; k < o->dims; k++)
            if (o->elem[k] < 0 || o->elem[k] >= rg_obs_size(m) || o->bins[k] < 1 || o->bins[k] > 1000 ||
                !(o->low[k] < o->high[k]))
                return fail(err, errlen, RG_EINVAL, "tabular agent: bad discretization");
    }
    if (o->episodes < rg_train_min_episodes(o)) {
        snprintf(msg, sizeof msg,
                 "--episodes %" PRId64 " is too few: these settings need at least %" PRId64
                 " (one %s of %" PRId64 " and a final evaluation of %d episodes for the policy and each baseline)",
                 o->episodes, rg_train_min_episodes(o), o->agent == RG_AGENT_LINEAR ? "iteration" : "round",
                 rg_trainer_round_cost(o), o->eval_episodes);
        return fail(err, errlen, RG_EINVAL, msg);
    }
    return RG_OK;
}

static int setup(rg_trainer *t) { return t->o.agent == RG_AGENT_LINEAR ? rg_ars_setup(t) : rg_tabular_setup(t); }

int rg_trainer_create(const rg_model *m, const rg_train_opts *opts, rg_trainer **out, char *err, size_t errlen)
{
    *out = NULL;
    int rc = validate(opts, m, err, errlen);
    if (rc)
        return rc;
    rg_trainer *t = calloc(1, sizeof *t);
    if (!t)
        return fail(err, errlen, RG_ENOMEM, "out of memory");
    t->m = m;
    t->o = *opts;
    rg_rng_seed(&t->rng, opts->seed);
    t->next_eval = opts->eval_every > 0 ? opts->eval_every : INT64_MAX;
    t->n_baselines = count_baselines(m);
    if ((rc = setup(t))) {
        rg_trainer_free(t);
        return fail(err, errlen, rc, rc == RG_ELIMIT ? "the table is over the size limit" : rg_strerror(rc));
    }
    *out = t;
    return RG_OK;
}

void rg_trainer_free(rg_trainer *t)
{
    if (!t)
        return;
    rg_vec_free(t->vec);
    for (int k = 0; t->slices && k < t->nslices; k++) {
        rg_vec_free(t->slices[k].vec);
        free(t->slices[k].obs);
        free(t->slices[k].act);
        free(t->slices[k].te);
        free(t->slices[k].tr);
    }
    free(t->slices);
    if (t->pool_ready)
        rg_pool_free(&t->pool);
    rg_policy_free(t->pol);
    free(t->rows);
    free(t->csv);
    free(t->evals);
    free(t->norm_s1);
    free(t->norm_s2);
    free(t->roll_stats);
    free(t->gathered);
    free(t->noise);
    free(t->obs);
    free(t->act);
    free(t->rew);
    free(t->te);
    free(t->tr);
    free(t->seeds);
    free(t->we);
    free(t->traj_s);
    free(t->traj_a);
    free(t->traj_r);
    rg_model_free(t->owned);
    free(t);
}

int rg_trainer_set_comm(rg_trainer *t, const rg_comm *comm)
{
    if (!t || t->vec || t->slices || (comm && (comm->size < 1 || comm->rank < 0 || comm->rank >= comm->size || !comm->allgather)))
        return RG_EINVAL;
    if (comm && comm->size > 1 && t->o.agent != RG_AGENT_LINEAR)
        return RG_EINVAL; // the tabular agent learns into one table, sequentially
    t->comm = comm && comm->size > 1 ? comm : NULL;
    return RG_OK;
}

const rg_train_opts *rg_trainer_opts(const rg_trainer *t) { return &t->o; }
const rg_model *rg_trainer_model(const rg_trainer *t) { return t->m; }
int rg_trainer_done(const rg_trainer *t) { return t->done; }

/* ---- checkpoints: the trainer's state inside policy.json ---- */

#define OPT_INT(f) {#f, 0, offsetof(rg_train_opts, f)}
#define OPT_I64(f) {#f, 1, offsetof(rg_train_opts, f)}
#define OPT_DBL(f) {#f, 2, offsetof(rg_train_opts, f)}
static const struct {
    const char *name;
    int type; // 0 int, 1 int64, 2 double
    size_t off;
} opt_fields[] = {OPT_INT(agent),      OPT_I64(episodes),      /* not threads: results do not depend on it */
                  OPT_I64(eval_every),
                  OPT_INT(eval_episodes), OPT_INT(directions), OPT_INT(top),       OPT_DBL(step_size),
                  OPT_DBL(noise),      OPT_INT(method),        OPT_INT(envs),      OPT_DBL(alpha),
                  OPT_DBL(alpha_end),  OPT_DBL(epsilon),       OPT_DBL(epsilon_end), OPT_DBL(decay_fraction),
                  OPT_DBL(gamma),      OPT_INT(dims)};
#define N_OPT_FIELDS (sizeof opt_fields / sizeof opt_fields[0])

static cJSON *u64_string(uint64_t v)
{
    char buf[24];
    snprintf(buf, sizeof buf, "%" PRIu64, v);
    return cJSON_CreateString(buf);
}

static cJSON *doubles(const double *v, int n)
{
    cJSON *a = cJSON_CreateArray();
    for (int i = 0; a && i < n; i++)
        cJSON_AddItemToArray(a, rg_jnum(v[i]));
    return a;
}

static cJSON *hyperparameters(const rg_trainer *t)
{
    const rg_train_opts *o = &t->o;
    cJSON *h = cJSON_CreateObject();
    static const char *const methods[] = {"q", "sarsa", "mc"};
    if (o->agent == RG_AGENT_LINEAR) {
        cJSON_AddStringToObject(h, "algorithm", "ARS V2-t");
        rg_jadd_num(h, "directions", o->directions);
        rg_jadd_num(h, "top", o->top);
        rg_jadd_num(h, "step_size", o->step_size);
        rg_jadd_num(h, "noise", o->noise);
        cJSON_AddStringToObject(h, "action_rule", "fire bit b where score_b > 0");
    } else {
        cJSON_AddStringToObject(h, "algorithm", methods[o->method]);
        rg_jadd_num(h, "envs", o->envs);
        rg_jadd_num(h, "alpha", o->alpha);
        rg_jadd_num(h, "alpha_end", o->alpha_end);
        rg_jadd_num(h, "epsilon", o->epsilon);
        rg_jadd_num(h, "epsilon_end", o->epsilon_end);
        rg_jadd_num(h, "decay_fraction", o->decay_fraction);
        rg_jadd_num(h, "gamma", o->gamma);
    }
    rg_jadd_num(h, "episodes", (double)o->episodes);
    cJSON_AddItemToObject(h, "seed", u64_string(o->seed));
    rg_jadd_num(h, "eval_every", (double)o->eval_every);
    rg_jadd_num(h, "eval_episodes", o->eval_episodes);
    return h;
}

static cJSON *trainer_state(const rg_trainer *t)
{
    cJSON *s = cJSON_CreateObject(), *opts = cJSON_AddObjectToObject(s, "opts");
    for (size_t k = 0; k < N_OPT_FIELDS; k++) {
        const char *p = (const char *)&t->o + opt_fields[k].off;
        double v = opt_fields[k].type == 0   ? *(const int *)(const void *)p
                   : opt_fields[k].type == 1 ? (double)*(const int64_t *)(const void *)p
                                             : *(const double *)(const void *)p;
        rg_jadd_num(opts, opt_fields[k].name, v);
    }
    cJSON_AddItemToObject(opts, "seed", u64_string(t->o.seed));
    double dz[4][RG_TRAIN_MAX_DIMS];
    for (int k = 0; k < t->o.dims; k++) {
        dz[0][k] = t->o.elem[k];
        dz[1][k] = t->o.bins[k];
        dz[2][k] = t->o.low[k];
        dz[3][k] = t->o.high[k];
    }
    cJSON_AddItemToObject(opts, "elem", doubles(dz[0], t->o.dims));
    cJSON_AddItemToObject(opts, "bins", doubles(dz[1], t->o.dims));
    cJSON_AddItemToObject(opts, "low", doubles(dz[2], t->o.dims));
    cJSON_AddItemToObject(opts, "high", doubles(dz[3], t->o.dims));
    // The config's label (builtin:NAME or its path), so a resumed run's summary.json names it too.
    cJSON_AddStringToObject(s, "config_label", rg_model_label(t->m));
    cJSON *rng = cJSON_AddArrayToObject(s, "rng");
    for (int k = 0; k < 4; k++)
        cJSON_AddItemToArray(rng, u64_string(t->rng.s[k]));
    rg_jadd_num(s, "used", (double)t->used);
    rg_jadd_num(s, "iteration", (double)t->iteration);
    rg_jadd_num(s, "steps", (double)t->steps);
    rg_jadd_num(s, "next_eval", t->next_eval == INT64_MAX ? -1.0 : (double)t->next_eval);
    rg_jadd_num(s, "rows", (double)t->nrows);
    cJSON_AddBoolToObject(s, "done", t->done);
    cJSON *ev = cJSON_AddArrayToObject(s, "evaluations");
    for (size_t i = 0; i < t->nevals; i++) {
        double v[3] = {(double)t->evals[i].episode, t->evals[i].mean_return, t->evals[i].bound_fraction};
        cJSON_AddItemToArray(ev, doubles(v, 3));
    }
    if (t->o.agent == RG_AGENT_LINEAR) {
        cJSON *n = cJSON_AddObjectToObject(s, "normalizer");
        rg_jadd_num(n, "count", t->norm_n);
        cJSON_AddItemToObject(n, "sum", doubles(t->norm_s1, t->pol->d));
        cJSON_AddItemToObject(n, "sum_sq", doubles(t->norm_s2, t->pol->d));
    }
    return s;
}

static int write_progress(const rg_trainer *t, const char *dir, char *err, size_t errlen)
{
    char path[4096];
    rg_ofile *f;
    snprintf(path, sizeof path, "%s/progress.csv", dir);
    int rc = rg_ofile_open(path, 0, &f, err, errlen);
    if (rc)
        return rc;
    rg_ofile_printf(f, "episode,return,max_altitude,success,bound,epsilon_or_iteration,phase\n");
    rg_ofile_write(f, t->csv, t->csv_len);
    return rg_ofile_commit(f, err, errlen);
}

int rg_trainer_checkpoint(const rg_trainer *t, const char *dir, char *err, size_t errlen)
{
    char path[4096];
    if (!writer(t))
        return RG_OK;
    int rc = write_progress(t, dir, err, errlen);
    if (rc)
        return rc;
    cJSON *doc = rg_policy_to_json(t->pol);
    if (!doc)
        return fail(err, errlen, RG_ENOMEM, "out of memory");
    cJSON_AddItemToObject(doc, "hyperparameters", hyperparameters(t));
    cJSON_AddItemToObject(doc, "trainer", trainer_state(t));
    snprintf(path, sizeof path, "%s/policy.json", dir);
    rc = rg_json_write_atomic(doc, path, err, errlen);
    cJSON_Delete(doc);
    return rc;
}

/* ---- the run ---- */

static cJSON *stats_json(const rg_eval_stats *s)
{
    cJSON *o = cJSON_CreateObject();
    rg_jadd_num(o, "episodes", s->episodes);
    rg_jadd_num(o, "mean_return", s->mean_return);
    rg_jadd_num(o, "std_return", s->std_return);
    rg_jadd_num(o, "mean_max_altitude", s->mean_max_altitude);
    rg_jadd_num(o, "success_rate", s->success_rate);
    rg_jadd_num(o, "mean_bound", s->mean_bound);
    rg_jadd_num(o, "bound_fraction", s->bound_fraction);
    return o;
}

/* Evaluates the current policy on the held-out seeds and records the episodes as rows. */
static int periodic_eval(rg_trainer *t, rg_eval_stats *st)
{
    int M = t->o.eval_episodes;
    rg_info *infos = malloc((size_t)M * sizeof *infos);
    if (!infos)
        return RG_ENOMEM;
    int rc = rg_evaluate_ex(t->pol, t->m, M, t->o.seed, t->o.threads, st, NULL, infos, NULL);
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
        rc = rg_trainer_add_row(t, infos[j].episode_return, infos[j].max_altitude, infos[j].bound,
                                t->o.agent == RG_AGENT_LINEAR ? (double)t->iteration : rg_tabular_epsilon(t),
                                infos[j].failure == RG_FAILURE_NONE, 1);
    }
    free(infos);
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
    if ((rc = rg_evaluate_ex(t->pol, t->m, M, t->o.seed, t->o.threads, &st, NULL, infos, fired))) {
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
        rc = rg_evaluate_ex(b, t->m, M, t->o.seed, t->o.threads, &bs, NULL, binfos, NULL);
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
    rg_jadd_num(summary, "iterations", (double)t->iteration);
    rg_jadd_num(summary, "environment_steps", (double)t->steps);
    sched = rg_schedules_to_json(t->m, M, fired, seeds, infos);
    if (!sched) {
        rc = fail(err, errlen, RG_ENOMEM, "out of memory");
        goto done;
    }
    snprintf(path, sizeof path, "%s/schedules.json", dir);
    if (writer(t) && (rc = rg_json_write_atomic(sched, path, err, errlen)))
        goto done;
    snprintf(path, sizeof path, "%s/summary.json", dir);
    if (writer(t) && (rc = rg_json_write_atomic(summary, path, err, errlen)))
        goto done;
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
    double sr = 0, sb = 0;
    size_t k = 0;
    for (size_t i = t->nrows; i > 0 && k < 1000; i--)
        if (!t->rows[i - 1].phase) {
            sr += t->rows[i - 1].ret;
            sb += t->rows[i - 1].bound;
            k++;
        }
    p->episodes_done = t->used;
    p->episodes_total = t->o.episodes;
    p->recent_return = k ? sr / (double)k : 0.0;
    p->recent_bound = k ? sb / (double)k : 0.0;
    p->epsilon_or_iteration = t->o.agent == RG_AGENT_LINEAR ? (double)t->iteration : rg_tabular_epsilon(t);
    p->final = final;
}

int rg_trainer_run(rg_trainer *t, const char *dir, rg_train_progress_fn progress, void *user, char *err,
                   size_t errlen)
{
    static const char *const outputs[] = {"policy.json", "progress.csv", "schedules.json", "summary.json"};
    int rc;
    for (size_t k = 0; writer(t) && k < sizeof outputs / sizeof outputs[0]; k++) {
        char path[4096]; // what a killed run left half-written
        snprintf(path, sizeof path, "%s/%s", dir, outputs[k]);
        rg_ofile_clean(path);
    }
    if (t->done)
        return RG_OK;
    if (writer(t) && (rc = rg_mkdirs(dir, err, errlen)))
        return rc;
    const int64_t round = rg_trainer_round_cost(&t->o), reserve = final_cost(t), M = t->o.eval_episodes;
    rg_train_progress pr;
    while (t->used + round + reserve <= t->o.episodes) {
        rc = t->o.agent == RG_AGENT_LINEAR ? rg_ars_iteration(t) : rg_tabular_round(t);
        if (rc)
            return fail(err, errlen, rc, rg_strerror(rc));
        if (t->used >= t->next_eval) {
            while (t->next_eval <= t->used)
                t->next_eval += t->o.eval_every;
            if (t->used + M + reserve <= t->o.episodes) {
                rg_eval_stats st;
                if ((rc = periodic_eval(t, &st)))
                    return fail(err, errlen, rc, rg_strerror(rc));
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
