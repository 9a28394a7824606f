/* Internal: the layout of a model and of its distribution-valued parameters. */
#ifndef RG_MODEL_INTERNAL_H
#define RG_MODEL_INTERNAL_H

#include <stddef.h>

#include "jsonutil.h"
#include "rocketgym/model.h"

enum { RG_PFIXED = 0, RG_PUNIFORM, RG_PTRIANGULAR, RG_PNORMAL, RG_PCHOICE };

/* Largest number of values in one {"choice": [...]}. */
#define RG_MAX_CHOICES 1024

/* A number, or a distribution to sample. */
typedef struct rg_param {
    int kind;
    double a, b, c;  // fixed: a; uniform: [a, b]; triangular: a, mode b, c; normal: mean a, std b
    int n;           // choice: count
    double *choices; // choice: values (owned by the model)
} rg_param;

/* One parameter and the double of rg_params it fills. */
typedef struct rg_slot {
    size_t offset;
    rg_param p;
} rg_slot;

struct rg_model {
    char *label;
    char *source;
    int n_engines;
    char names[RG_MAX_ENGINES][RG_MAX_NAME + 1];
    uint32_t always_on;
    uint32_t has_budget;
    double dt;
    int32_t max_steps; // the longest horizon, in steps (lround(longest duration / dt), at least 1)
    int substeps;
    int integrator;
    int ground;
    int fail_mode;
    double penalty;
    double thruster_cost;
    int random;
    char budget_names[RG_MAX_ENGINES][RG_MAX_NAME + 8]; // "budget_NAME" observation names
    int n_slots;
    rg_slot *slots;
};

/* Parses a number or a distribution at obj[key] into p. positive: every possible value must be
 * > 0. Missing: required -> error, else p = fixed def. */
int rg_param_parse(const rg_jctx *ctx, const cJSON *obj, const char *key, const char *path, int required,
                   double def, int positive, rg_param *p);

/* Parses a JSON value (number or distribution object) into p. */
int rg_param_parse_value(const rg_jctx *ctx, const cJSON *v, const char *path, int positive, rg_param *p);

/* Returns the nominal value: mode, mean or first choice. */
double rg_param_nominal(const rg_param *p);

/* Returns a sample; fixed parameters draw nothing from rng. */
double rg_param_sample(const rg_param *p, rg_rng *rng);

/* Frees what p owns. */
void rg_param_free(rg_param *p);

#endif
