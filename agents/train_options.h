/* Internal: training options as data. One declarative list per agent (and one shared by every
 * agent) gives each option's name, type, range, default and help; the same list feeds the
 * defaults, the validation of fresh settings, --set, --help, the checkpoint writer and its reader. */
#ifndef RG_TRAIN_OPTIONS_H
#define RG_TRAIN_OPTIONS_H

#include <stddef.h>

#include <cjson/cJSON.h>

#include "jsonutil.h"
#include "rocketgym/agents.h"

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
    size_t off;                 // offset of the field in rg_train_opts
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
void rg_options_defaults(const rg_option *list, size_t n, rg_train_opts *o);

/* Checks every option of list against its type and range (and hi_name); messages name
 * "prefix.name" (or "prefix.name[k]"). Returns 0 or RG_EINVAL. */
int rg_options_check(const rg_option *list, size_t n, const rg_train_opts *o, const rg_jctx *ctx, const char *prefix);

/* Finds name in list; NULL when absent. */
const rg_option *rg_option_find(const rg_option *list, size_t n, const char *name);

/* Parses text (strictly: the whole text, no blanks, integers without a fraction) into option opt
 * of o, after checking it against the static range. Returns 0 or RG_EINVAL. */
int rg_option_parse(const rg_option *opt, rg_train_opts *o, const char *text, const rg_jctx *ctx, const char *prefix);

/* Adds the RG_OPT_SAVED options of list to obj. Returns 0 or RG_ENOMEM. */
int rg_options_save(const rg_option *list, size_t n, const rg_train_opts *o, cJSON *obj);

/* Reads the RG_OPT_SAVED options of list from obj (each required), checking type and static
 * range before storing. Returns 0 or RG_ECONFIG with a message. */
int rg_options_load(const rg_option *list, size_t n, rg_train_opts *o, const cJSON *obj, const rg_jctx *ctx,
                    const char *prefix);

/* Appends "  KEY  help (range, default)" lines of the RG_OPT_SET options of list to buf at *at,
 * snprintf-style (*at grows by the length needed even when buf is full). */
void rg_options_help(const rg_option *list, size_t n, char *buf, size_t len, size_t *at);

#endif
