/* Internal: the equations of motion as inline code shared by the scalar API and the batch kernel.
 * Everything here is plain IEEE arithmetic (no libm calls, no contractions), so a lane of a
 * vectorized loop computes bit for bit what the scalar code computes. */
#ifndef RG_RHS_H
#define RG_RHS_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "rocketgym/physics.h"

/* The polynomials of rg_sincos on the reduced argument r (|r| <= pi/4). */
static inline __attribute__((always_inline)) void rg_sincos_poly(double r, double *sr, double *cr)
{
    double z = r * r;
    double sp = 1.58969099521155010221e-10;
    sp = -2.50507602534068634195e-08 + z * sp;
    sp = 2.75573137070700676789e-06 + z * sp;
    sp = -1.98412698298579493134e-04 + z * sp;
    sp = 8.33333333332248946124e-03 + z * sp;
    sp = -1.66666666666666324348e-01 + z * sp;
    *sr = r + r * z * sp;
    double cp = -1.13596475577881948265e-11;
    cp = 2.08757232129817482790e-09 + z * cp;
    cp = -2.75573143513906633035e-07 + z * cp;
    cp = 2.48015872894767294178e-05 + z * cp;
    cp = -1.38888888888741095749e-03 + z * cp;
    cp = 4.16666666666666019037e-02 + z * cp;
    *cr = (1.0 - 0.5 * z) + z * z * cp;
}

/* sin and cos of x, within 2 ulp for |x| < 2^20 pi/2; NaN gives NaN. Branch-free. */
static inline __attribute__((always_inline)) void rg_sincos(double x, double *s, double *c)
{
    const double shifter = 0x1.8p52;
    double t = x * 0.63661977236758134308 + shifter; // 2/pi, round to nearest integer
    double k = t - shifter;
    uint64_t bits;
    memcpy(&bits, &t, sizeof bits);
    uint64_t q = bits & 3u;
    // Cody-Waite: pi/2 in three parts (fdlibm's pio2_1, pio2_2, pio2_3).
    double r = x - k * 1.57079632673412561417e+00;
    r = r - k * 6.07710050630396597660e-11;
    r = r - k * 2.02226624871116645580e-21;
    double sr, cr;
    rg_sincos_poly(r, &sr, &cr);
    // Quadrant selection with bit operations (swap on odd q, negate), so loops vectorize.
    uint64_t sb, cb;
    memcpy(&sb, &sr, sizeof sb);
    memcpy(&cb, &cr, sizeof cb);
    uint64_t swap = 0u - (q & 1u);
    uint64_t s0 = ((sb & ~swap) | (cb & swap)) ^ ((q & 2u) << 62);
    uint64_t c0 = ((cb & ~swap) | (sb & swap)) ^ (((q + 1u) & 2u) << 62);
    memcpy(s, &s0, sizeof s0);
    memcpy(c, &c0, sizeof c0);
}

/* Below this |x|, rg_sincos rounds x * 2/pi to k = +0 (|x| 2/pi < 1/2), so its reduction leaves
 * r = x exactly (x - (+0) is x, -0 included) and its quadrant q is 0: rg_sincos_poly(x) is then
 * rg_sincos(x) bit for bit. NaN is never below it. */
#define RG_SINCOS_SMALL 0.78
/* Per-flight constants of the right-hand side. */
typedef struct rg_coef {
    double inv_m;  // 1/kg
    double g;      // m/s^2
    double it;     // kg m^2
    double ia;     // kg m^2
    double inv_it; // 1/(kg m^2)
    double inv_ia; // 1/(kg m^2)
} rg_coef;

static inline void rg_coef_init(rg_coef *c, const rg_params *p)
{
    c->inv_m = 1.0 / p->mass;
    c->g = p->gravity;
    c->it = p->inertia_t;
    c->ia = p->inertia_a;
    c->inv_it = 1.0 / p->inertia_t;
    c->inv_ia = 1.0 / p->inertia_a;
}

/* The sines and cosines of a state's three angles, in this order (rg_trig). */
enum { RG_T_SPS = 0, RG_T_CPS, RG_T_STH, RG_T_CTH, RG_T_SPH, RG_T_CPH, RG_NTRIG };

/* Writes the sines and cosines of s's angles into t (RG_NTRIG). */
static inline __attribute__((always_inline)) void rg_trig(const double *s, double *t)
{
    rg_sincos(s[RG_PSI], &t[RG_T_SPS], &t[RG_T_CPS]);
    rg_sincos(s[RG_THETA], &t[RG_T_STH], &t[RG_T_CTH]);
    rg_sincos(s[RG_PHI], &t[RG_T_SPH], &t[RG_T_CPH]);
}

/* rg_trig(s, t) when small is 0. When small is 1 (a constant at the call site), the sines and
 * cosines skip the reduction, which is exact while every angle is below RG_SINCOS_SMALL; *bad
 * becomes 1 when one is not (then the caller must redo the work with small = 0). */
static inline __attribute__((always_inline)) void rg_trig_sel(const double *s, double *t, const int small, double *bad)
{
    if (!small) {
        rg_trig(s, t);
        return;
    }
    rg_sincos_poly(s[RG_PSI], &t[RG_T_SPS], &t[RG_T_CPS]);
    rg_sincos_poly(s[RG_THETA], &t[RG_T_STH], &t[RG_T_CTH]);
    rg_sincos_poly(s[RG_PHI], &t[RG_T_SPH], &t[RG_T_CPH]);
    // 64-bit flags: a 32-bit int among the doubles would make a vectorizer pair 16 lanes per
    // 512-bit register, more than a block has.
    int64_t ok = (int64_t)(fabs(s[RG_PSI]) < RG_SINCOS_SMALL) & (int64_t)(fabs(s[RG_THETA]) < RG_SINCOS_SMALL) &
                 (int64_t)(fabs(s[RG_PHI]) < RG_SINCOS_SMALL);
    *bad = ok ? *bad : 1.0;
}

/* rg_rhs_trig, rg_euler_step_trig, rg_rk4_step_trig and rg_pad_select, in double (rhs_stages.h). */
#define RG_REAL double
#define RG_K(x) x
#define RG_FN(name) name
#define RG_COEF rg_coef
#define RG_FLAG int64_t
#include "rhs_stages.h"
#undef RG_REAL
#undef RG_K
#undef RG_FN
#undef RG_COEF
#undef RG_FLAG

/* ds = f(s) under body force F and moment M. */
static inline __attribute__((always_inline)) void rg_rhs(const rg_coef *c, const double F[3], const double M[3],
                                                         const double *s, double *ds)
{
    double t[RG_NTRIG];
    rg_trig(s, t);
    rg_rhs_trig(c, F, M, s, t, ds);
}

/* One explicit Euler step of h seconds, in place. */
static inline __attribute__((always_inline)) void rg_euler_step(const rg_coef *c, const double F[3], const double M[3],
                                                                double h, double *s)
{
    double t[RG_NTRIG];
    rg_trig(s, t);
    rg_euler_step_trig(c, F, M, h, s, t);
}

/* One classical Runge-Kutta step of h seconds, in place. */
static inline __attribute__((always_inline)) void rg_rk4_step(const rg_coef *c, const double F[3], const double M[3],
                                                              double h, double *s)
{
    double t[RG_NTRIG], bad = 0;
    rg_trig(s, t);
    rg_rk4_step_trig(c, F, M, h, s, t, 0, &bad);
}

/* Applies the launch pad after an integration step from prev to s. Before lift-off the pad holds
 * the rocket while X would go below it: X = 0, no horizontal motion, and no downward speed (an
 * upward speed is kept, so an Euler step from rest, which leaves X at 0, lifts off at the next
 * step). Returns 1 when the rocket, once lifted off, is back at X <= 0: a crash. */
static inline int rg_pad_apply(double *s, const double *prev, int *lifted)
{
    if (*lifted)
        return s[RG_X] <= 0.0;
    if (s[RG_X] > 0.0) {
        *lifted = 1;
        return 0;
    }
    s[RG_X] = 0.0;
    s[RG_Y] = prev[RG_Y];
    s[RG_Z] = prev[RG_Z];
    s[RG_VX] = s[RG_VX] > 0.0 ? s[RG_VX] : 0.0;
    s[RG_VY] = 0.0;
    s[RG_VZ] = 0.0;
    return 0;
}

/* Writes engine e's body force (N) and moment r x F (N m) into w[0..6), as rg_wrench gives them
 * for that engine alone (0 + each term: a -0 term becomes +0). rg_wrench sums these. */
static inline void rg_engine_wrench(const rg_params *p, int e, double w[6])
{
    const double *f = p->force[e], *r = p->position[e];
    w[0] = 0.0 + f[0];
    w[1] = 0.0 + f[1];
    w[2] = 0.0 + f[2];
    w[3] = 0.0 + (r[1] * f[2] - r[2] * f[1]);
    w[4] = 0.0 + (r[2] * f[0] - r[0] * f[2]);
    w[5] = 0.0 + (r[0] * f[1] - r[1] * f[0]);
}

/* rg_altitude_ceiling for a largest force magnitude force (N) the caller already knows (the batch,
 * from its table of wrenches per action). */
double rg_ceiling_of_force(const rg_params *p, double T, double force);

/* ---- single precision (sim.precision "single"): the same equations in float ---- */

/* The polynomials of rg_sincosf on the reduced argument r (|r| <= pi/4): Cephes' sinf and cosf. */
static inline __attribute__((always_inline)) void rg_sincosf_poly(float r, float *sr, float *cr)
{
    float z = r * r;
    float sp = -1.9515295891e-4f;
    sp = 8.3321608736e-3f + z * sp;
    sp = -1.6666654611e-1f + z * sp;
    *sr = r + r * z * sp;
    float cp = 2.443315711809948e-5f;
    cp = -1.388731625493765e-3f + z * cp;
    cp = 4.166664568298827e-2f + z * cp;
    *cr = (1.0f - 0.5f * z) + z * z * cp;
}

/* sin and cos of x in float, within 1e-7 of sin and cos (absolute; test_kernel) for
 * |x| < 2^13 pi/2; NaN gives NaN. Branch-free, as rg_sincos: Cody-Waite reduction by pi/2 in three
 * float parts (the first two with few enough bits that k times them is exact), then the
 * polynomials and the quadrant by bits. */
static inline __attribute__((always_inline)) void rg_sincosf(float x, float *s, float *c)
{
    const float shifter = 0x1.8p23f;
    float t = x * 0.636619772f + shifter; // 2/pi, round to nearest integer
    float k = t - shifter;
    uint32_t bits;
    memcpy(&bits, &t, sizeof bits);
    uint32_t q = bits & 3u;
    float r = x - k * 1.5703125f;
    r = r - k * 4.837512969970703125e-4f;
    r = r - k * 7.54978995489188216e-8f;
    float sr, cr;
    rg_sincosf_poly(r, &sr, &cr);
    uint32_t sb, cb;
    memcpy(&sb, &sr, sizeof sb);
    memcpy(&cb, &cr, sizeof cb);
    uint32_t swap = 0u - (q & 1u);
    uint32_t s0 = ((sb & ~swap) | (cb & swap)) ^ ((q & 2u) << 30);
    uint32_t c0 = ((cb & ~swap) | (sb & swap)) ^ (((q + 1u) & 2u) << 30);
    memcpy(s, &s0, sizeof s0);
    memcpy(c, &c0, sizeof c0);
}

/* rg_coef in float. */
typedef struct rg_coef_f {
    float inv_m, g, it, ia, inv_it, inv_ia;
} rg_coef_f;

/* rg_trig in float. */
static inline __attribute__((always_inline)) void rg_trig_f(const float *s, float *t)
{
    rg_sincosf(s[RG_PSI], &t[RG_T_SPS], &t[RG_T_CPS]);
    rg_sincosf(s[RG_THETA], &t[RG_T_STH], &t[RG_T_CTH]);
    rg_sincosf(s[RG_PHI], &t[RG_T_SPH], &t[RG_T_CPH]);
}

/* rg_trig_sel in float (32-bit flags, which a float loop pairs with its lanes). */
static inline __attribute__((always_inline)) void rg_trig_sel_f(const float *s, float *t, const int small, float *bad)
{
    if (!small) {
        rg_trig_f(s, t);
        return;
    }
    rg_sincosf_poly(s[RG_PSI], &t[RG_T_SPS], &t[RG_T_CPS]);
    rg_sincosf_poly(s[RG_THETA], &t[RG_T_STH], &t[RG_T_CTH]);
    rg_sincosf_poly(s[RG_PHI], &t[RG_T_SPH], &t[RG_T_CPH]);
    const float small_angle = (float)RG_SINCOS_SMALL;
    int32_t ok = (int32_t)(fabsf(s[RG_PSI]) < small_angle) & (int32_t)(fabsf(s[RG_THETA]) < small_angle) &
                 (int32_t)(fabsf(s[RG_PHI]) < small_angle);
    *bad = ok ? *bad : 1.0f;
}

/* rg_rhs_trig_f, rg_euler_step_trig_f, rg_rk4_step_trig_f and rg_pad_select_f: the same in float. */
#define RG_REAL float
#define RG_K(x) x##f
#define RG_FN(name) name##_f
#define RG_COEF rg_coef_f
#define RG_FLAG int32_t
#include "rhs_stages.h"
#undef RG_REAL
#undef RG_K
#undef RG_FN
#undef RG_COEF
#undef RG_FLAG

#endif
