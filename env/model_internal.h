/* Internal: the layout of a model and of its distribution-valued parameters. */
#ifndef RG_MODEL_INTERNAL_H
#define RG_MODEL_INTERNAL_H

#include <stddef.h>

#include "param.h"
#include "rocketgym/model.h"

/* One parameter and the double it fills: of rg_params, or of rg_task when task is 1. */
typedef struct rg_slot {
    size_t offset;
    int task;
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
    int precision; // RG_PRECISION_*
    int ground;
    int fail_mode;
    double penalty;
    double thruster_cost;
    int random;
    int air;                                            // an atmosphere section (the rest of rg_params' air follows)
    int n_atm;                                          // atmospheres by gravity: 0 means atm_kind[0] for any gravity
    double atm_gravity[RG_MAX_ENGINES];                 // m/s^2
    int atm_kind[RG_MAX_ENGINES];                       // RG_ATMOSPHERE_*
    char budget_names[RG_MAX_ENGINES][RG_MAX_NAME + 8]; // "budget_NAME" observation names
    int n_slots;
    rg_slot *slots;
    // rg_model_sample's plan (plan_draws): every slot fixed in config order on zeroed structs,
    // then the slots in drawn[0..n_drawn) sampled in config order.
    rg_params fixed_p;
    rg_task fixed_task;
    int n_drawn;
    int *drawn;
};

#endif
