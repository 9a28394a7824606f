/* Internal: training options as data. One declarative list per agent (and one shared by every
 * agent) gives each option's name, type, range, default and help; the same list feeds the
 * defaults, the validation of fresh settings, --set, --help, the checkpoint writer and its reader. */
#ifndef RG_TRAIN_OPTIONS_H
#define RG_TRAIN_OPTIONS_H

#include <stddef.h>
#include <stdint.h>

#include <cjson/cJSON.h>

#include "jsonutil.h"
#include "policy_internal.h"
#include "rocketgym/agents.h"

/* Tabular learning rules. */
enum { RG_TD_Q = 0, RG_TD_SARSA = 1, RG_TD_MC = 2 };

/* Every training setting: the shared ones of the public rg_train_opts and each agent's
 * hyperparameters, which the option lists below name. */
typedef struct rg_train_conf {
    // the shared settings, as rg_train_opts documents them
    int agent;
    int64_t episodes;
    uint64_t seed;
    int threads;
    int64_t eval_every;
    int eval_episodes;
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
} rg_train_conf;

/* Fills o with the defaults of agent for model m. */
void rg_train_conf_defaults(rg_train_conf *o, int agent, const rg_model *m);

/* Sets hyperparameter key of o's agent from text (train --set KEY=VALUE): the whole text must be
 * the value, within the option's range. Returns 0, or RG_EINVAL with "--set: KEY: what is wrong". */
int rg_train_conf_set(rg_train_conf *o, const char *key, const char *text, char *err, size_t errlen);

/* Returns the episodes a budget must have at least for o (one iteration or round, and the final
 * evaluation with its baselines). */
int64_t rg_train_conf_min_episodes(const rg_train_conf *o);

/* rg_train_create from the full settings. */
int rg_train_create_conf(const rg_model *m, const rg_train_conf *o, rg_trainer **out, char *err, size_t errlen);

/* Returns the trainer's full settings. */
const rg_train_conf *rg_train_conf_of(const rg_trainer *t);

typedef enum rg_opt_type {
    RG_OPT_INT,    // int
    RG_OPT_I64,    // int64_t
    RG_OPT_REAL,   // double
    RG_OPT_CHOICE, // int, the index of one of `choices` (written and read by name)
    RG_OPT_INTS,   // int[dims], one value per discretized element (--set gives every element the value)
    RG_OPT_REALS,  // double[dims]
} rg_opt_type;

/* Option flags. */
#define RG_OPT_SET 1u   // settable with train --set KEY=VALUE
#define RG_OPT_SAVED 2u // recorded in the checkpoint (results depend on it)

typedef struct rg_option {
    const char *name; // key of --set, of trainer.opts in a checkpoint, and of messages
    rg_opt_type type;
    size_t off;                 // offset of the field in rg_train_conf
    double lo, hi;              // inclusive range of each value
    int open_lo;                // 1: lo itself is excluded (the value must be > lo)
    const char *hi_name;        // not NULL: the value must also be at most this INT option's value
    double def;                 // default (arrays: of every element)
    const char *const *choices; // RG_OPT_CHOICE: the names, NULL-terminated
    unsigned flags;             // RG_OPT_SET, RG_OPT_SAVED
    const char *help;
} rg_option;

/* The options every agent shares (episodes, eval_every, eval_episodes, threads, dims). */
extern const rg_option rg_common_options[];
extern const size_t rg_n_common_options;

/* Sets every option of list[0..n) to its default (arrays: every element). */
void rg_options_defaults(const rg_option *list, size_t n, rg_train_conf *o);

/* Checks every option of list against its type and range (and hi_name); messages name
 * "prefix.name" (or "prefix.name[k]"). Returns 0 or RG_EINVAL. */
int rg_options_check(const rg_option *list, size_t n, const rg_train_conf *o, const rg_jctx *ctx, const char *prefix);

/* Finds name in list; NULL when absent. */
const rg_option *rg_option_find(const rg_option *list, size_t n, const char *name);

/* Parses text (strictly: the whole text, no blanks, integers without a fraction) into option opt
 * of o, after checking it against the static range. Returns 0 or RG_EINVAL. */
int rg_option_parse(const rg_option *opt, rg_train_conf *o, const char *text, const rg_jctx *ctx, const char *prefix);

/* Adds the RG_OPT_SAVED options of list to obj. Returns 0 or RG_ENOMEM. */
int rg_options_save(const rg_option *list, size_t n, const rg_train_conf *o, cJSON *obj);

/* Reads the RG_OPT_SAVED options of list from obj (each required), checking type and static
 * range before storing. Returns 0 or RG_ECONFIG with a message. */
int rg_options_load(const rg_option *list, size_t n, rg_train_conf *o, const cJSON *obj, const rg_jctx *ctx,
                    const char *prefix);

/* Appends "  KEY  help (range, default)" lines of the RG_OPT_SET options of list to buf at *at,
 * snprintf-style (*at grows by the length needed even when buf is full). */
void rg_options_help(const rg_option *list, size_t n, char *buf, size_t len, size_t *at);

#endif
