/* Schedule files: a JSON document whose "segments" are a firing schedule (rocketgym/schedule.h). */
#include <stdlib.h>
#include <string.h>

#include "jsonutil.h"
#include "rocketgym/error.h"
#include "rocketgym/schedule.h"
#include "schedule_json.h"

/* Largest schedule file accepted, in bytes. */
#define RG_MAX_SCHEDULE_BYTES (64u << 20)

int rg_schedule_parse(const char *json, size_t len, const char *name, const rg_model *m, rg_schedule *out, char *err,
                      size_t errlen)
{
    static const char *const keys[] = {"segments", "seed", "altitude", "dt", "config", "description", NULL};
    rg_jctx ctx = {name ? name : "<schedule>", err, errlen};
    cJSON *root;
    memset(out, 0, sizeof *out);
    int rc = rg_jparse(&ctx, json, len, &root);
    if (rc)
        return rc;
    if (!(rc = rg_jobject(&ctx, root, NULL)) && !(rc = rg_jkeys(&ctx, root, "", keys)))
        rc = rg_schedule_from_json(&ctx, cJSON_GetObjectItemCaseSensitive(root, "segments"), "segments", m, out);
    cJSON_Delete(root);
    return rc;
}

int rg_schedule_load(const char *path, const rg_model *m, rg_schedule *out, char *err, size_t errlen)
{
    char *text;
    size_t len;
    memset(out, 0, sizeof *out);
    int rc = rg_read_file(path, RG_MAX_SCHEDULE_BYTES, &text, &len, err, errlen);
    if (rc)
        return rc;
    rc = rg_schedule_parse(text, len, path, m, out, err, errlen);
    free(text);
    return rc;
}
