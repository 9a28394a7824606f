/* The physics variant on the baseline instruction set. */
#include "pipeline.h"

void rg_physics_base(rg_batch *b, int lo, int hi, int substeps, const step_io *io)
{
    physics_any(b, lo, hi, substeps, io, 0);
}
