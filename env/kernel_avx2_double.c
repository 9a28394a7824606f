/* The physics variant on AVX2 (the one valgrind runs), in double precision (pipeline.h). */
#include "kernel.h"

#define RG_ISA __attribute__((target("avx2")))
#define RG_WIDE 0
#define RG_SINGLE 0
#define RG_PHYSICS rg_physics_avx2_double
#include "pipeline.h"
