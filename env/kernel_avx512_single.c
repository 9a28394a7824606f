/* The physics variant on AVX-512, in single precision (pipeline.h). */
#include "kernel.h"

#define RG_ISA RG_TARGET_AVX512
#define RG_WIDE 1
#define RG_SINGLE 1
#define RG_PHYSICS rg_physics_avx512_single
#include "pipeline.h"
