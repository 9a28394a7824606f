/* Internal: the rules of rg_simulate that its batch form (sim_batch.c) shares. */
#ifndef RG_SIM_INTERNAL_H
#define RG_SIM_INTERNAL_H

#include <math.h>

#include "rocketgym/physics.h"
#include "rocketgym/sim.h"

/* |cos theta| below this ends a flight: the Euler-angle equations divide by cos theta. */
#define RG_GIMBAL_COS 1e-2

/* 1 when o is options rg_simulate accepts. */
static inline int rg_sim_opts_ok(const rg_sim_opts *o)
{
    return o && o->dt > 0 && o->duration >= 0 && isfinite(o->duration) && o->substeps >= 1 &&
           (o->integrator == RG_EULER || o->integrator == RG_RK4);
}

/* 1 when a step that ended in state s, the cosine of pitch going from c0 to c1, locks the gimbal.
 * Near cos theta = 0 the yaw and roll equations divide by ~0, unless the motion is purely in the
 * pitch plane (no yaw or roll rate), where their numerators are exactly 0. */
static inline int rg_gimbal_lock(const double *s, double c0, double c1)
{
    int planar = s[RG_DPSI] == 0 && s[RG_DPHI] == 0;
    return !planar && (fabs(c1) < RG_GIMBAL_COS || (c1 > 0) != (c0 > 0));
}

#endif
