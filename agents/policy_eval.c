/* Evaluation of a policy on held-out episodes, over the vector API. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "policy_internal.h"
#include "pool.h"
#include "rocketgym/error.h"
#include "rocketgym/vec.h"
#include "slices.h"

/* Environments stepped together while evaluating (on each thread). */
#define RG_EVAL_BATCH 256

uint64_t rg_eval_seed(uint64_t seed, int64_t j)
{
    uint64_t s = seed ^ 0x6A09E667F3BCC909ULL;
    uint64_t base = rg_splitmix64(&s);
    return (base + (uint64_t)j * 0x9E3779B97F4A7C15ULL) | (1ULL << 63);
}

int rg_evaluate(const rg_policy *p, const rg_model *m, int episodes, uint64_t seed, int threads, rg_eval_stats *out,
                double *returns)
{
    return rg_evaluate_ex(p, m, episodes, seed, threads, out, returns, NULL, NULL);
}

void rg_eval_stats_of(const rg_info *infos, int n, rg_eval_stats *out)
{
    double sum = 0, alt = 0, bound = 0, ceiling = 0, var = 0;
    int ok = 0;
    for (int j = 0; j < n; j++) {
        sum += infos[j].episode_return;
        alt += infos[j].max_altitude;
        bound += infos[j].bound;
        ceiling += infos[j].ceiling;
        ok += infos[j].failure == RG_FAILURE_NONE;
    }
    double mean = n > 0 ? sum / n : 0.0;
    for (int j = 0; j < n; j++)
        var += (infos[j].episode_return - mean) * (infos[j].episode_return - mean);
    out->episodes = n;
    out->mean_return = mean;
    out->std_return = n > 0 ? sqrt(var / n) : 0.0;
    out->mean_max_altitude = n > 0 ? alt / n : 0.0;
    out->success_rate = n > 0 ? (double)ok / n : 0.0;
    out->mean_bound = n > 0 ? bound / n : 0.0;
    out->mean_ceiling = n > 0 ? ceiling / n : 0.0;
    out->bound_fraction = bound > 0 ? sum / bound : 0.0;
}

static const char *const stats_names[RG_EVAL_STATS_COUNT] = {"episodes",          "mean_return",   "std_return",
                                                             "mean_max_altitude", "success_rate",  "mean_bound",
                                                             "mean_ceiling",      "bound_fraction"};

const char *rg_eval_stats_name(int i) { return i >= 0 && i < RG_EVAL_STATS_COUNT ? stats_names[i] : NULL; }

double rg_eval_stats_value(const rg_eval_stats *s, int i)
{
    const double v[RG_EVAL_STATS_COUNT] = {s->episodes,     s->mean_return, s->std_return,   s->mean_max_altitude,
                                           s->success_rate, s->mean_bound,  s->mean_ceiling, s->bound_fraction};
    return i >= 0 && i < RG_EVAL_STATS_COUNT ? v[i] : 0.0;
}

int rg_evaluate_ex(const rg_policy *p, const rg_model *m, int episodes, uint64_t seed, int threads, rg_eval_stats *out,
                   double *returns, rg_info *infos, rg_schedule *fired)
{
    if (!out || episodes < 1)
        return RG_EINVAL;
    rg_info *all = infos ? infos : malloc((size_t)episodes * sizeof *all);
    if (!all)
        return RG_ENOMEM;
    int rc = rg_evaluate_range(p, m, 0, episodes, seed, threads, all, fired);
    if (!rc) {
        rg_eval_stats_of(all, episodes, out);
        for (int j = 0; returns && j < episodes; j++)
            returns[j] = all[j].episode_return;
    }
    if (all != infos)
        free(all);
    return rc;
}

/* Evaluation episodes [lo, hi) of a range, flown on one thread (each episode's result depends on
 * its seed and the policy alone, so not on the lanes or thread that fly it). */
static int fly_range(const rg_policy *p, const rg_model *m, int64_t first, int lo, int hi, uint64_t seed,
                     rg_info *infos, rg_schedule *fired)
{
    const int n = hi - lo, batch = n < RG_EVAL_BATCH ? n : RG_EVAL_BATCH, d = p->d;
    int rc;
    rg_vec *v = NULL;
    if ((rc = rg_vec_create(m, batch, 1, &v, NULL, 0)))
        return rc;
    rg_vec_set_autoreset(v, RG_AUTORESET_DISABLED);
    float *obs = malloc((size_t)batch * (size_t)d * sizeof *obs);
    uint64_t *seeds = malloc((size_t)batch * sizeof *seeds);
    int32_t *act = malloc((size_t)batch * sizeof *act);
    uint8_t *te = malloc((size_t)batch), *tr = malloc((size_t)batch);
    if (!obs || !seeds || !act || !te || !tr) {
        rc = RG_ENOMEM;
        goto done;
    }
    for (int j0 = lo; j0 < hi; j0 += batch) {
        // The last batch reuses the vector; surplus environments replay the batch's first seed.
        int nb = hi - j0 < batch ? hi - j0 : batch;
        for (int i = 0; i < batch; i++)
            seeds[i] = rg_eval_seed(seed, first + j0 + (i < nb ? i : 0));
        rg_vec_reset_seeds(v, seeds, obs);
        memset(te, 0, (size_t)batch);
        memset(tr, 0, (size_t)batch);
        for (int32_t step = 0;; step++) {
            int running = 0;
            for (int i = 0; i < batch; i++) {
                running += !te[i] && !tr[i];
                act[i] = rg_policy_act(p, obs + (size_t)i * (size_t)d, seeds[i], step);
            }
            if (!running)
                break;
            rg_vec_step(v, act, obs, NULL, te, tr);
            for (int i = 0; fired && i < nb; i++) {
                rg_info info;
                rg_schedule *s = &fired[j0 + i];
                rg_vec_info(v, i, &info);
                if (info.steps == step + 1 && (s->n == 0 || s->mask[s->n - 1] != info.fired) &&
                    rg_schedule_append(s, (double)step * rg_model_dt(m), info.fired)) {
                    rc = RG_ENOMEM;
                    goto done;
                }
            }
        }
        for (int i = 0; i < nb; i++)
            rg_vec_info(v, i, &infos[j0 + i]);
    }
    rc = RG_OK;
done:
    free(obs);
    free(seeds);
    free(act);
    free(te);
    free(tr);
    rg_vec_free(v);
    return rc;
}

/* An evaluation cut into parts of whole episodes, which the pool's threads share out. */
typedef struct eval_job {
    const rg_policy *p;
    const rg_model *m;
    int64_t first;
    int count;
    uint64_t seed;
    rg_info *infos;
    rg_schedule *fired;
    int *rc; // per part
} eval_job;

static void fly_part(void *ctx, int k, int parts)
{
    const eval_job *e = ctx;
    int lo, hi;
    rg_pool_slice(e->count, k, parts, RG_SLICE_ENVS, &lo, &hi);
    e->rc[k] = lo < hi ? fly_range(e->p, e->m, e->first, lo, hi, e->seed, e->infos, e->fired) : RG_OK;
}

int rg_evaluate_range(const rg_policy *p, const rg_model *m, int64_t first, int episodes, uint64_t seed, int threads,
                      rg_info *infos, rg_schedule *fired)
{
    if (!p || !m || !infos || episodes < 1 || threads < 1 || first < 0)
        return RG_EINVAL;
    if (fired)
        memset(fired, 0, (size_t)episodes * sizeof *fired);
    if (rg_obs_size(m) != p->d || rg_action_count(m) != p->actions)
        return RG_EMISMATCH;
    int parts = rg_slice_count(episodes, threads), rc = RG_OK; // on several threads: slices.h
    if (threads == 1 || parts == 1)
        return fly_range(p, m, first, 0, episodes, seed, infos, fired);
    eval_job e = {p, m, first, episodes, seed, infos, fired, calloc((size_t)parts, sizeof(int))};
    rg_pool pool;
    if (!e.rc)
        return RG_ENOMEM;
    if ((rc = rg_pool_init(&pool, threads < parts ? threads : parts)) == RG_OK) {
        rg_pool_run_parts(&pool, fly_part, &e, parts);
        for (int k = 0; k < parts && !rc; k++)
            rc = e.rc[k];
    }
    rg_pool_free(&pool); // also after a failed start: it frees what was made
    free(e.rc);
    return rc;
}
