/* The tabular agent: Q-learning (default), SARSA or every-visit Monte Carlo control over a
 * discretization of the observation, epsilon-greedy, with linear decay of epsilon and of the
 * step size over a fraction of the budget. Several environments learn into one table; their
 * updates are applied in environment order after each vector step, so results do not depend on
 * the thread count. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rocketgym/error.h"
#include "trainer_internal.h"

/* Steps one Monte Carlo trajectory may hold before it grows. */
#define RG_TRAJ_START 256

static double progress_fraction(const rg_trainer *t)
{
    double span = t->o.decay_fraction * (double)t->o.episodes;
    return span > 0 ? fmin(1.0, (double)t->used / span) : 1.0;
}

double rg_tabular_epsilon(const rg_trainer *t)
{
    return t->o.epsilon + (t->o.epsilon_end - t->o.epsilon) * progress_fraction(t);
}

static double step_size(const rg_trainer *t)
{
    return t->o.alpha + (t->o.alpha_end - t->o.alpha) * progress_fraction(t);
}

int rg_tabular_setup(rg_trainer *t)
{
    int n = t->o.envs;
    // The table's updates are sequential, step by step, so the round's few environments are stepped
    // on one thread: handing a 16-environment step to a second thread costs more than it saves
    // (measured: 2.6x slower). Evaluations still use o.threads.
    int rc = rg_vec_create(t->m, n, 1, &t->vec, NULL, 0);
    if (rc)
        return rc;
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
        return RG_ENOMEM;
    if (!t->pol) {
        rg_discretization dz;
        memset(&dz, 0, sizeof dz);
        dz.dims = t->o.dims;
        for (int k = 0; k < dz.dims; k++) {
            dz.elem[k] = t->o.elem[k];
            dz.bins[k] = t->o.bins[k];
            dz.lo[k] = t->o.low[k];
            dz.hi[k] = t->o.high[k];
        }
        t->pol = rg_policy_new(t->m, RG_POL_TABULAR, "tabular");
        if (!t->pol)
            return RG_ENOMEM;
        if ((rc = rg_policy_tabular_alloc(t->pol, &dz)))
            return rc;
    }
    if (t->o.method == RG_TD_MC) {
        t->traj_cap = RG_TRAJ_START;
        t->traj_s = malloc((size_t)n * (size_t)t->traj_cap * sizeof *t->traj_s);
        t->traj_a = malloc((size_t)n * (size_t)t->traj_cap * sizeof *t->traj_a);
        t->traj_r = malloc((size_t)n * (size_t)t->traj_cap * sizeof *t->traj_r);
        if (!t->traj_s || !t->traj_a || !t->traj_r)
            return RG_ENOMEM;
    }
    return RG_OK;
}

static int32_t choose(rg_trainer *t, const float *qrow, double eps)
{
    const int actions = t->pol->actions;
    if (rg_rng_uniform(&t->rng) < eps)
        return (int32_t)rg_rng_below(&t->rng, (uint64_t)actions);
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
static int grow_traj(rg_trainer *t)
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

int rg_tabular_round(rg_trainer *t)
{
    rg_policy *p = t->pol;
    const int n = t->nenv, d = p->d, actions = p->actions, method = t->o.method;
    const double eps = rg_tabular_epsilon(t), alpha = step_size(t), gamma = t->o.gamma;
    size_t state[1024];
    int len[1024];
    if (n < 1 || n > 1024)
        return RG_EINVAL;
    for (int i = 0; i < n; i++)
        t->seeds[i] = rg_rng_next(&t->rng) & ~(1ULL << 63); // training seeds: top bit clear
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
        uint8_t was_done[1024];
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
        t->used++;
        t->steps += info.steps;
        int rc = rg_trainer_add_row(t, info.episode_return, info.max_altitude, info.bound, eps,
                                    info.failure == RG_FAILURE_NONE, 0);
        if (rc)
            return rc;
    }
    t->iteration++;
    return RG_OK;
}
