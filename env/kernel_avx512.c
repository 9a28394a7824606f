/* The physics variant on AVX-512, with one 512-bit register per row of a block (the compilers'
 * default would split each into two 256-bit halves): GCC spells it in the target, clang as a
 * minimum vector width. Its scoring stays in doubles (score_block's wide). */
#include "pipeline.h"

#if defined(__clang__)
#define RG_TARGET_AVX512 __attribute__((target("avx512f"), min_vector_width(512)))
#else
#define RG_TARGET_AVX512 __attribute__((target("avx512f,prefer-vector-width=512")))
#endif

RG_TARGET_AVX512 void rg_physics_avx512(rg_batch *b, int lo, int hi, int substeps, const step_io *io)
{
    physics_any(b, lo, hi, substeps, io, 1);
}
