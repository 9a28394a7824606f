/* Internal: a batch of environments in structure-of-arrays layout, stepped by one kernel (its
 * passes, files and invariants: kernel.h). A single environment is a batch of one, so both APIs
 * compute bit-identical episodes. */
#ifndef RG_BATCH_H
#define RG_BATCH_H

#include <stdint.h>

#include "rhs.h" // the rows count coefficients (coef.h) and sines (RG_NTRIG)
#include "rocketgym/env.h"
#include "rocketgym/model.h"
#include "rocketgym/rng.h"

/* Environments per block of the structure-of-arrays layout (one AVX-512 vector of doubles). */
#define RG_LANES 8

/* Blocked arrays are [block][rows][RG_LANES]: element (row k, environment i >= 0) of arr (i unsigned:
 * its block and lane a shift and a mask). */
#define RG_AT(arr, rows, k, i) \
    ((arr)[((size_t)(i) / RG_LANES * (size_t)(rows) + (size_t)(k)) * RG_LANES + (size_t)(i) % RG_LANES])

/* A step's passes over the rows (the actions' wrenches, the integration, the scoring, the
 * observation) take this many blocks at a time, so that the rows one pass writes and the next reads stay in the
 * first-level cache: two blocks, a pair of the single-precision kernel (CHANGELOG.md has what it saved). */
#define RG_STEP_BLOCKS 2
_Static_assert(RG_STEP_BLOCKS % 2 == 0, "the single-precision kernel integrates whole pairs of blocks");

/* Work per thread below which another thread costs more than it saves (rg_vec lets a step use
 * one thread per RG_VEC_GRAIN of it), in environment-stages: one right-hand side of one
 * environment, about 12 ns on one core, while waking a worker and handing it a slice costs a few
 * microseconds. 1024 is 256 environments of an rk4 step per thread. */
#define RG_VEC_GRAIN 1024

/* rg_vec cuts each thread's share of a step into this many parts (whole blocks), so that a
 * thread that finishes early takes over the end of another's share (util/pool.h), at a cost of
 * one claim per part (about 0.6% more instructions than one part at 1024 environments). */
#define RG_VEC_SPLIT 8

/* A reset costs about as much as this many stages (the draw, the tables, the bounds). */
#define RG_VEC_RESET_STAGES 8

/* Up to this many controllable engines, each environment tabulates its wrench per action. */
#define RG_WTAB_BITS 5

/* Most steps of sensor latency (sensors.h). */
#define RG_MAX_LATENCY 4

/* Most steps of a thruster valve's delay (action.valve_delay, valve.h): the commands a lane keeps. */
#define RG_MAX_VALVE_STEPS 4

/* The observation elements the sensors report (sensors.h): the state, up_y, up_z, p, q, r; the
 * rows of their latency ring. */
#define RG_SENSED_N 17
#define RG_RING (RG_SENSED_N * RG_MAX_LATENCY)

/* Longest observation: 18 fixed elements and one budget per engine. */
#define RG_MAX_OBS (18 + RG_MAX_ENGINES)

/* Per-step derived values the kernel computes beside the state. */
enum { AUX_COS_TILT = 0, AUX_UP_Y, AUX_UP_Z, AUX_P, AUX_Q, AUX_R, AUX_N };

/* Observation elements the kernel converts, in observation order: the state, the time left, then
 * aux from AUX_UP_Y on (the budgets follow, per lane). */
#define RG_OBF_ROWS (RG_NSTATE + AUX_N)

/* Episode state of one environment (everything the vectorized loop does not touch). */
typedef struct rg_lane {
    rg_rng rng;
    rg_params p;                        // this episode's parameters
    rg_task task;                       // and its task
    double fm[RG_MAX_ENGINES][6];       // per engine: body force (N) and moment r x F (N m)
    double wtab[1 << RG_WTAB_BITS][6];  // per action: the total wrench (when bits <= RG_WTAB_BITS)
    double budget_left[RG_MAX_ENGINES]; // s of firing left
    double final_state[RG_NSTATE];      // the state an ended episode ended in
    double final_aux[AUX_N];            // its derived values
    float final_obs[RG_MAX_OBS];        // and its observation
    double cos_tilt_limit;              // cos(task.tilt_limit)
    double x_prev;                      // m, X before the step
    double max_alt;                     // m
    double ret;                         // episode return so far
    double bound;                       // m
    double ceiling;                     // m, rg_altitude_ceiling over the horizon
    double horizon;                     // s, horizon_steps * dt
    // propellant (propellant.h; unused when the model has none)
    double mdot[RG_MAX_ENGINES];      // kg/s each engine burns while it fires
    double prop_left[RG_MAX_ENGINES]; // kg left in each tank
    double mass_now;                  // kg, the mass after the last step
    float duty[RG_MAX_ENGINES];       // the share of the last step each engine fired (box, throttled or valved)
    double throttle;                  // the main engine's throttle after the last step (action.throttle)
    // per action bit, its commands of 1 .. RG_MAX_VALVE_STEPS steps ago, newest first (valve.h)
    float valve[RG_MAX_ENGINES][RG_MAX_VALVE_STEPS];
    double com[3];    // m, this episode's centre-of-mass offset (misalignment draws it;
                      // without, it stays the allocation's 0)
    double gimbal[2]; // rad, the gimbal's pitch and yaw after the last step (action.gimbal)
    double gforce[3]; // N, the gimballed engine's force at zero angles this episode
    double garm[3];   // m, its position from the centre of mass
    int32_t horizon_steps;
    int32_t steps;
    int32_t failure; // RG_FAILURE_*
    int32_t episodes;
    uint32_t fired;
    uint8_t ended; // 0 running, 1 terminated, 2 truncated
} rg_lane;

/* The blocked rows of doubles of a batch, [stride / RG_LANES][rows][RG_LANES] each, in layout
 * order, one line each: X(name, rows, snap). The rows marked snap are the truth of a lane beside
 * its record (rg_lane), in its snapshot in this order; the others are derived from them or copies
 * of its record's fields for the vector loop (rg_batch_rows_of_lane writes them, the loop updates
 * them, the lane takes them back unless held or reset). The batch's fields, their allocation and
 * the snapshots come from this table. */
#define RG_BATCH_ROWS(X)                                                            \
    X(s, RG_NSTATE, 1)   /* the state */                                            \
    X(co, CO_N, 1)       /* the coefficients (RG_COEFS) */                          \
    X(fm, 6, 1)          /* this step's body force and moment */                    \
    X(lifted, 1, 1)      /* 1 once off the pad */                                   \
    X(crash, 1, 1)       /* 1 when the step ended back on the pad */                \
    X(aux, AUX_N, 1)     /* the derived values (AUX_*) */                           \
    X(trig, RG_NTRIG, 0) /* sin and cos of psi, theta, phi of s (rg_trig order) */  \
    X(lim, 1, 0)         /* the lane's cos_tilt_limit */                            \
    X(xprev, 1, 0)       /* X before the step */                                    \
    X(fail, 1, 0)        /* the step's RG_FAILURE_* */                              \
    X(steps, 1, 0)       /* the record's steps */                                   \
    X(hsteps, 1, 0)      /* its horizon_steps */                                    \
    X(ret, 1, 0)         /* its ret */                                              \
    X(max_alt, 1, 0)     /* its max_alt */                                          \
    X(nfired, 1, 0)      /* thrusters this step fires (0 when they cost nothing) */ \
    X(ended, 1, 0)       /* 0 running, 1 terminated, 2 truncated after the step */  \
    X(reward, 1, 0)      /* the step's reward */                                    \
    X(noise, 4, 1)       /* sensors.h: the noise stream's words, as bits */         \
    X(bias, 3, 1)        /* the gyro biases on p, q, r (rad/s) */                   \
    X(ring, RG_RING, 1)  /* the last reported sensed elements, newest first */      \
    X(air, AIR_N, 1)     /* the air (AIR_*), with rg_batch.air_on only */           \
    X(gust, TURB_N, 1)   /* the turbulence and gust (TURB_*), with rg_batch.turb */

#define RG_ROW_FIELD(name, rows, snap) double *name;

struct rg_tanks;
struct rg_sensors;
struct rg_turb;

typedef struct rg_batch {
    const rg_model *m;
    int n;      // environments
    int stride; // n rounded up to a multiple of RG_LANES
    int obs_size;
    const struct rg_action_ops *act;     // the actions pass of the model's kind of space (actions.h)
    const struct rg_action_config *acfg; // the model's action section (action_config.h)
    int bits;                            // controllable engines (a discrete action's bits)
    int dims;                            // a box action's floats: bits, the throttle's, the gimbal's
    int engine_of_bit[RG_MAX_ENGINES];
    int n_budget;                   // controllable engines with a budget (they add observation elements)
    int budget_bit[RG_MAX_ENGINES]; // action bit of the b-th budgeted engine
    // When bits <= RG_WTAB_BITS, per action: the engines it fires, always-on included, and the
    // engine whose wrench added to that of the action without its top bit gives the action's
    // (-1: the action's wrench is summed engine by engine). The same for every lane (rg_batch_plan_wrench).
    uint32_t mtab[1 << RG_WTAB_BITS];
    int32_t wadd[1 << RG_WTAB_BITS];
    double dt;
    double h; // dt / substeps
    int substeps;
    int integrator;
    int precision; // RG_PRECISION_* (flights: double)
    int ground;
    int air_on; // 1: the flights have an atmosphere (the air rows are written and read)
    int fail_mode;
    double penalty;
    double thruster_cost;
    const struct rg_tanks *tanks;     // propellant.h: the model's tanks, NULL when it has none
    const struct rg_sensors *sensors; // sensors.h: the model's sensors, NULL when it has none
    const struct rg_turb *turb;       // turbulence.h: the model's turbulence and gusts, NULL when it has none

    int32_t max_steps;          // truncate episodes after this many steps (INT32_MAX: at the horizon only)
    RG_BATCH_ROWS(RG_ROW_FIELD) // the rows of doubles (RG_BATCH_ROWS)
    double *rows;               // the allocation that holds them
    uint8_t *large;             // per block: an angle was beyond the small-angle path after the last step
    uint8_t *done;              // [stride]: the lane's ended, mirrored (rg_batch_rows_of_lane, finish_lane) so the lane
                                // loops find the lanes that need them without touching the others
    uint32_t *fired;            // [stride]: the engines the lane's last step fired (the lane's fired while it steps)
    double *obd;                // rows RG_OBF_ROWS: the step's observation elements that come from s and aux,
                                // as doubles that convert to floats without overflow (the AVX-512 variant)
    float *obf;                 // or as those floats (the other variants): the same memory as obd
    rg_lane *lanes;             // [n]
} rg_batch;

/* The rows of one block (rg_block_of): each row of the table, and the observation elements (obd,
 * obf), apart (restrict: a pass that takes them by value vectorizes without alias checks). */
#define RG_ROW_FIELD_R(name, rows, snap) double *restrict name;
typedef struct rg_block {
    RG_BATCH_ROWS(RG_ROW_FIELD_R)
    double *restrict obd;
    float *restrict obf;
} rg_block;

static inline rg_block rg_block_of(const rg_batch *b, int k)
{
    rg_block r;
    const size_t o = (size_t)k * RG_LANES;
#define RG_ROW_AT(name, rows, snap) r.name = b->name + o * (size_t)(rows);
    RG_BATCH_ROWS(RG_ROW_AT)
#undef RG_ROW_AT
    r.obd = b->obd + o * RG_OBF_ROWS;
    r.obf = b->obf + o * RG_OBF_ROWS;
    return r;
}

/* Allocates a batch of n environments of m. Returns 0, RG_ENOMEM or RG_EINVAL. */
int rg_batch_init(rg_batch *b, const rg_model *m, int n);

/* Allocates a batch of n flights for rg_batch_load and rg_batch_substep only (no model, no
 * episodes): steps of dt / substeps seconds with integrator (RG_EULER or RG_RK4), on the launch
 * pad when ground. Returns 0, RG_ENOMEM or RG_EINVAL. */
int rg_batch_init_flights(rg_batch *b, int n, double dt, int substeps, int integrator, int ground);

/* Loads flight i of p: its coefficients, the wrench of its always-on engines (rg_wrench), its
 * initial state with the trig rows, off the pad unless ground holds it, no crash. */
void rg_batch_load(rg_batch *b, int i, const rg_params *p);

/* Advances environments [lo, hi) (lo a multiple of RG_LANES) by one integrator step of b->h
 * seconds under their fm rows, with the pad: the s, trig, lifted and crash rows change exactly as
 * in one substep of rg_batch_step, and nothing else (no scoring, no lanes). */
void rg_batch_substep(rg_batch *b, int lo, int hi);

/* Frees what the batch owns. */
void rg_batch_free(rg_batch *b);

/* Seeds environment i's PRNG with seed and starts its first episode; writes its observation. */
void rg_batch_reset(rg_batch *b, int i, uint64_t seed, float *obs);

/* Starts environment i's next episode from its PRNG stream; writes its observation. */
void rg_batch_reset_next(rg_batch *b, int i, float *obs);

/* What rg_batch_step does with ended episodes. */
enum {
    RG_BATCH_SINGLE = 0,    // the caller never steps an ended environment
    RG_BATCH_AUTORESET = 1, // an ended environment is reset at its next step
    RG_BATCH_HOLD = 2       // an ended environment is held unchanged
};

/* Steps environments [lo, hi), lo a multiple of RG_LANES (a step's passes write whole blocks).
 * actions (of the model's kind of space, b->act) are indexed by environment; the outputs too (obs
 * by environment x obs_size). Actions must have been validated (rg_batch_check_actions). */
void rg_batch_step(rg_batch *b, int lo, int hi, const void *actions, float *obs, float *rewards, uint8_t *terminated,
                   uint8_t *truncated, int mode);

/* Writes environment i's state (RG_NSTATE doubles). */
void rg_batch_state(const rg_batch *b, int i, double *st);

/* Writes environment i's seconds of firing left per engine (n_engines doubles). */
void rg_batch_budget_left(const rg_batch *b, int i, double *left);

/* Writes environment i's mass after its last step (kg) and, unless propellant is NULL, the
 * propellant left in its tanks (kg; without tanks, its constant mass and 0): propellant.c. */
void rg_batch_mass(const rg_batch *b, int i, double *mass, double *propellant);

/* Writes environment i's share of its last step each engine fired (n_engines floats). */
void rg_batch_intensity(const rg_batch *b, int i, float *intensity);

/* Writes environment i's gimbal angles after its last step (rad, pitch and yaw; 0 and 0 without a
 * gimbal). */
void rg_batch_gimbal(const rg_batch *b, int i, double angles[2]);

/* Writes environment i's info. */
void rg_batch_info(const rg_batch *b, int i, rg_info *info);

/* Returns the size of one environment's snapshot (rg_batch_snapshot). */
size_t rg_batch_snapshot_size(void);

/* Writes environment i's whole state (episode, PRNG, counters) into buf (rg_batch_snapshot_size bytes). */
void rg_batch_snapshot(const rg_batch *b, int i, void *buf);

/* Restores environment i from a snapshot of an environment of the same model. Returns 0,
 * RG_EMISMATCH (wrong size or another model) or RG_EPARSE (not a snapshot, or out of range). */
int rg_batch_restore(rg_batch *b, int i, const void *buf, size_t len);

/* Returns the index of the first of the n actions at actions outside the model's space, or -1. */
int rg_batch_check_actions(const rg_batch *b, const void *actions, int n);

#endif
