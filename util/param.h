/* Internal: numbers or distributions read from JSON (a config's values, a sensitivity study's
 * ranges), their nominal values and their samples. */
#ifndef RG_PARAM_H
#define RG_PARAM_H

#include "jsonutil.h"
#include "rocketgym/rng.h"

enum { RG_PFIXED = 0, RG_PUNIFORM, RG_PTRIANGULAR, RG_PNORMAL, RG_PCHOICE };

/* Largest number of values in one {"choice": [...]}. */
#define RG_MAX_CHOICES 1024

/* A number, or a distribution to sample. */
typedef struct rg_param {
    int kind;
    double a, b, c;  // fixed: a; uniform: [a, b]; triangular: a, mode b, c; normal: mean a, std b
    int n;           // choice: count
    double *choices; // choice: values (owned by the rg_param; rg_param_free frees them)
} rg_param;

/* Parses a number or a distribution at obj[key] into p. positive: every possible value must be
 * > 0. Missing: required -> error, else p = fixed def. */
int rg_param_parse(const rg_jctx *ctx, const cJSON *obj, const char *key, const char *path, int required, double def,
                   int positive, rg_param *p);

/* Parses a JSON value (number or distribution object) into p. */
int rg_param_parse_value(const rg_jctx *ctx, const cJSON *v, const char *path, int positive, rg_param *p);

/* Returns the nominal value: mode, mean or first choice. */
double rg_param_nominal(const rg_param *p);

/* Returns a sample; fixed parameters draw nothing from rng. */
double rg_param_sample(const rg_param *p, rg_rng *rng);

/* Frees what p owns. */
void rg_param_free(rg_param *p);

#endif
