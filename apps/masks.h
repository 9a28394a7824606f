/* Engine masks as the tools read and write them: a comma-separated list of names, "M1D+T1". */
#ifndef RG_MASKS_H
#define RG_MASKS_H

#include <stddef.h>
#include <stdint.h>

#include "rocketgym/model.h"

/* Parses a comma-separated list of engine names into a mask. Returns 0, or RG_EINVAL naming the
 * unknown engine in err. */
int rg_engine_list_mask(const rg_model *m, const char *list, uint32_t *mask, char *err, size_t errlen);

/* Writes the firing engines of mask as "M1D+T1" into buf ("none" when empty). */
void rg_mask_names(const rg_model *m, uint32_t mask, char *buf, size_t len);

#endif
