/* Internal: the equations of motion as inline code shared by the scalar API and the batch kernel.
 * Everything here is plain IEEE arithmetic (no libm calls, no contractions), so a lane of a
 * vectorized loop computes bit for bit what the scalar code computes. */
#ifndef RG_RHS_H
#define RG_RHS_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "air.h"
#include "coef.h"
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

/* fdlibm's polynomials of exp (on |r| <= ln2/2: r - r^2 P(r^2)) and log (on s = f / (2 + f),
 * sqrt(1/2) <= 1 + f < sqrt(2): z P(z), z = s^2), for rg_exp and rg_log. */
static inline __attribute__((always_inline)) double rg_exp_poly(double t)
{
    return t * (1.66666666666666019037e-01 +
                t * (-2.77777777770155933842e-03 +
                     t * (6.61375632143793436117e-05 +
                          t * (-1.65339022054652515390e-06 + t * 4.13813679705723846039e-08))));
}
static inline __attribute__((always_inline)) double rg_log_poly(double z)
{
    return z * (6.666666666666735130e-01 +
                z * (3.999999999940941908e-01 +
                     z * (2.857142874366239149e-01 +
                          z * (2.222219843214978396e-01 +
                               z * (1.818357216161805012e-01 +
                                    z * (1.531383769920937332e-01 + z * 1.479819860511658591e-01))))));
}

/* Below this |x|, rg_sincos rounds x * 2/pi to k = +0 (|x| 2/pi < 1/2), so its reduction leaves
 * r = x exactly (x - (+0) is x, -0 included) and its quadrant q is 0: rg_sincos_poly(x) is then
 * rg_sincos(x) bit for bit. NaN is never below it. */
#define RG_SINCOS_SMALL 0.78
/* The sines and cosines of a state's three angles, in this order (rg_trig). */
enum { RG_T_SPS = 0, RG_T_CPS, RG_T_STH, RG_T_CTH, RG_T_SPH, RG_T_CPH, RG_NTRIG };

/* rg_sincos (within 2 ulp for |x| < 2^20 pi/2), rg_trig, rg_trig_sel, rg_angles_small,
 * rg_rhs_trig, rg_euler_step_trig, rg_rk4_step_trig and rg_pad_select, in double (rhs_stages.h). */
#define RG_REAL double
#define RG_K(x) x
#define RG_FN(name) name
#define RG_COEF rg_coef
#define RG_FLAG int64_t
#define RG_ABS fabs
#define RG_UINT uint64_t
#define RG_SHIFTER 0x1.8p52 // 1.5 * 2^52: adding it rounds to an integer
#define RG_TWO_OVER_PI 0.63661977236758134308
#define RG_PIO2_1 1.57079632673412561417e+00 // pi/2 in three parts (fdlibm's pio2_1, pio2_2, pio2_3)
#define RG_PIO2_2 6.07710050630396597660e-11
#define RG_PIO2_3 2.02226624871116645580e-21
#define RG_MANT 52                        // significand bits
#define RG_SQRTH_BITS 0x3fe6a09e667f3bcdu // sqrt(1/2)
#define RG_SQRT __builtin_sqrt            // correctly rounded: one instruction
#define RG_BIAS 1023
#define RG_LN2_HI 6.93147180369123816490e-01 // ln 2 in two parts (fdlibm's)
#define RG_LN2_LO 1.90821492927058770002e-10
#define RG_INV_LN2 1.44269504088896338700e+00
#include "rhs_stages.h" // which undefines them

/* ds = f(s) under body force F and moment M, with the air of rows a (AIR_*; NULL: a vacuum). */
static inline __attribute__((always_inline)) void rg_rhs(const rg_coef *c, const double F[3], const double M[3],
                                                         const double *s, double *ds, const double *a)
{
    double t[RG_NTRIG];
    rg_trig(s, t);
    rg_rhs_trig(c, F, M, s, t, ds, a, a != NULL);
}

/* One explicit Euler step of h seconds, in place; a as for rg_rhs. */
static inline __attribute__((always_inline)) void rg_euler_step(const rg_coef *c, const double F[3], const double M[3],
                                                                double h, double *s, const double *a)
{
    double t[RG_NTRIG];
    rg_trig(s, t);
    rg_euler_step_trig(c, F, M, h, s, t, a, a != NULL);
}

/* One classical Runge-Kutta step of h seconds, in place; a as for rg_rhs. */
static inline __attribute__((always_inline)) void rg_rk4_step(const rg_coef *c, const double F[3], const double M[3],
                                                              double h, double *s, const double *a)
{
    double t[RG_NTRIG], bad = 0;
    rg_trig(s, t);
    rg_rk4_step_trig(c, F, M, h, s, t, 0, &bad, a, a != NULL);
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

/* Writes the body force f (N) applied at r (m from the centre of mass) and its moment r x f (N m)
 * into w[0..6), each 0 + the term (a -0 term becomes +0). */
static inline void rg_force_wrench(const double f[3], const double r[3], double w[6])
{
    w[0] = 0.0 + f[0];
    w[1] = 0.0 + f[1];
    w[2] = 0.0 + f[2];
    w[3] = 0.0 + (r[1] * f[2] - r[2] * f[1]);
    w[4] = 0.0 + (r[2] * f[0] - r[0] * f[2]);
    w[5] = 0.0 + (r[0] * f[1] - r[1] * f[0]);
}

/* Writes engine e's body force (N) and moment r x F (N m) into w[0..6), as rg_wrench gives them
 * for that engine alone (0 + each term: a -0 term becomes +0). rg_wrench sums these. */
static inline void rg_engine_wrench(const rg_params *p, int e, double w[6])
{
    rg_force_wrench(p->force[e], p->position[e], w);
}

/* rg_altitude_ceiling for a largest force magnitude force (N) the caller already knows (the batch,
 * from its table of wrenches per action). */
double rg_ceiling_of_force(const rg_params *p, double T, double force);

/* ---- single precision (sim.precision "single"): the same equations in float ---- */

/* The polynomials of rg_sincos_f on the reduced argument r (|r| <= pi/4): Cephes' sinf and cosf. */
static inline __attribute__((always_inline)) void rg_sincos_poly_f(float r, float *sr, float *cr)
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

/* The polynomials of rg_exp_f and rg_log_f: FreeBSD's expf and logf. */
static inline __attribute__((always_inline)) float rg_exp_poly_f(float t)
{
    return t * (1.6666625440e-1f + t * -2.7667332906e-3f);
}
static inline __attribute__((always_inline)) float rg_log_poly_f(float z)
{
    return z * (0xaaaaaa.0p-24f + z * (0xccce13.0p-25f + z * (0x91e9ee.0p-25f + z * 0xf89e26.0p-26f)));
}

/* The same in float: rg_sincos_f (within 1e-7 of sin and cos, absolute, for |x| < 2^13 pi/2;
 * test_kernel), rg_trig_f, rg_trig_sel_f, ... rg_pad_select_f. */
#define RG_REAL float
#define RG_K(x) x##f
#define RG_FN(name) name##_f
#define RG_COEF rg_coef_f
#define RG_FLAG int32_t
#define RG_ABS fabsf
#define RG_UINT uint32_t
#define RG_SHIFTER 0x1.8p23f
#define RG_TWO_OVER_PI 0.636619772f
#define RG_PIO2_1 1.5703125f               // 8 significant bits: k times it is exact for |k| < 2^16
#define RG_PIO2_2 4.837512969970703125e-4f // 11 bits: exact for |k| <= 2^13
#define RG_PIO2_3 7.54978995489188216e-8f
#define RG_MANT 23
#define RG_SQRTH_BITS 0x3f3504f3u
#define RG_SQRT __builtin_sqrtf
#define RG_BIAS 127
#define RG_LN2_HI 6.9313812256e-01f // logf's, for both (k ln2_hi is exact for |k| < 2^8)
#define RG_LN2_LO 9.0580006145e-06f
#define RG_INV_LN2 1.4426950216e+00f
#include "rhs_stages.h" // which undefines them

#endif
