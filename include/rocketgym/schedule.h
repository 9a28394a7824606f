/* Firing schedules: which engines fire from which time on. A schedule holds engine masks (what
 * fired: every engine in config order, always-on ones included, as rg_info.fired), not actions of
 * a model's space (rg_action_space): replaying one as a policy (rg_policy_schedules) turns each
 * mask into the space's action. */
#ifndef RG_SCHEDULE_H
#define RG_SCHEDULE_H

#include <stddef.h>
#include <stdint.h>

#include "rocketgym/export.h"
#include "rocketgym/model.h"

/* Most segments one schedule may have. */
#define RG_MAX_SEGMENTS 1000000

#ifdef __cplusplus
extern "C" {
#endif

/* Segment i fires mask[i] from t[i] until t[i+1] (the last one until the end). Before t[0]
 * only the always-on engines fire. */
typedef struct rg_schedule {
    int n;          // segments
    double *t;      // s, strictly increasing, >= 0 (owned)
    uint32_t *mask; // engine masks: bit e fires engine e, config order (owned)
} rg_schedule;

/* Loads {"segments": [{"t": 0.0, "engines": ["M1D", "T1"]}, ...]} from path, checking engine
 * names against m. The caller frees *out with rg_schedule_free. On error returns a negative code
 * and writes "FILE: path.to.key: what is wrong" into err. */
RG_API int rg_schedule_load(const char *path, const rg_model *m, rg_schedule *out, char *err, size_t errlen);

/* Like rg_schedule_load, from JSON text; name labels messages (may be NULL). */
RG_API int rg_schedule_parse(const char *json, size_t len, const char *name, const rg_model *m, rg_schedule *out,
                             char *err, size_t errlen);

/* Makes a one-segment schedule that fires mask from t = 0. Returns 0 or RG_ENOMEM. */
RG_API int rg_schedule_constant(rg_schedule *out, uint32_t mask);

/* Appends a segment; t must exceed the last one. Returns 0, RG_EINVAL or RG_ENOMEM. */
RG_API int rg_schedule_append(rg_schedule *s, double t, uint32_t mask);

/* Returns the engine mask in force at step k of length dt (segment boundaries are matched to steps). */
RG_API uint32_t rg_schedule_mask_at(const rg_schedule *s, int64_t k, double dt);

/* Frees what the schedule owns and zeroes it; NULL is allowed. */
RG_API void rg_schedule_free(rg_schedule *s);

#ifdef __cplusplus
}
#endif
#endif
