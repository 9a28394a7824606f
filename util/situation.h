/* Internal: the engines of the paper's situations (Table I), for its baselines and the tools. */
#ifndef RG_SITUATION_H
#define RG_SITUATION_H

#include <stddef.h>
#include <stdint.h>

#include "rocketgym/model.h"

/* Writes the engine mask of the paper's situation n (Table I: 1 = M1D+T1+T2, 2 = M1D, 3 = M1D+T1,
 * 4 = M1D+T2), found by engine name in m. Returns 0, or RG_EINVAL with a message in err. */
int rg_situation_mask(const rg_model *m, int n, uint32_t *mask, char *err, size_t errlen);

#endif
