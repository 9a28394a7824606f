/* The physics variant on AVX2 (the one valgrind runs), in single precision (pipeline.h). */
#include "kernel.h"

#define RG_ISA __attribute__((target("avx2")))
#define RG_WIDE 0
#define RG_SINGLE 1
#define RG_PHYSICS rg_physics_avx2_single
#include "pipeline.h"
