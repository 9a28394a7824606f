/* Internal: writing and reading schedules.json. */
#ifndef RG_RECORDED_SCHEDULES_H
#define RG_RECORDED_SCHEDULES_H

#include <cjson/cJSON.h>

#include "policy_internal.h"
#include "rocketgym/env.h"

/* Builds the schedules.json document for n episodes. Returns NULL when out of memory. */
cJSON *rg_schedules_to_json(const rg_model *m, int n, const rg_schedule *s, const uint64_t *seeds,
                            const rg_info *infos);

/* Returns an upper bound on the bytes of the schedules.json of n episodes of m as
 * rg_schedules_to_json and rg_json_write_atomic write it: every episode as long as the longest
 * (rg_model_max_steps), a segment at every step firing every engine. */
double rg_schedules_max_bytes(const rg_model *m, int n);

#endif
