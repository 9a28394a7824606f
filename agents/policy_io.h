/* Internal: policy files as JSON documents. */
#ifndef RG_POLICY_IO_H
#define RG_POLICY_IO_H

#include <cjson/cJSON.h>

#include "jsonutil.h"
#include "policy_internal.h"

/* Builds the policy document (format, version, kind, spaces, embedded config, weights or table).
 * The caller may add members (hyperparameters, trainer state) and frees it with cJSON_Delete.
 * Returns NULL when out of memory. */
cJSON *rg_policy_to_json(const rg_policy *p);

/* Builds a policy from a parsed document for m (not NULL; see rg_policy_load). */
int rg_policy_from_json(const rg_jctx *ctx, const cJSON *root, const rg_model *m, rg_policy **out);

/* Builds a new model (*out, freed by the caller) from the "config" object embedded in root (a
 * policy, checkpoint or schedules document). label names it in the model's messages; NULL: "FILE:
 * config". Returns 0, or a negative code with the message in ctx. */
int rg_embedded_config(const rg_jctx *ctx, const cJSON *root, const char *label, rg_model **out);

/* Reads and parses a policy file into *root (freed by the caller). */
int rg_policy_read_json(const char *path, cJSON **root, char *err, size_t errlen);

/* Writes doc to path atomically. */
/* (Files over RG_MAX_POLICY_BYTES, which no reader would accept, are refused: RG_ELIMIT.) */
int rg_json_write_atomic(const cJSON *doc, const char *path, char *err, size_t errlen);

#endif
