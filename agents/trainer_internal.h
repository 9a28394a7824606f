/* Internal: the trainer's state, shared by the driver, the two agents and checkpoints. */
#ifndef RG_TRAINER_INTERNAL_H
#define RG_TRAINER_INTERNAL_H

#include <stdint.h>

#include "policy_internal.h"
#include "pool.h"
#include "rocketgym/agents.h"
#include "rocketgym/vec.h"

/* One progress.csv row: one episode. */
typedef struct rg_row {
    int64_t episode;   // 1-based count of episodes used when this one ended
    double ret;        // return
    double max_alt;    // m
    double bound;      // m
    double extra;      // tabular: epsilon; linear: iteration
    int8_t success;    // 1 when not failed
    int8_t phase;      // 0 training rollout, 1 evaluation
} rg_row;

/* One periodic evaluation. */
typedef struct rg_eval_point {
    int64_t episode;       // episodes used when it ended
    double mean_return;
    double bound_fraction;
} rg_eval_point;

/* The rollouts one ARS thread flies, [lo, hi) of the process's, with buffers of its own. */
typedef struct rg_slice {
    int lo, hi;
    rg_vec *vec;     // single-threaded
    float *obs;      // (hi - lo) x obs_size
    int32_t *act;
    uint8_t *te, *tr;
} rg_slice;

/* Baselines shown beside the policy in summary.json. */
#define RG_N_BASELINES 7
extern const char *const rg_baseline_names[RG_N_BASELINES];

struct rg_trainer {
    rg_model *owned;    // model built from a checkpoint's config (resume), else NULL
    const rg_model *m;
    rg_train_opts o;
    rg_rng rng;
    int64_t used;       // episodes used
    int64_t steps;      // environment steps of those episodes
    int64_t iteration;  // ARS iterations or tabular rounds done
    int64_t next_eval;  // episodes at which the next evaluation + checkpoint is due
    int done;
    rg_policy *pol;
    rg_row *rows;
    size_t nrows, caprows;
    char *csv;          // progress.csv rows as text, formatted once
    size_t csv_len, csv_cap;
    rg_eval_point *evals; // periodic evaluations, for summary.json
    size_t nevals;
    int n_baselines;    // baselines that exist for this config
    // ARS
    double norm_n;      // observations seen
    double *norm_s1;    // their sums
    double *norm_s2;    // their sums of squares
    double *roll_stats; // per local rollout: return, max alt, bound, success, steps, sums, sums of squares, count
    double *gathered;   // every process's roll_stats (MPI)
    int nslices;        // ARS: threads, each flying a slice of the rollouts with its own vector
    rg_slice *slices;   // and its own buffers (no cache line is written by two threads)
    rg_pool pool;       // runs the slices (one handoff per iteration, not per step)
    int pool_ready;     // pool was initialized
    const rg_comm *comm; // NULL: one process
    double *noise;      // shared Gaussian noise table
    size_t noise_n;
    // stepping
    rg_vec *vec;
    int nenv;
    float *obs;
    int32_t *act;
    float *rew;
    uint8_t *te, *tr;
    uint64_t *seeds;
    double *we;         // ARS: per environment, bits x d effective weights and bits biases
    // tabular Monte Carlo: per environment trajectory of (row, action, reward)
    size_t *traj_s;
    int32_t *traj_a;
    float *traj_r;
    int traj_cap;
};

/* Appends text to the progress.csv buffer. Returns 0 or RG_ENOMEM. */
int rg_trainer_add_csv(rg_trainer *t, const char *text, size_t len);

/* Appends a progress row (and its text). Returns 0 or RG_ENOMEM. */
int rg_trainer_add_row(rg_trainer *t, double ret, double max_alt, double bound, double extra, int success, int phase);

/* Episodes one iteration (linear) or round (tabular) uses. */
int64_t rg_trainer_round_cost(const rg_train_opts *o);

/* Allocates the agent's stepping buffers and policy (fresh or for resume). */
int rg_ars_setup(rg_trainer *t);
int rg_tabular_setup(rg_trainer *t);

/* Runs one ARS iteration / one tabular round. Returns 0 or a negative code. */
int rg_ars_iteration(rg_trainer *t);
int rg_tabular_round(rg_trainer *t);

/* Sets the linear policy's normalizer from the accumulated statistics. */
void rg_ars_update_normalizer(rg_trainer *t);

/* Current tabular epsilon and step size. */
double rg_tabular_epsilon(const rg_trainer *t);

/* Writes policy.json (with the trainer state) and progress.csv into dir. */
int rg_trainer_checkpoint(const rg_trainer *t, const char *dir, char *err, size_t errlen);

#endif
