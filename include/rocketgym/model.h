/* The model: a parsed, validated config. Immutable once built; one model may serve many
 * environments and threads at once, and must outlive every object made from it. */
#ifndef RG_MODEL_H
#define RG_MODEL_H

#include <stddef.h>
#include <stdint.h>

#include "rocketgym/export.h"
#include "rocketgym/physics.h"
#include "rocketgym/rng.h"

/* Size of an error buffer that holds any message the library writes: room for two paths of
 * 4096 bytes (a file and the file embedded in it) and the reason, never cut before the reason
 * (longer paths are shown as their head and tail around "..."). */
#define RG_ERRLEN 16384
/* Largest config file accepted, in bytes. */
#define RG_MAX_CONFIG_BYTES (1u << 20)
/* Longest engine name, in bytes, without the terminating NUL. */
#define RG_MAX_NAME 31

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rg_model rg_model;

/* The task of one flight, with every distribution resolved to a number: what an episode asks of
 * the rocket, apart from its physics (rg_params). A sized struct, as rg_params is. */
typedef struct rg_task {
    double duration;   // s, flight length (config sim.duration; the environment's horizon)
    double tilt_limit; // rad, tilt beyond which the environment fails an episode (task.tilt_limit)
} rg_task;

/* Failure handling of the environment (config "task.failure"). */
enum { RG_ON_FAILURE_FORFEIT = 0, RG_ON_FAILURE_PENALTY = 1 };

/* Loads a config: a file path, or "builtin:NAME" for an embedded one. On success *out is a new
 * model the caller frees with rg_model_free. On failure returns a negative code and writes a
 * one-line message "FILE: path.to.key: what is wrong" into err (err may be NULL). */
RG_API int rg_model_load(const char *spec, rg_model **out, char *err, size_t errlen);

/* Like rg_model_load, from JSON text of len bytes; name labels messages (may be NULL). */
RG_API int rg_model_parse(const char *json, size_t len, const char *name, rg_model **out, char *err, size_t errlen);

/* Returns the embedded config text named name ("paper", "takeoff", "takeoff-hard",
 * "takeoff-air", "takeoff-hardware", "takeoff-continuous", "sensitivity"), or NULL; static, never
 * freed. */
RG_API const char *rg_builtin_config(const char *name);

/* Returns the name of the index-th embedded config, or NULL past the end; static. */
RG_API const char *rg_builtin_name(int index);

/* A rung of the task ladder, the benchmark's tasks from easiest to hardest. Read it through
 * rg_ladder_rung's pointer only: fields are added at the end. */
typedef struct rg_rung {
    const char *name;    // "takeoff", also the name of its embedded config
    const char *config;  // "builtin:takeoff", the spec rg_model_load takes
    const char *gym_id;  // "RocketTakeoff-v0", the Gymnasium id the Python package registers
    const char *summary; // one line: what the task asks
    // The rung's continuous form, the same rocket and task with a box action space (a duty cycle per
    // thruster, and the throttle's command where the rung has one), or both NULL when it has none:
    const char *continuous;    // "builtin:takeoff-continuous", the spec rg_model_load takes
    const char *continuous_id; // "RocketTakeoffContinuous-v0", its Gymnasium id
} rg_rung;

/* Returns the index-th rung of the ladder, easiest first, or NULL past the end; static. */
RG_API const rg_rung *rg_ladder_rung(int index);

/* Frees a model; NULL is allowed. */
RG_API void rg_model_free(rg_model *m);

/* Returns the config's label (file path or "builtin:NAME"); owned by the model. */
RG_API const char *rg_model_label(const rg_model *m);

/* Returns the config's JSON text exactly as loaded; owned by the model. */
RG_API const char *rg_model_source(const rg_model *m);

/* Returns the most steps an episode of m can last: its longest horizon, lround(duration / dt)
 * for the largest duration the config can sample (at least 1). */
RG_API int32_t rg_model_max_steps(const rg_model *m);

/* Returns the number of engines. */
RG_API int rg_model_engine_count(const rg_model *m);

/* Returns engine i's name, or NULL when i is out of range; owned by the model. */
RG_API const char *rg_model_engine_name(const rg_model *m, int i);

/* Returns 1 when engine i is always on, 0 when it is controllable, -1 when i is out of range. */
RG_API int rg_model_engine_always_on(const rg_model *m, int i);

/* Returns the index of the engine called name, or -1. */
RG_API int rg_model_engine_index(const rg_model *m, const char *name);

/* Returns the bitmask of always-on engines. */
RG_API uint32_t rg_model_always_on_mask(const rg_model *m);

/* Returns the integration step dt (s). */
RG_API double rg_model_dt(const rg_model *m);

/* Returns the number of integrator substeps per step (>= 1). */
RG_API int rg_model_substeps(const rg_model *m);

/* Returns RG_EULER or RG_RK4. */
RG_API int rg_model_integrator(const rg_model *m);

/* The arithmetic of the environments' integration (config sim.precision). */
enum {
    RG_PRECISION_DOUBLE = 0, // "double" (the default): every result as documented, the paper's figures
    RG_PRECISION_SINGLE = 1  // "single": each step integrated in float, twice the lanes per vector
};

/* Returns RG_PRECISION_DOUBLE or RG_PRECISION_SINGLE: how rg_env and rg_vec integrate (rg_simulate
 * and the analyses always integrate in double). */
RG_API int rg_model_precision(const rg_model *m);

/* Returns a static name for a precision, as sim.precision spells it ("double", "single";
 * "unknown" for any other value). */
RG_API const char *rg_precision_name(int precision);

/* Returns 1 when the launch pad is on. */
RG_API int rg_model_ground(const rg_model *m);

/* Returns 1 when engine i has a finite cold-gas budget, else 0. */
RG_API int rg_model_engine_has_budget(const rg_model *m, int i);

/* Returns RG_ON_FAILURE_FORFEIT or RG_ON_FAILURE_PENALTY, and writes the penalty and the per-firing cost. */
RG_API int rg_model_failure(const rg_model *m, double *penalty, double *thruster_cost);

/* Returns 1 when any value of the config is a distribution. */
RG_API int rg_model_is_random(const rg_model *m);

/* Writes the nominal parameters and task: each distribution's mode (triangular), mean (uniform,
 * normal) or first choice. task may be NULL (not written). Returns 0, or RG_EINVAL for a struct of
 * another size (see rg_params; nothing is written). */
RG_API int rg_model_nominal_(const rg_model *m, rg_params *out, rg_task *task, size_t params_size, size_t task_size);
#define rg_model_nominal(m, out, task) rg_model_nominal_((m), (out), (task), sizeof(rg_params), sizeof(rg_task))

/* Writes parameters and task with every distribution sampled from rng, in config order. task may
 * be NULL: its values are drawn all the same (not written), so rng advances as it would with it.
 * Returns 0, or RG_EINVAL for a struct of another size (nothing is written, nothing drawn). */
RG_API int rg_model_sample_(const rg_model *m, rg_rng *rng, rg_params *out, rg_task *task, size_t params_size,
                            size_t task_size);
#define rg_model_sample(m, rng, out, task) \
    rg_model_sample_((m), (rng), (out), (task), sizeof(rg_params), sizeof(rg_task))

#ifdef __cplusplus
}
#endif
#endif
