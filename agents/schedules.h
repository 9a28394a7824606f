/* Internal: writing and reading schedules.json. */
#ifndef RG_SCHEDULES_H
#define RG_SCHEDULES_H

#include <cjson/cJSON.h>

#include "policy_internal.h"
#include "rocketgym/env.h"

/* Builds the schedules.json document for n episodes. Returns NULL when out of memory. */
cJSON *rg_schedules_to_json(const rg_model *m, int n, const rg_schedule *s, const uint64_t *seeds,
                            const rg_info *infos);

#endif
