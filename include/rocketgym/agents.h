/* Policies (learned, baseline, open-loop) and their evaluation on held-out episodes. */
#ifndef RG_AGENTS_H
#define RG_AGENTS_H

#include <stddef.h>
#include <stdint.h>

#include "rocketgym/comm.h"
#include "rocketgym/env.h"
#include "rocketgym/export.h"
#include "rocketgym/model.h"
#include "rocketgym/schedule.h"

/* Largest policy file accepted, in bytes. */
#define RG_MAX_POLICY_BYTES (256u << 20)
/* Policy file format version written and read. */
#define RG_POLICY_VERSION 1

#ifdef __cplusplus
extern "C" {
#endif

/* A policy maps an observation to an action. Opaque; immutable once made, so one policy may act
 * for many environments and threads at once. */
typedef struct rg_policy rg_policy;

/* Loads a policy file written by train (kinds "linear" and "tabular") to act in m (not NULL; for
 * the model the file was trained on, see rg_policy_config). The policy must fit m (observation
 * size and action count), else RG_EMISMATCH. A policy never owns its model: m must outlive it. On
 * failure writes "FILE: path.to.key: what is wrong" into err. The caller frees *out with
 * rg_policy_free. */
RG_API int rg_policy_load(const char *path, const rg_model *m, rg_policy **out, char *err, size_t errlen);

/* Builds the model of the config embedded in a policy file. The caller frees *out with
 * rg_model_free. On failure returns a negative code with the message in err. */
RG_API int rg_policy_config(const char *path, rg_model **out, char *err, size_t errlen);

/* Makes a baseline policy for m: "idle", "random", "pd", "situation1".."situation4". Frees with
 * rg_policy_free. */
RG_API int rg_policy_baseline(const rg_model *m, const char *name, rg_policy **out, char *err, size_t errlen);

/* Writes p to path atomically as a policy file (kind, spaces, embedded config, weights or table). */
RG_API int rg_policy_save(const rg_policy *p, const char *path, char *err, size_t errlen);

/* Loads the open-loop schedules of a train run's schedules.json as a policy for m: an episode
 * whose reset seed is recorded replays its own schedule, any other replays schedule
 * (seed mod count). Frees with rg_policy_free. */
RG_API int rg_policy_schedules(const char *path, const rg_model *m, rg_policy **out, char *err, size_t errlen);

/* Writes the seed and the recorded final altitude of schedule j of a schedules policy. Returns 0,
 * or RG_EINVAL past the end or for another kind of policy. */
RG_API int rg_policy_schedule_record(const rg_policy *p, int j, uint64_t *seed, double *altitude);

/* Builds the model of the config embedded in a schedules.json. The caller frees *out. */
RG_API int rg_schedules_config(const char *path, rg_model **out, char *err, size_t errlen);

/* Creates a linear policy for m (which must outlive it): action bit b fires when
 * sum_j w[b * d + j] (obs_j - mean_j) / std_j > 0, with d = rg_obs_size(m) and b < rg_action_bits(m).
 * w holds bits x d finite doubles; mean and std hold d (NULL: 0 and 1), std > 0. The arrays are
 * copied. Save it with rg_policy_save; free it with rg_policy_free. Returns RG_EINVAL with a message
 * for a non-finite value or a std <= 0, or RG_ENOMEM. */
RG_API int rg_policy_linear(const rg_model *m, const double *w, const double *mean, const double *std, rg_policy **out,
                            char *err, size_t errlen);

/* Frees a policy; NULL is allowed. */
RG_API void rg_policy_free(rg_policy *p);

/* Returns the policy's kind ("linear", "tabular", "idle", "random", "pd", "situation1", ...). */
RG_API const char *rg_policy_kind(const rg_policy *p);

/* Returns the model the policy acts in (its embedded config's, or the one given to load). */
RG_API const rg_model *rg_policy_model(const rg_policy *p);

/* Chooses the action for obs at step `step` of the episode identified by `episode_key` (the
 * episode's reset seed). Deterministic: the same arguments give the same action (the random
 * baseline hashes key and step). */
RG_API int32_t rg_policy_act(const rg_policy *p, const float *obs, uint64_t episode_key, int32_t step);

/* Evaluation statistics over a set of episodes. */
typedef struct rg_eval_stats {
    int32_t episodes;
    double mean_return;       // m
    double std_return;        // m (population standard deviation)
    double mean_max_altitude; // m
    double success_rate;      // fraction of episodes not terminated by a failure
    double mean_bound;        // m, mean of 1/2 (F/m - g) T^2: the vertical-flight reference
    double mean_ceiling;      // m, mean of the episodes' ceilings (rg_altitude_ceiling): no return exceeds it
    double bound_fraction;    // mean_return / mean_bound
} rg_eval_stats;

/* The statistics as named values, in the order of every JSON file and output that holds them
 * (summary.json, evaluate --json, Python's evaluate): RG_EVAL_STATS_COUNT of them. */
#define RG_EVAL_STATS_COUNT 8

/* Returns the name of statistic i ("episodes", "mean_return", ...), or NULL outside
 * [0, RG_EVAL_STATS_COUNT); static. */
RG_API const char *rg_eval_stats_name(int i);

/* Returns the value of statistic i of s (episodes as a double), or 0 outside the range. */
RG_API double rg_eval_stats_value(const rg_eval_stats *s, int i);

/* Returns the reset seed of evaluation episode j for seed: evaluation seeds have the top bit set,
 * training seeds never do, so the two sets never overlap. */
RG_API uint64_t rg_eval_seed(uint64_t seed, int64_t j);

/* Runs `episodes` evaluation episodes of p in m (rg_eval_seed(seed, j)) on `threads` threads and
 * writes their statistics. returns, if non-NULL, receives each episode's return. Results do not
 * depend on threads. */
RG_API int rg_evaluate(const rg_policy *p, const rg_model *m, int episodes, uint64_t seed, int threads,
                       rg_eval_stats *out, double *returns);

/* Like rg_evaluate, and also writes each episode's final info into infos[episodes] and, when
 * fired is non-NULL, the schedule of engines it fired (fired[j], freed by the caller with
 * rg_schedule_free). Any of returns, infos, fired may be NULL. */
RG_API int rg_evaluate_ex(const rg_policy *p, const rg_model *m, int episodes, uint64_t seed, int threads,
                          rg_eval_stats *out, double *returns, rg_info *infos, rg_schedule *fired);

/* Runs evaluation episodes [first, first + count) of seed (episode j resets with
 * rg_eval_seed(seed, j)) and writes each one's final info into infos[count]; fired (may be NULL)
 * receives each one's schedule, freed by the caller with rg_schedule_free. */
RG_API int rg_evaluate_range(const rg_policy *p, const rg_model *m, int64_t first, int count, uint64_t seed,
                             int threads, rg_info *infos, rg_schedule *fired);

/* Like rg_evaluate_ex, with the episodes sharded over the processes of comm (NULL or one process:
 * rg_evaluate_ex itself). Every process of comm calls it with the same arguments; each flies a
 * contiguous block of the episodes (process r episodes r * ceil(episodes / size) on), and every
 * one receives all episodes' statistics, infos (may be NULL) and, when fired is non-NULL, their
 * schedules (freed by the caller with rg_schedule_free), in episode order: the same values, bit
 * for bit, as one process. Returns 0 or a negative code: a failed evaluation on any process is
 * returned by every process (the first failing rank's code); RG_ENOMEM before the gather is
 * returned by that process alone, and the caller must bring the group down (MPI_Abort). */
RG_API int rg_evaluate_comm(const rg_policy *p, const rg_model *m, int episodes, uint64_t seed, int threads,
                            const rg_comm *comm, rg_eval_stats *out, rg_info *infos, rg_schedule *fired);

/* Computes the statistics of n episodes from their final infos, summing in index order (so
 * sharded evaluations give the same numbers as one process). */
RG_API void rg_eval_stats_of(const rg_info *infos, int n, rg_eval_stats *out);

/* Agents train can run (ids of the registry, agents/registry.c). */
enum { RG_AGENT_LINEAR = 0, RG_AGENT_TABULAR = 1 };

/* Returns the id of the agent called name ("linear", "tabular"), or -1 when there is none. */
RG_API int rg_train_agent(const char *name);

/* Returns the name of agent id, or NULL when there is none. */
RG_API const char *rg_train_agent_name(int agent);

/* Largest budget, in episodes. */
#define RG_TRAIN_MAX_EPISODES 1000000000000LL
/* Most episodes of one evaluation. The final one's schedules.json must stay under
 * RG_MAX_POLICY_BYTES, the limit evaluate --schedule reads (about 160 MB at this many episodes of
 * builtin:takeoff); train refuses to write a larger one (RG_ELIMIT). */
#define RG_TRAIN_MAX_EVAL_EPISODES 100000

/* Tabular learning rules. */
enum { RG_TD_Q = 0, RG_TD_SARSA = 1, RG_TD_MC = 2 };

/* Most observation elements the tabular agent may discretize. */
#define RG_TRAIN_MAX_DIMS 8

/* Training settings. rg_train_defaults fills every field. */
typedef struct rg_train_opts {
    int agent;          // RG_AGENT_LINEAR or RG_AGENT_TABULAR
    int64_t episodes;   // budget: every environment episode, rollouts, evaluations, baselines
    uint64_t seed;      // training seeds and evaluation seeds derive from it
    int threads;        // threads stepping environments (results do not depend on it)
    int64_t eval_every; // episodes between evaluation + checkpoint (0: only at the end)
    int eval_episodes;  // episodes of each evaluation; held-out seeds of the final one
    // linear agent: ARS V2-t (Mania, Guy and Recht 2018)
    int directions;   // N random directions per iteration (2N rollouts)
    int top;          // b best directions used in the update
    double step_size; // alpha
    double noise;     // nu, in normalized-observation units
    // tabular agent
    int method;                    // RG_TD_Q, RG_TD_SARSA or RG_TD_MC
    int envs;                      // environments learning together (one shared table)
    double alpha;                  // step size at the start
    double alpha_end;              // step size from decay_fraction of the budget on
    double epsilon;                // exploration at the start
    double epsilon_end;            // exploration from decay_fraction of the budget on
    double decay_fraction;         // fraction of the budget over which both decay linearly
    double gamma;                  // discount
    int dims;                      // observation elements discretized
    int elem[RG_TRAIN_MAX_DIMS];   // their indices in the observation
    int bins[RG_TRAIN_MAX_DIMS];   // bins per element
    double low[RG_TRAIN_MAX_DIMS]; // range of each element (outside values go to the end bins)
    double high[RG_TRAIN_MAX_DIMS];
} rg_train_opts;

/* Fills opts with the defaults of agent (RG_AGENT_LINEAR or RG_AGENT_TABULAR) for model m. */
RG_API void rg_train_defaults(rg_train_opts *opts, int agent, const rg_model *m);

/* Sets hyperparameter key of opts' agent from text (train --set KEY=VALUE): the whole text must
 * be the value, within the option's range. Returns 0, or RG_EINVAL with "--set: KEY: what is
 * wrong" in err. */
RG_API int rg_train_set(rg_train_opts *opts, const char *key, const char *text, char *err, size_t errlen);

/* Writes the help of every agent's hyperparameters (one line each: key, meaning, range,
 * default) into buf, snprintf-style: returns the length the whole text needs. */
RG_API size_t rg_train_help(char *buf, size_t len);

/* Returns the episodes a budget must have at least for these settings (one iteration or round,
 * and the final evaluation with its baselines). */
RG_API int64_t rg_train_min_episodes(const rg_train_opts *opts);

/* What a progress callback sees. */
typedef struct rg_train_progress {
    int64_t episodes_done;    // episodes used so far, evaluations included
    int64_t episodes_total;   // the budget
    double recent_return;     // mean return of the last training episodes (up to 1000)
    double recent_bound;      // mean bound of the same episodes
    const char *measure_name; // the agent's progress measure (a progress.csv column): "iteration" (linear)
    double measure;           // or "epsilon" (tabular: the exploration in force)
    int final;                // 1 for the last call
} rg_train_progress;

/* Called after each iteration (linear) or round (tabular); a non-zero return stops training. */
typedef int (*rg_train_progress_fn)(void *user, const rg_train_progress *p);

typedef struct rg_trainer rg_trainer;

/* Creates a trainer for m (which must outlive it). Frees with rg_trainer_free. */
RG_API int rg_trainer_create(const rg_model *m, const rg_train_opts *opts, rg_trainer **out, char *err, size_t errlen);

/* Recreates the trainer of run directory dir from its last checkpoint (dir/policy.json and
 * dir/progress.csv): settings, model (embedded config), state. The checkpoint is untrusted input:
 * every value is checked like fresh settings ("FILE: trainer.opts.KEY: what is wrong" and
 * RG_ECONFIG/RG_EINVAL/RG_EPARSE). On a read-only file system it reads without the lock and refuses
 * a run that is not complete (RG_EINVAL, "DIR: is on a read-only file system, ..."). Elsewhere
 * it takes the directory's lock (when dir has its .lock file)
 * before reading, and only reads: rg_trainer_run cuts progress.csv back to the checkpoint's size. threads (results do
 * not depend on it, so it is not saved) is the number of threads to run on; <= 0 means 1. Frees with rg_trainer_free.
 */
RG_API int rg_trainer_resume(const char *dir, int threads, rg_trainer **out, char *err, size_t errlen);

/* rg_trainer_resume on every process of comm (NULL or one process: rg_trainer_resume itself),
 * which all call it with the same dir: process 0 takes the directory's lock and reads it first,
 * the others read it without the lock, and none returns before all have read it. A failure on
 * any process is returned by every process (the others' err names the process). Then give the
 * trainer the group with rg_trainer_set_comm, as for a fresh run. */
RG_API int rg_trainer_resume_comm(const char *dir, int threads, const rg_comm *comm, rg_trainer **out, char *err,
                                  size_t errlen);

/* Trains until the budget is spent, writing a checkpoint into dir every eval_every episodes and
 * the final outputs at the end: policy.json, schedules.json, summary.json, each atomically, and
 * progress.csv, appended as rows come (a checkpoint records how many of its bytes are valid;
 * a progress.csv removed or replaced under the run stops it there, RG_EIO). A complete trainer
 * (rg_trainer_done) returns 0 at once, touching nothing. A fresh run that fails before its first
 * checkpoint removes the progress.csv and lock file it made.
 * Holds dir's lock (the file .lock) from the start until rg_trainer_free: a directory another
 * trainer holds gives RG_EINVAL ("DIR is in use by process N"); so does, for a fresh trainer, a
 * directory holding another run (see rg_trainer_set_overwrite). A resumed trainer runs in the
 * directory it was resumed from. progress may be NULL. Returns 0, a negative code with a message
 * in err, or the callback's non-zero return. After a callback's stop a new call carries on; after
 * a negative code the trainer is half-way through a round: free it (its directory resumes from
 * the last checkpoint, rg_trainer_resume). */
RG_API int rg_trainer_run(rg_trainer *t, const char *dir, rg_train_progress_fn progress, void *user, char *err,
                          size_t errlen);

/* Spreads the run over the processes of comm (which must outlive the trainer): the periodic and
 * final evaluations' episodes (rg_evaluate_comm), and the rounds of an agent that shards them
 * (the linear agent's rollouts; the tabular agent flies its rounds whole on every process).
 * Every process then holds the same policy, and only rank 0 writes files. Call before
 * rg_trainer_run. Results are identical whatever comm->size is. Returns 0 or RG_EINVAL. */
RG_API int rg_trainer_set_comm(rg_trainer *t, const rg_comm *comm);

/* A fresh run (rg_trainer_create) refuses a directory that already holds a run's checkpoint
 * unless overwrite is set; then it replaces that run. Returns 0 or RG_EINVAL. */
RG_API int rg_trainer_set_overwrite(rg_trainer *t, int overwrite);

/* Returns the trainer's settings. */
RG_API const rg_train_opts *rg_trainer_opts(const rg_trainer *t);

/* Returns the trainer's model. */
RG_API const rg_model *rg_trainer_model(const rg_trainer *t);

/* Returns 1 when the run is complete (the final outputs were written). */
RG_API int rg_trainer_done(const rg_trainer *t);

/* Frees a trainer; NULL is allowed. */
RG_API void rg_trainer_free(rg_trainer *t);

#ifdef __cplusplus
}
#endif
#endif
