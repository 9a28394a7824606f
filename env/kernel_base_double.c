/* The physics variant on the baseline instruction set, in double precision (pipeline.h). */
#include "kernel.h"

#define RG_ISA
#define RG_WIDE 0
#define RG_SINGLE 0
#define RG_PHYSICS rg_physics_base_double
#include "pipeline.h"
