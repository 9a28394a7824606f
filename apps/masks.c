/* Engine masks as the tools read and write them. */
#include <stdio.h>
#include <string.h>

#include "masks.h"
#include "rocketgym/error.h"

int rg_engine_list_mask(const rg_model *m, const char *list, uint32_t *mask, char *err, size_t errlen)
{
    *mask = 0;
    const char *p = list;
    while (p && *p) {
        const char *end = strchr(p, ',');
        size_t len = end ? (size_t)(end - p) : strlen(p);
        char name[RG_MAX_NAME + 2];
        int e = -1;
        if (len > 0 && len <= RG_MAX_NAME) {
            memcpy(name, p, len);
            name[len] = '\0';
            e = rg_model_engine_index(m, name);
        }
        if (e < 0) {
            if (err && errlen)
                snprintf(err, errlen, "%s: no engine named '%.*s'", rg_model_label(m), (int)(len > 64 ? 64 : len), p);
            return RG_EINVAL;
        }
        *mask |= 1u << e;
        p = end ? end + 1 : NULL;
    }
    return RG_OK;
}

void rg_mask_names(const rg_model *m, uint32_t mask, char *buf, size_t len)
{
    size_t used = 0;
    buf[0] = '\0';
    for (int i = 0; i < rg_model_engine_count(m); i++) {
        if (!((mask >> i) & 1u))
            continue;
        int w = snprintf(buf + used, len - used, "%s%s", used ? "+" : "", rg_model_engine_name(m, i));
        if (w < 0 || (size_t)w >= len - used)
            break;
        used += (size_t)w;
    }
    if (!used)
        snprintf(buf, len, "none");
}
