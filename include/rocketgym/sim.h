/* Deterministic flights of one rocket under a firing schedule (the simulate tool's engine). */
#ifndef RG_SIM_H
#define RG_SIM_H

#include <stddef.h>
#include <stdint.h>

#include "rocketgym/export.h"
#include "rocketgym/model.h"
#include "rocketgym/schedule.h"

#ifdef __cplusplus
extern "C" {
#endif

/* How to integrate. */
typedef struct rg_sim_opts {
    double dt;       // s, step (rows are one step apart)
    double duration; // s
    int integrator;  // RG_EULER or RG_RK4
    int substeps;    // integrator steps per step, >= 1
    int ground;      // 1: the launch pad holds the rocket until lift-off
} rg_sim_opts;

/* Fills opts from the model's sim section, with duration = task->duration. */
RG_API void rg_sim_opts_from_model(const rg_model *m, const rg_task *task, rg_sim_opts *opts);

/* Called once per row: time, state, its derivative under the engines firing during the next
 * step, and their mask. A non-zero return stops the flight and is returned by rg_simulate. */
typedef int (*rg_row_fn)(void *user, double t, const double s[RG_NSTATE], const double ds[RG_NSTATE], uint32_t mask);

typedef struct rg_sim_result {
    int64_t steps;       // steps integrated
    double max_altitude; // m, largest X over the rows
    double final_state[RG_NSTATE];
    int failure;     // RG_FAILURE_NONE, _CRASH, _NONFINITE or _GIMBAL
    double end_time; // s, when the flight ended (at a failure, or after its duration)
} rg_sim_result;

/* Flies p from p->initial under schedule (always-on engines are added). row may be NULL.
 * Returns 0, RG_EINVAL for bad options, or row's non-zero return. */
RG_API int rg_simulate(const rg_params *p, const rg_sim_opts *opts, const rg_schedule *schedule, rg_row_fn row,
                       void *user, rg_sim_result *out);

/* Flies the n rockets p[0..n) (n >= 0) with options opts and no schedule (each fires its
 * always-on engines throughout), side by side in the vectorized kernel of rg_vec: out[i] is bit
 * for bit what rg_simulate(&p[i], opts, NULL, NULL, NULL, &out[i]) writes, several times faster
 * per flight. p and out may be NULL when n is 0. Not thread-safe on the same out; any number of
 * calls may run at once. Returns 0, RG_EINVAL (bad options, as rg_simulate, or n < 0) or
 * RG_ENOMEM. */
RG_API int rg_simulate_batch(const rg_params *p, int64_t n, const rg_sim_opts *opts, rg_sim_result *out);

#ifdef __cplusplus
}
#endif
#endif
