/* The engines of the paper's situations (Table I), found by name. */
#include <stdio.h>

#include "rocketgym/error.h"
#include "situation.h"

int rg_situation_mask(const rg_model *m, int n, uint32_t *mask, char *err, size_t errlen)
{
    static const char *const table[4][3] = {
        {"M1D", "T1", "T2"}, {"M1D", NULL, NULL}, {"M1D", "T1", NULL}, {"M1D", "T2", NULL}};
    if (n < 1 || n > 4) {
        if (err && errlen)
            snprintf(err, errlen, "situation %d: must be 1 to 4 (Table I)", n);
        return RG_EINVAL;
    }
    *mask = 0;
    for (int i = 0; i < 3 && table[n - 1][i]; i++) {
        int e = rg_model_engine_index(m, table[n - 1][i]);
        if (e < 0) {
            if (err && errlen)
                snprintf(err, errlen, "%s: situation %d needs an engine named %s", rg_model_label(m), n,
                         table[n - 1][i]);
            return RG_EINVAL;
        }
        *mask |= 1u << e;
    }
    return RG_OK;
}
