/* A schedule's "segments" array inside a larger JSON document (schedule files, the agents'
 * schedules.json). Internal: compiled into every library that reads one. */
#include <stdlib.h>
#include <string.h>

#include "rocketgym/error.h"
#include "rocketgym/model.h"
#include "schedule_json.h"

int rg_schedule_from_json(const rg_jctx *ctx, const cJSON *segments, const char *path, const rg_model *m,
                          rg_schedule *out)
{
    static const char *const keys[] = {"t", "engines", NULL};
    char sp[256], sub[256], el[256];
    memset(out, 0, sizeof *out);
    if (!segments)
        return rg_jfail(ctx, RG_ECONFIG, path, "missing required key");
    if (!cJSON_IsArray(segments))
        return rg_jfail(ctx, RG_ECONFIG, path, "expected an array of segments");
    int count = cJSON_GetArraySize(segments);
    if (count == 0)
        return rg_jfail(ctx, RG_ECONFIG, path, "needs at least one segment");
    if (count > RG_MAX_SEGMENTS)
        return rg_jfail(ctx, RG_ELIMIT, path, "%d segments, over the limit of %d", count, RG_MAX_SEGMENTS);
    int i = 0, rc = RG_OK;
    for (const cJSON *seg = segments->child; seg; seg = seg->next, i++) {
        double t;
        rg_jpath_index(sp, sizeof sp, path, i);
        if ((rc = rg_jobject(ctx, seg, sp)) || (rc = rg_jkeys(ctx, seg, sp, keys)) ||
            (rc = rg_jnumber(ctx, seg, "t", sp, 1, 0, &t)))
            break;
        rg_jpath(sub, sizeof sub, sp, "t");
        if (t < 0) {
            rc = rg_jfail(ctx, RG_ECONFIG, sub, "must not be negative, got %g", t);
            break;
        }
        if (out->n > 0 && !(t > out->t[out->n - 1])) {
            rc = rg_jfail(ctx, RG_ECONFIG, sub, "times must increase: %g follows %g", t, out->t[out->n - 1]);
            break;
        }
        const cJSON *eng = cJSON_GetObjectItemCaseSensitive(seg, "engines");
        rg_jpath(sub, sizeof sub, sp, "engines");
        if (!eng) {
            rc = rg_jfail(ctx, RG_ECONFIG, sub, "missing required key");
            break;
        }
        if (!cJSON_IsArray(eng)) {
            rc = rg_jfail(ctx, RG_ECONFIG, sub, "expected an array of engine names");
            break;
        }
        uint32_t mask = 0;
        int j = 0;
        for (const cJSON *e = eng->child; e; e = e->next, j++) {
            rg_jpath_index(el, sizeof el, sub, j);
            if (!cJSON_IsString(e)) {
                rc = rg_jfail(ctx, RG_ECONFIG, el, "expected an engine name");
                break;
            }
            int idx = rg_model_engine_index(m, e->valuestring);
            if (idx < 0) {
                rc = rg_jfail(ctx, RG_ECONFIG, el, "unknown engine '%.40s'", e->valuestring);
                break;
            }
            mask |= 1u << idx;
        }
        if (rc)
            break;
        if ((rc = rg_schedule_append(out, t, mask))) {
            rc = rg_jfail(ctx, rc, sp, "out of memory");
            break;
        }
    }
    if (rc)
        rg_schedule_free(out);
    return rc;
}
