/* Internal: the layout of a sensitivity study. */
#ifndef RG_SENS_INTERNAL_H
#define RG_SENS_INTERNAL_H

#include "param.h"
#include "rocketgym/analysis.h"
#include <stdint.h>

struct rg_sens {
    const rg_model *model;
    rg_params base;                    // nominal parameters of the model
    rg_sim_opts opts;                  // the config's integration, its duration, its pad
    int main_engine;                   // index of the main engine
    uint32_t lateral;                  // lateral engines (mask)
    double main_dir[3];                // unit direction of the main engine's force
    double lat_dir[RG_MAX_ENGINES][3]; // unit directions of the lateral engines' forces
    int k;                             // varied parameters
    int ids[RG_SENS_NPARAM];           // their ids, ascending
    int varied[RG_SENS_NPARAM];        // 1 when parameter id is varied
    rg_param dist[RG_SENS_NPARAM];     // by id; fixed at the nominal when not varied
    double nominal[RG_SENS_NPARAM];    // by id
    int bins;                          // histogram bins
    int bootstrap;                     // bootstrap replicates
};

/* Writes the rocket of parameter values v (by id): the model's nominal rocket with that mass and
 * height, the main engine at x = -h/2 pushing v[RG_SENS_FMLD] N, the lateral ones at x = h/2
 * pushing v[RG_SENS_FLAT] N, all of them firing throughout. */
void rg_sens_params(const rg_sens *s, const double v[RG_SENS_NPARAM], rg_params *q);

/* An rg_objective_batch_fn over the study's varied parameters (user: the study). */
int rg_sens_objective_batch(void *user, int64_t n, const double *x, double *y);

#endif
