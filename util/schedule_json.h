/* Internal: schedules inside larger JSON documents (the agents' schedules.json). */
#ifndef RG_SCHEDULE_JSON_H
#define RG_SCHEDULE_JSON_H

#include "jsonutil.h"
#include "rocketgym/schedule.h"

/* Parses a "segments" array at path into out (freed by the caller on success). */
int rg_schedule_from_json(const rg_jctx *ctx, const cJSON *segments, const char *path, const rg_model *m,
                          rg_schedule *out);

#endif
