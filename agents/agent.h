/* Internal: what an agent is to the trainer. An agent is one file holding its private state, its
 * option list and one rg_agent_ops table; agents/registry.c lists the tables. The trainer owns
 * the budget, the progress rows, evaluations and checkpoints, and reaches the agent only through
 * these functions. */
#ifndef RG_AGENT_H
#define RG_AGENT_H

#include <stdint.h>

#include <cjson/cJSON.h>

#include "jsonutil.h"
#include "policy_internal.h"
#include "pool.h"
#include "rocketgym/agents.h"
#include "rocketgym/comm.h"
#include "rocketgym/rng.h"
#include "train_options.h"

/* Work the trainer hands a round: fn(ctx) once, on one of the round's threads that would
 * otherwise wait for the others (rg_pool_run_parts_side), beside the flights still in progress;
 * it touches none of the agent's state. */
typedef struct rg_side {
    void (*fn)(void *ctx);
    void *ctx;
} rg_side;

/* The outcome of one training episode, as a round reports it. */
typedef struct rg_episode {
    double ret;     // return
    double max_alt; // m
    double bound;   // m
    int success;    // 1 when not failed
    int64_t steps;  // environment steps
    uint64_t seed;  // its reset seed (a training seed: top bit clear)
} rg_episode;

typedef struct rg_agent_ops {
    const char *name;         // --agent NAME, trainer.agent of checkpoints
    const char *policy_kind;  // the kind of policy it learns (rg_policy_kind)
    const char *round_name;   // what one round is called in messages ("iteration", "round")
    const char *measure_name; // its progress measure: progress.csv column, rg_train_progress.measure_name
    const rg_option *options; // its options (after the shared rg_common_options)
    size_t noptions;
    /* Fills what the option list cannot (per-model defaults such as arrays). May be NULL. */
    void (*defaults)(rg_train_conf *o, const rg_model *m);
    /* Rules between options or with the model, beyond each option's range (messages name
     * "prefix.key"). Returns 0 or RG_EINVAL. May be NULL. */
    int (*check)(const rg_train_conf *o, const rg_model *m, const rg_jctx *ctx, const char *prefix);
    /* Episodes one round uses. */
    int64_t (*round_cost)(const rg_train_conf *o);
    /* The progress measure after `rounds` rounds, with `used` episodes of the budget used. */
    double (*measure)(const rg_train_conf *o, int64_t used, int64_t rounds);
    /* Adds the agent's own entries ("algorithm", its hyperparameters) to policy.json's
     * hyperparameters. Returns 0 or RG_ENOMEM. */
    int (*describe)(const rg_train_conf *o, cJSON *h);
    /* Creates the agent's state for m and o (validated; both outlive it), drawing from rng (the
     * trainer's). *pol is NULL for a fresh run (the agent makes the policy, which the trainer
     * then owns) or the checkpoint's policy (the agent checks that it fits o; messages through
     * ctx). */
    int (*create)(const rg_model *m, const rg_train_conf *o, rg_rng *rng, rg_policy **pol, void **state,
                  const rg_jctx *ctx);
    /* Spreads rounds over the processes of comm (size > 1). NULL (the member or the comm): every
     * process runs every round whole (the trainer still shards the evaluations). */
    int (*set_comm)(void *state, const rg_comm *comm);
    /* Runs one round after `used` episodes: writes round_cost(o) episodes into out, in order.
     * side (may be NULL) is work to run during the round, at most once; the trainer runs it after
     * the round when the agent did not. Returns 0 or a negative code. */
    int (*round)(void *state, int64_t used, rg_episode *out, const rg_side *side);
    /* The pool of several threads its rounds run on, which the trainer's evaluations borrow
     * between rounds (its threads are awake then), or NULL (none yet, or one thread). May be NULL. */
    rg_pool *(*pool)(void *state);
    /* Writes / reads the state a resumed run needs beyond the policy, in the checkpoint's
     * trainer object. May be NULL (no such state). */
    int (*save)(const void *state, cJSON *trainer);
    int (*load)(void *state, const cJSON *trainer, const rg_jctx *ctx);
    void (*destroy)(void *state);
} rg_agent_ops;

/* The registered agents, indexed by rg_train_conf.agent. */
extern const rg_agent_ops *const rg_agents[];
extern const int rg_n_agents;

/* The agent of id, or NULL when unknown. */
const rg_agent_ops *rg_agent_of(int id);

/* The linear (ARS) and tabular agents (agents/ars.c, agents/tabular.c). */
extern const rg_agent_ops rg_agent_linear;
extern const rg_agent_ops rg_agent_tabular;

#endif
