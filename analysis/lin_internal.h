/* Internal: engine inputs of the linearization (u = force magnitudes along fixed directions). */
#ifndef RG_LIN_INTERNAL_H
#define RG_LIN_INTERNAL_H

#include "rocketgym/physics.h"

/* Writes engine i's unit force direction d (body frame) and its moment per newton r x d (m);
 * both zero when the engine's configured force is zero. */
void rg_engine_unit(const rg_params *p, int i, double d[3], double mo[3]);

/* Writes the body force F (N) and moment M (N m) of inputs u (N per engine). */
void rg_input_wrench(const rg_params *p, const double *u, double F[3], double M[3]);

#endif
