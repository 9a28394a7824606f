/* Internal: the sensors section of a config (docs/configs.md "sensors"): what the observation
 * reports instead of the truth: white noise per element, a gyro bias drawn per episode on the
 * body rates, a latency of whole steps. The state, the info and the rewards stay the truth. */
#ifndef RG_SENSORS_H
#define RG_SENSORS_H

#include <stdint.h>

#include "batch.h"
#include "jsonutil.h"
#include "rocketgym/model.h"

/* The observation elements the sensors report: the state (0-11), up_y, up_z (13, 14) and the
 * body rates p, q, r (15-17); time_left (12) and the budgets are never noisy nor delayed. */
#define RG_SENSED(j) ((j) != 12 && (j) < 18)

/* The sensors of a model (rg_model.sens). */
typedef struct rg_sensors {
    int on;           // 0: the section is absent (the observation is the truth)
    int latency;      // whole steps, 0..RG_MAX_LATENCY
    double gyro_bias; // rad/s, standard deviation of each body rate's bias, drawn per episode
    double sigma[18]; // per fixed observation element: the standard deviation of its noise (0: none)
} rg_sensors;

/* Parses root's optional "sensors" section into *s for model m (its observation names). */
int rg_sensors_parse(const rg_jctx *ctx, const cJSON *root, const rg_model *m, rg_sensors *s);

/* The sensors of m, or NULL when it has no sensors section. */
const rg_sensors *rg_model_sensors(const rg_model *m);

/* Lane L's episode start, o its true first observation (n elements): draws the gyro biases (p, q,
 * r in order) and the noise of o from the lane's PRNG, writes what the sensors report into o and
 * fills the latency's history with it. */
void rg_sensors_start(const rg_sensors *s, rg_lane *L, float *o, int n);

/* Lane L's step, o its true observation: the noise drawn (in element order), the bias added,
 * o into the history, and o becomes the history's observation of latency steps ago (its sensed
 * elements). */
void rg_sensors_step(const rg_sensors *s, rg_lane *L, float *o, int n);

#endif
