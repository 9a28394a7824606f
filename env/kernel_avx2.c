/* The physics variant on AVX2 (the one valgrind runs). */
#include "pipeline.h"

__attribute__((target("avx2"))) void rg_physics_avx2(rg_batch *b, int lo, int hi, int substeps, const step_io *io)
{
    physics_any(b, lo, hi, substeps, io, 0);
}
