/* The tabular agent: Q-learning (default), SARSA or every-visit Monte Carlo control over a
 * discretization of the observation, epsilon-greedy, with linear decay of epsilon and of the
 * step size over a fraction of the budget. Several environments learn into one table; their
 * updates are applied in environment order after each vector step, so results do not depend on
 * the thread count. */
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "agent.h"
#include "rocketgym/error.h"
#include "rocketgym/vec.h"

/* Steps one Monte Carlo trajectory may hold before it grows. */
#define RG_TRAJ_START 256
/* Most environments learning together (sizes the round's arrays). */
#define RG_TAB_MAX_ENVS 1024
/* Most bins per element. */
#define RG_TAB_MAX_BINS 1000

/* The agent's state. */
typedef struct tab {
    const rg_model *m;
    const rg_train_opts *o;
    rg_rng *rng;    // the trainer's
    rg_policy *pol; // the trainer's
    rg_vec *vec;
    int nenv;
    float *obs;
    int32_t *act;
    float *rew;
    uint8_t *te, *tr;
    uint64_t *seeds;
    // Monte Carlo: per environment trajectory of (row, action, reward)
    size_t *traj_s;
    int32_t *traj_a;
    float *traj_r;
    int traj_cap;
} tab;

static double progress_fraction(const rg_train_opts *o, int64_t used)
{
    double span = o->decay_fraction * (double)o->episodes;
    return span > 0 ? fmin(1.0, (double)used / span) : 1.0;
}

/* The epsilon in force. */
static double tab_measure(const rg_train_opts *o, int64_t used, int64_t rounds)
{
    (void)rounds;
    return o->epsilon + (o->epsilon_end - o->epsilon) * progress_fraction(o, used);
}

static double step_size(const rg_train_opts *o, int64_t used)
{
    return o->alpha + (o->alpha_end - o->alpha) * progress_fraction(o, used);
}

static void tab_destroy(void *state)
{
    tab *t = state;
    if (!t)
        return;
    rg_vec_free(t->vec);
    free(t->obs);
    free(t->act);
    free(t->rew);
    free(t->te);
    free(t->tr);
    free(t->seeds);
    free(t->traj_s);
    free(t->traj_a);
    free(t->traj_r);
    free(t);
}

/* The discretization o asks for. */
static void discretization_of(const rg_train_opts *o, rg_discretization *dz)
{
    memset(dz, 0, sizeof *dz);
    dz->dims = o->dims;
    for (int k = 0; k < dz->dims; k++) {
        dz->elem[k] = o->elem[k];
        dz->bins[k] = o->bins[k];
        dz->lo[k] = o->low[k];
        dz->hi[k] = o->high[k];
    }
}

/* Checks that the checkpoint's table is the one o describes. */
static int check_table(const rg_train_opts *o, const rg_policy *p, const rg_jctx *ctx)
{
    const rg_discretization *d = &p->disc;
    if (d->dims != o->dims)
        return rg_jfail(ctx, RG_ECONFIG, "trainer.opts.dims", "is %d, but the table discretizes %d elements", o->dims,
                        d->dims);
    for (int k = 0; k < o->dims; k++)
        if (d->elem[k] != o->elem[k] || d->bins[k] != o->bins[k] || d->lo[k] != o->low[k] || d->hi[k] != o->high[k]) {
            char path[64];
            snprintf(path, sizeof path, "trainer.opts.bins[%d]", k);
            return rg_jfail(ctx, RG_ECONFIG, path, "element %d does not match the table (%d bins over [%.17g, %.17g])",
                            k, d->bins[k], d->lo[k], d->hi[k]);
        }
    return RG_OK;
}

static int tab_create(const rg_model *m, const rg_train_opts *o, rg_rng *rng, rg_policy **pol, void **state,
                      const rg_jctx *ctx)
{
    tab *t = calloc(1, sizeof *t);
    *state = t;
    if (!t)
        return rg_jfail(ctx, RG_ENOMEM, NULL, "out of memory");
    t->m = m;
    t->o = o;
    t->rng = rng;
    int n = o->envs;
    // The table's updates are sequential, step by step, so the round's few environments are stepped
    // on one thread: handing a 16-environment step to a second thread costs more than it saves
    // (measured: 2.6x slower). Evaluations still use o.threads.
    int rc = rg_vec_create(t->m, n, 1, &t->vec, NULL, 0);
    if (rc)
        return rg_jfail(ctx, rc, NULL, "cannot make the environments: %s", rg_strerror(rc));
    rg_vec_set_autoreset(t->vec, RG_AUTORESET_DISABLED);
    size_t d = (size_t)rg_obs_size(t->m);
    t->nenv = n;
    t->obs = malloc((size_t)n * d * sizeof *t->obs);
    t->act = malloc((size_t)n * sizeof *t->act);
    t->rew = malloc((size_t)n * sizeof *t->rew);
    t->te = malloc((size_t)n);
    t->tr = malloc((size_t)n);
    t->seeds = malloc((size_t)n * sizeof *t->seeds);
    if (!t->obs || !t->act || !t->rew || !t->te || !t->tr || !t->seeds)
        return rg_jfail(ctx, RG_ENOMEM, NULL, "out of memory");
    if (*pol && (rc = check_table(o, *pol, ctx)))
        return rc;
    if (!*pol) {
        rg_discretization dz;
        discretization_of(o, &dz);
        *pol = rg_policy_new(m, RG_POL_TABULAR, "tabular");
        if (!*pol)
            return rg_jfail(ctx, RG_ENOMEM, NULL, "out of memory");
        if ((rc = rg_policy_tabular_alloc(*pol, &dz)))
            return rg_jfail(ctx, rc, NULL, "%s",
                            rc == RG_ELIMIT ? "the table is over the size limit" : rg_strerror(rc));
    }
    t->pol = *pol;
    if (o->method == RG_TD_MC) {
        t->traj_cap = RG_TRAJ_START;
        t->traj_s = malloc((size_t)n * (size_t)t->traj_cap * sizeof *t->traj_s);
        t->traj_a = malloc((size_t)n * (size_t)t->traj_cap * sizeof *t->traj_a);
        t->traj_r = malloc((size_t)n * (size_t)t->traj_cap * sizeof *t->traj_r);
        if (!t->traj_s || !t->traj_a || !t->traj_r)
            return rg_jfail(ctx, RG_ENOMEM, NULL, "out of memory");
    }
    return RG_OK;
}

static int32_t choose(tab *t, const float *qrow, double eps)
{
    const int actions = t->pol->actions;
    if (rg_rng_uniform(t->rng) < eps)
        return (int32_t)rg_rng_below(t->rng, (uint64_t)actions);
    return rg_argmax(qrow, actions);
}

static float row_max(const float *q, int actions)
{
    float m = q[0];
    for (int a = 1; a < actions; a++)
        m = q[a] > m ? q[a] : m;
    return m;
}

/* Doubles every trajectory's capacity, keeping what each holds. */
static int grow_traj(tab *t)
{
    size_t n = (size_t)t->nenv, old = (size_t)t->traj_cap, cap = 2 * old;
    size_t *s = malloc(n * cap * sizeof *s);
    int32_t *a = malloc(n * cap * sizeof *a);
    float *r = malloc(n * cap * sizeof *r);
    if (!s || !a || !r) {
        free(s);
        free(a);
        free(r);
        return RG_ENOMEM;
    }
    for (size_t i = 0; i < n; i++) {
        memcpy(s + i * cap, t->traj_s + i * old, old * sizeof *s);
        memcpy(a + i * cap, t->traj_a + i * old, old * sizeof *a);
        memcpy(r + i * cap, t->traj_r + i * old, old * sizeof *r);
    }
    free(t->traj_s);
    free(t->traj_a);
    free(t->traj_r);
    t->traj_s = s;
    t->traj_a = a;
    t->traj_r = r;
    t->traj_cap = (int)cap;
    return RG_OK;
}

static int tab_round(void *self, int64_t used, rg_episode *out)
{
    tab *t = self;
    rg_policy *p = t->pol;
    const int n = t->nenv, d = p->d, actions = p->actions, method = t->o->method;
    const double eps = tab_measure(t->o, used, 0), alpha = step_size(t->o, used), gamma = t->o->gamma;
    size_t state[RG_TAB_MAX_ENVS];
    int len[RG_TAB_MAX_ENVS];
    if (n < 1 || n > RG_TAB_MAX_ENVS)
        return RG_EINVAL;
    for (int i = 0; i < n; i++)
        t->seeds[i] = rg_rng_next(t->rng) & ~(1ULL << 63); // training seeds: top bit clear
    rg_vec_reset_seeds(t->vec, t->seeds, t->obs);
    memset(t->te, 0, (size_t)n);
    memset(t->tr, 0, (size_t)n);
    for (int i = 0; i < n; i++) {
        state[i] = rg_discretize(&p->disc, t->obs + (size_t)i * (size_t)d);
        t->act[i] = choose(t, p->q + state[i] * (size_t)actions, eps);
        len[i] = 0;
    }
    for (;;) {
        int running = 0;
        for (int i = 0; i < n; i++)
            running += !t->te[i] && !t->tr[i];
        if (!running)
            break;
        uint8_t was_done[RG_TAB_MAX_ENVS];
        for (int i = 0; i < n; i++)
            was_done[i] = t->te[i] || t->tr[i];
        rg_vec_step(t->vec, t->act, t->obs, t->rew, t->te, t->tr);
        for (int i = 0; i < n; i++) {
            if (was_done[i])
                continue;
            size_t s = state[i], s2 = rg_discretize(&p->disc, t->obs + (size_t)i * (size_t)d);
            float *q = p->q + s * (size_t)actions, *q2 = p->q + s2 * (size_t)actions;
            int32_t a = t->act[i];
            double r = t->rew[i];
            int terminal = t->te[i], ended = terminal || t->tr[i];
            int32_t next = ended ? 0 : choose(t, q2, eps);
            if (method == RG_TD_MC) {
                if (len[i] == t->traj_cap && grow_traj(t))
                    return RG_ENOMEM;
                size_t k = (size_t)i * (size_t)t->traj_cap + (size_t)len[i]++;
                t->traj_s[k] = s;
                t->traj_a[k] = a;
                t->traj_r[k] = (float)r;
                if (ended) { // every-visit returns, backwards
                    double g = 0;
                    for (int j = len[i] - 1; j >= 0; j--) {
                        size_t kj = (size_t)i * (size_t)t->traj_cap + (size_t)j;
                        g = t->traj_r[kj] + gamma * g;
                        float *qj = p->q + t->traj_s[kj] * (size_t)actions + t->traj_a[kj];
                        *qj = (float)(*qj + alpha * (g - *qj));
                    }
                }
            } else {
                // Truncation at the horizon is not terminal: bootstrap from the next state.
                double boot = terminal ? 0.0 : method == RG_TD_SARSA && !ended ? q2[next] : row_max(q2, actions);
                q[a] = (float)(q[a] + alpha * (r + gamma * boot - q[a]));
            }
            state[i] = s2;
            t->act[i] = next;
        }
    }
    for (int i = 0; i < n; i++) {
        rg_info info;
        rg_vec_info(t->vec, i, &info);
        out[i] = (rg_episode){info.episode_return, info.max_altitude, info.bound, info.failure == RG_FAILURE_NONE,
                              info.steps, t->seeds[i]};
    }
    return RG_OK;
}

static int64_t tab_round_cost(const rg_train_opts *o) { return o->envs; }

static const char *const tab_methods[] = {"q", "sarsa", "mc", NULL}; // RG_TD_Q, RG_TD_SARSA, RG_TD_MC

/* The attitude as the thrusters see it: inertial up in body y and z, and the body rates. */
static void tab_defaults(rg_train_opts *o, const rg_model *m)
{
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
        o->low[o->dims] = -range[k];
        o->high[o->dims] = range[k];
        o->dims++;
    }
}

static int tab_check(const rg_train_opts *o, const rg_model *m, const rg_jctx *ctx, const char *prefix)
{
    char path[96];
    for (int k = 0; k < o->dims; k++) {
        if (o->elem[k] >= rg_obs_size(m)) {
            snprintf(path, sizeof path, "%s%selem[%d]", prefix ? prefix : "", prefix ? "." : "", k);
            return rg_jfail(ctx, RG_EINVAL, path, "must be 0 to %d (an observation element), got %d",
                            rg_obs_size(m) - 1, o->elem[k]);
        }
        if (!(o->low[k] < o->high[k])) {
            snprintf(path, sizeof path, "%s%shigh[%d]", prefix ? prefix : "", prefix ? "." : "", k);
            return rg_jfail(ctx, RG_EINVAL, path, "must be over low (%.17g), got %.17g", o->low[k], o->high[k]);
        }
    }
    return RG_OK;
}

static int tab_describe(const rg_train_opts *o, cJSON *h)
{
    cJSON_AddStringToObject(h, "algorithm", tab_methods[o->method]);
    rg_jadd_num(h, "envs", o->envs);
    rg_jadd_num(h, "alpha", o->alpha);
    rg_jadd_num(h, "alpha_end", o->alpha_end);
    rg_jadd_num(h, "epsilon", o->epsilon);
    rg_jadd_num(h, "epsilon_end", o->epsilon_end);
    rg_jadd_num(h, "decay_fraction", o->decay_fraction);
    return rg_jadd_num(h, "gamma", o->gamma) ? RG_OK : RG_ENOMEM;
}

#define TAB_OPT(name, type, lo, hi, open, def, flags, help)                                                        \
    {#name, type, offsetof(rg_train_opts, name), lo, hi, open, NULL, def, NULL, flags, help}
static const rg_option tab_options[] = {
    {"method", RG_OPT_CHOICE, offsetof(rg_train_opts, method), 0, 0, 0, NULL, RG_TD_Q, tab_methods,
     RG_OPT_SET | RG_OPT_SAVED, "learning rule"},
    TAB_OPT(envs, RG_OPT_INT, 1, RG_TAB_MAX_ENVS, 0, 16, RG_OPT_SET | RG_OPT_SAVED,
            "environments learning together into one table"),
    TAB_OPT(alpha, RG_OPT_REAL, 0, 1, 1, 0.2, RG_OPT_SET | RG_OPT_SAVED, "step size at the start"),
    TAB_OPT(alpha_end, RG_OPT_REAL, 0, 1, 0, 0.02, RG_OPT_SET | RG_OPT_SAVED,
            "step size from decay_fraction of the budget on"),
    TAB_OPT(epsilon, RG_OPT_REAL, 0, 1, 0, 0.5, RG_OPT_SET | RG_OPT_SAVED, "exploration at the start"),
    TAB_OPT(epsilon_end, RG_OPT_REAL, 0, 1, 0, 0.0, RG_OPT_SET | RG_OPT_SAVED,
            "exploration from decay_fraction of the budget on"),
    TAB_OPT(decay_fraction, RG_OPT_REAL, 0, 1, 0, 0.8, RG_OPT_SET | RG_OPT_SAVED,
            "fraction of the budget over which both decay linearly"),
    TAB_OPT(gamma, RG_OPT_REAL, 0, 1, 0, 1.0, RG_OPT_SET | RG_OPT_SAVED, "discount"),
    TAB_OPT(dims, RG_OPT_INT, 1, RG_TRAIN_MAX_DIMS, 0, 0, RG_OPT_SAVED, "observation elements discretized"),
    TAB_OPT(elem, RG_OPT_INTS, 0, INT_MAX, 0, 0, RG_OPT_SAVED, "their indices in the observation"),
    TAB_OPT(bins, RG_OPT_INTS, 1, RG_TAB_MAX_BINS, 0, 7, RG_OPT_SET | RG_OPT_SAVED, "bins per element"),
    TAB_OPT(low, RG_OPT_REALS, -DBL_MAX, DBL_MAX, 0, 0, RG_OPT_SAVED, "range low of each element"),
    TAB_OPT(high, RG_OPT_REALS, -DBL_MAX, DBL_MAX, 0, 0, RG_OPT_SAVED, "range high of each element"),
};

const rg_agent_ops rg_agent_tabular = {
    .name = "tabular",
    .policy_kind = "tabular",
    .round_name = "round",
    .measure_name = "epsilon",
    .options = tab_options,
    .noptions = sizeof tab_options / sizeof tab_options[0],
    .defaults = tab_defaults,
    .check = tab_check,
    .round_cost = tab_round_cost,
    .measure = tab_measure,
    .describe = tab_describe,
    .create = tab_create,
    .round = tab_round,
    .destroy = tab_destroy,
};
