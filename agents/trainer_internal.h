/* Internal: the trainer's state, shared by the driver (trainer.c), checkpoints and resume. Agent
 * state is the agent's own (agent.h); the trainer knows it only as a pointer. */
#ifndef RG_TRAINER_INTERNAL_H
#define RG_TRAINER_INTERNAL_H

#include <stdint.h>

#include "agent.h"
#include "policy_internal.h"
#include "progress_log.h"
#include "rocketgym/agents.h"

/* One periodic evaluation. */
typedef struct rg_eval_point {
    int64_t episode; // episodes used when it ended
    double mean_return;
    double bound_fraction;
} rg_eval_point;

/* Training rows the progress callback averages ("recent return"). */
#define RG_RECENT_ROWS 1000

/* Baselines shown beside the policy in summary.json. */
#define RG_N_BASELINES 7
extern const char *const rg_baseline_names[RG_N_BASELINES];

struct rg_trainer {
    rg_model *owned; // model built from a checkpoint's config (resume), else NULL
    const rg_model *m;
    rg_train_conf o;
    const rg_agent_ops *agent;
    void *state;       // the agent's
    rg_policy *pol;    // the policy the agent learns into
    rg_rng rng;        // the agent draws from it; saved in checkpoints
    int64_t used;      // episodes used
    int64_t steps;     // environment steps of those episodes
    int64_t rounds;    // rounds (iterations) done
    int64_t next_eval; // episodes at which the next evaluation + checkpoint is due (INT64_MAX: none)
    int done;
    rg_episode *round_out; // two rounds' episodes: round r writes half r % 2
    // The last round's progress rows, not written yet: the next round writes them as its side
    // work (rg_side, on a thread that would wait), and so does anything that follows them.
    const rg_episode *pend; // NULL: none
    int64_t pend_first;     // the episodes used before the first (a round's worth: round_cost)
    double pend_measure;
    int pend_rc;                                                     // the side work's result,
    char pend_err[RG_ERRLEN];                                        // and its message
    int64_t nrows;                                                   // rows of progress.csv
    double recent_ret[RG_RECENT_ROWS], recent_bound[RG_RECENT_ROWS]; // the last training rows, a ring
    int64_t nrecent;                                                 // training rows seen
    double recent_sum[2]; // sums of the ring's returns and bounds: kept up to date row by row, and
                          // summed afresh when the ring wraps or a row leaving cancels them
    rg_plog log;          // progress.csv
    rg_eval_point *evals; // periodic evaluations, for summary.json
    size_t nevals;
    int n_baselines;     // baselines that exist for this config
    const rg_comm *comm; // NULL: one process
    int lock_fd;         // the run directory's lock, or -1
    char *lock_dir;      // the directory it runs in (set by resume, or by the first run)
    int resumed;         // made by rg_train_resume (its progress.csv is open)
    int made_lock;       // this trainer created the lock file
    int overwrite;       // a fresh run may replace a run in its directory
    rg_evaluator *ev;    // the evaluations' pool and vectors, made at the first one (NULL before)
    int64_t saved;       // used at the last checkpoint written or resumed from (0: none)
};

/* Allocates a trainer with its fields at their empty values (lock_fd -1, log closed). */
rg_trainer *rg_trainer_alloc(void);

/* Validates o for m (every option's range, the agent's rules, the budget); messages name
 * "file: prefix.key" (file NULL: "settings"). Returns 0 or RG_EINVAL. */
int rg_train_validate(const rg_train_conf *o, const rg_model *m, const char *file, const char *prefix, char *err,
                      size_t errlen);

/* Creates the agent's state (t->m, t->o set; t->pol NULL or the checkpoint's policy) and the
 * round buffer. */
int rg_trainer_setup(rg_trainer *t, const rg_jctx *ctx);

/* Counts the baselines that exist for m. */
int rg_count_baselines(const rg_model *m);

/* Episodes of the final evaluation and its baselines. */
int64_t rg_trainer_final_cost(const rg_trainer *t);

/* Records a row into the recent-rows ring (training rows only). */
void rg_trainer_note_row(rg_trainer *t, const rg_prow *r);

/* progress.csv's header for the agent. */
const char *rg_trainer_header(const rg_agent_ops *agent, char *buf, size_t len);

/* Takes the lock of dir (unless already held); a trainer runs in one directory only. Returns 0
 * or a code with a message. */
int rg_trainer_lock(rg_trainer *t, const char *dir, char *err, size_t errlen);

/* Writes policy.json (with the trainer state) into dir, after syncing progress.csv. */
int rg_trainer_checkpoint(rg_trainer *t, const char *dir, char *err, size_t errlen);

#endif
