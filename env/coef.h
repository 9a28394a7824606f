/* Internal: the per-flight constants of the right-hand side, from one table. */
#ifndef RG_COEF_H
#define RG_COEF_H

#include <stddef.h>

#include "rocketgym/physics.h"

/* The coefficients, one line each: X(name, its value from rg_params *p). rg_coef and rg_coef_f
 * (their fields), the batch's co rows (CO_<name>, CO_N) and the loads and stores between them
 * (rg_coef_load, rg_coef_store) come from this table; the right-hand side reads them by name. */
#define RG_COEFS(X)                                \
    X(inv_m, 1.0 / p->mass)       /* 1/kg */       \
    X(g, p->gravity)              /* m/s^2 */      \
    X(it, p->inertia_t)           /* kg m^2 */     \
    X(ia, p->inertia_a)           /* kg m^2 */     \
    X(inv_it, 1.0 / p->inertia_t) /* 1/(kg m^2) */ \
    X(inv_ia, 1.0 / p->inertia_a) /* 1/(kg m^2) */

#define RG_COEF_INDEX(name, value) CO_##name,
#define RG_COEF_DOUBLE(name, value) double name;
#define RG_COEF_FLOAT(name, value) float name;
#define RG_COEF_INIT(name, value) c->name = (value);
#define RG_COEF_STORE(name, value) co[(size_t)CO_##name * stride] = c->name;

/* Row of each coefficient in the batch's co rows. */
enum { RG_COEFS(RG_COEF_INDEX) CO_N };

/* The coefficients of one flight. */
typedef struct rg_coef {
    RG_COEFS(RG_COEF_DOUBLE)
} rg_coef;

/* rg_coef in float (sim.precision "single"). */
typedef struct rg_coef_f {
    RG_COEFS(RG_COEF_FLOAT)
} rg_coef_f;

static inline void rg_coef_init(rg_coef *c, const rg_params *p) { RG_COEFS(RG_COEF_INIT) }

/* Writes c into rows stride elements apart (co[CO_<name> * stride]); rg_coef_load reads them. */
static inline void rg_coef_store(const rg_coef *c, double *co, size_t stride) { RG_COEFS(RG_COEF_STORE) }

#undef RG_COEF_INDEX
#undef RG_COEF_DOUBLE
#undef RG_COEF_FLOAT
#undef RG_COEF_INIT
#undef RG_COEF_STORE

#endif
