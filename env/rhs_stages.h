/* Internal, no include guard: the sines and cosines of the angles, the right-hand side and the
 * integrator steps, written once for both precisions. rhs.h includes it twice, with RG_REAL the
 * floating type (double, then float), RG_K(x) the constant x in that type, RG_FN(name) the
 * function's name in it (name, then name##_f), RG_COEF the coefficients' struct, RG_FLAG the signed
 * integer as wide as RG_REAL (so a vectorized loop keeps its flags in lanes of the same width: a
 * 32-bit flag among doubles would make a vectorizer pair 16 lanes per 512-bit register, more than
 * a block has), RG_ABS its fabs, RG_UINT the unsigned integer as wide, and the constants of the
 * argument reduction (RG_SHIFTER, RG_TWO_OVER_PI, RG_PIO2_1..3), all undefined at its end;
 * RG_FN(rg_sincos_poly) must exist. */

/* sin and cos of x; NaN gives NaN. Branch-free: Cody-Waite reduction by pi/2 in three parts, the
 * polynomials on |r| <= pi/4, and the quadrant by bit operations (swap on odd q, negate), so loops
 * over lanes vectorize. */
static inline __attribute__((always_inline)) void RG_FN(rg_sincos)(RG_REAL x, RG_REAL *s, RG_REAL *c)
{
    const RG_REAL shifter = RG_SHIFTER;
    RG_REAL t = x * RG_TWO_OVER_PI + shifter; // round to nearest integer
    RG_REAL k = t - shifter;
    RG_UINT bits;
    memcpy(&bits, &t, sizeof bits);
    RG_UINT q = bits & 3u;
    RG_REAL r = x - k * RG_PIO2_1;
    r = r - k * RG_PIO2_2;
    r = r - k * RG_PIO2_3;
    RG_REAL sr, cr;
    RG_FN(rg_sincos_poly)(r, &sr, &cr);
    RG_UINT sb, cb;
    memcpy(&sb, &sr, sizeof sb);
    memcpy(&cb, &cr, sizeof cb);
    const int sign = 8 * (int)sizeof(RG_UINT) - 2; // (q & 2) moved to the sign bit
    RG_UINT swap = 0u - (q & 1u);
    RG_UINT s0 = ((sb & ~swap) | (cb & swap)) ^ ((q & 2u) << sign);
    RG_UINT c0 = ((cb & ~swap) | (sb & swap)) ^ (((q + 1u) & 2u) << sign);
    memcpy(s, &s0, sizeof s0);
    memcpy(c, &c0, sizeof c0);
}

/* The coefficients in rows stride elements apart (co[CO_<name> * stride]), as rg_coef_store
 * writes them. */
static inline __attribute__((always_inline)) RG_COEF RG_FN(rg_coef_load)(const RG_REAL *co, size_t stride)
{
    RG_COEF c;
#define RG_COEF_LOAD(name, value) c.name = co[(size_t)CO_##name * stride];
    RG_COEFS(RG_COEF_LOAD)
#undef RG_COEF_LOAD
    return c;
}

/* Writes the sines and cosines of s's angles into t (RG_NTRIG). */
static inline __attribute__((always_inline)) void RG_FN(rg_trig)(const RG_REAL *s, RG_REAL *t)
{
    RG_FN(rg_sincos)(s[RG_PSI], &t[RG_T_SPS], &t[RG_T_CPS]);
    RG_FN(rg_sincos)(s[RG_THETA], &t[RG_T_STH], &t[RG_T_CTH]);
    RG_FN(rg_sincos)(s[RG_PHI], &t[RG_T_SPH], &t[RG_T_CPH]);
}

/* 1 when every angle of s is below RG_SINCOS_SMALL (the sines and cosines need no reduction). */
static inline __attribute__((always_inline)) RG_FLAG RG_FN(rg_angles_small)(const RG_REAL *s)
{
    const RG_REAL small = (RG_REAL)RG_SINCOS_SMALL;
    return (RG_FLAG)(RG_ABS(s[RG_PSI]) < small) & (RG_FLAG)(RG_ABS(s[RG_THETA]) < small) &
           (RG_FLAG)(RG_ABS(s[RG_PHI]) < small);
}

/* rg_trig(s, t) when small is 0. When small is 1 (a constant at the call site), the sines and
 * cosines skip the reduction, which is exact while every angle is below RG_SINCOS_SMALL; *bad
 * becomes 1 when one is not (then the caller must redo the work with small = 0). */
static inline __attribute__((always_inline)) void RG_FN(rg_trig_sel)(const RG_REAL *s, RG_REAL *t, const int small,
                                                                     RG_REAL *bad)
{
    if (!small) {
        RG_FN(rg_trig)(s, t);
        return;
    }
    RG_FN(rg_sincos_poly)(s[RG_PSI], &t[RG_T_SPS], &t[RG_T_CPS]);
    RG_FN(rg_sincos_poly)(s[RG_THETA], &t[RG_T_STH], &t[RG_T_CTH]);
    RG_FN(rg_sincos_poly)(s[RG_PHI], &t[RG_T_SPH], &t[RG_T_CPH]);
    *bad = RG_FN(rg_angles_small)(s) ? *bad : RG_K(1.0);
}

/* ds = f(s) under body force F and moment M, given t = rg_trig(s). One division (1/cos theta). */
static inline __attribute__((always_inline)) void RG_FN(rg_rhs_trig)(const RG_COEF *c, const RG_REAL F[3],
                                                                     const RG_REAL M[3], const RG_REAL *s,
                                                                     const RG_REAL *t, RG_REAL *ds)
{
    RG_REAL sps = t[RG_T_SPS], cps = t[RG_T_CPS], sth = t[RG_T_STH], cth = t[RG_T_CTH], sph = t[RG_T_SPH],
            cph = t[RG_T_CPH];
    RG_REAL dps = s[RG_DPSI], dth = s[RG_DTHETA], dph = s[RG_DPHI];
    // Translational (2a-2c): R * F / m - g e_x, with R = Rz(psi) Ry(theta) Rx(phi).
    RG_REAL r00 = cps * cth, r01 = cps * sth * sph - sps * cph, r02 = cps * sth * cph + sps * sph;
    RG_REAL r10 = sps * cth, r11 = sps * sth * sph + cps * cph, r12 = sps * sth * cph - cps * sph;
    RG_REAL r20 = -sth, r21 = cth * sph, r22 = cth * cph;
    ds[RG_X] = s[RG_VX];
    ds[RG_Y] = s[RG_VY];
    ds[RG_Z] = s[RG_VZ];
    ds[RG_VX] = (r00 * F[0] + r01 * F[1] + r02 * F[2]) * c->inv_m - c->g;
    ds[RG_VY] = (r10 * F[0] + r11 * F[1] + r12 * F[2]) * c->inv_m;
    ds[RG_VZ] = (r20 * F[0] + r21 * F[1] + r22 * F[2]) * c->inv_m;
    // Rotational (2d-2f), as printed.
    RG_REAL inv_cth = RG_K(1.0) / cth;
    RG_REAL n = M[2] * cph + M[1] * sph + c->ia * (dph * dth - dps * dth * sth) + RG_K(2.0) * c->it * dps * dth * sth;
    RG_REAL psidd = n * c->inv_it * inv_cth;
    RG_REAL thetadd = (RG_K(0.5) * (c->ia - c->it) * dps * dps * (RG_K(2.0) * sth * cth) - c->ia * dph * dps * cth +
                       M[1] * cph - M[2] * sph) *
                      c->inv_it;
    RG_REAL phidd = M[0] * c->inv_ia + dps * dth * cth + sth * psidd;
    ds[RG_PSI] = dps;
    ds[RG_THETA] = dth;
    ds[RG_PHI] = dph;
    ds[RG_DPSI] = psidd;
    ds[RG_DTHETA] = thetadd;
    ds[RG_DPHI] = phidd;
}

/* One explicit Euler step of h seconds, in place, given t = rg_trig(s). */
static inline __attribute__((always_inline)) void RG_FN(rg_euler_step_trig)(const RG_COEF *c, const RG_REAL F[3],
                                                                            const RG_REAL M[3], RG_REAL h, RG_REAL *s,
                                                                            const RG_REAL *t)
{
    RG_REAL k[RG_NSTATE];
    RG_FN(rg_rhs_trig)(c, F, M, s, t, k);
    for (int j = 0; j < RG_NSTATE; j++)
        s[j] = s[j] + h * k[j];
}

/* One classical Runge-Kutta step of h seconds, in place, given t0 = rg_trig(s); small and bad as
 * for rg_trig_sel (small = 0: bad is untouched). */
static inline __attribute__((always_inline)) void RG_FN(rg_rk4_step_trig)(const RG_COEF *c, const RG_REAL F[3],
                                                                          const RG_REAL M[3], RG_REAL h, RG_REAL *s,
                                                                          const RG_REAL *t0, const int small,
                                                                          RG_REAL *bad)
{
    RG_REAL k[RG_NSTATE], acc[RG_NSTATE], tmp[RG_NSTATE], t[RG_NTRIG];
    RG_REAL h2 = RG_K(0.5) * h, h6 = h / RG_K(6.0);
    RG_FN(rg_rhs_trig)(c, F, M, s, t0, k);
    for (int j = 0; j < RG_NSTATE; j++) {
        acc[j] = k[j];
        tmp[j] = s[j] + h2 * k[j];
    }
    RG_FN(rg_trig_sel)(tmp, t, small, bad);
    RG_FN(rg_rhs_trig)(c, F, M, tmp, t, k);
    for (int j = 0; j < RG_NSTATE; j++) {
        acc[j] = acc[j] + RG_K(2.0) * k[j];
        tmp[j] = s[j] + h2 * k[j];
    }
    RG_FN(rg_trig_sel)(tmp, t, small, bad);
    RG_FN(rg_rhs_trig)(c, F, M, tmp, t, k);
    for (int j = 0; j < RG_NSTATE; j++) {
        acc[j] = acc[j] + RG_K(2.0) * k[j];
        tmp[j] = s[j] + h * k[j];
    }
    RG_FN(rg_trig_sel)(tmp, t, small, bad);
    RG_FN(rg_rhs_trig)(c, F, M, tmp, t, k);
    for (int j = 0; j < RG_NSTATE; j++)
        s[j] = s[j] + h6 * (acc[j] + k[j]);
}

/* rg_pad_apply as selects, so a loop over lanes stays branch-free: st is the state after the step,
 * y0 and z0 its Y and Z before, *lifted and *crash the lane's flags (0 or 1), updated. */
static inline __attribute__((always_inline)) void RG_FN(rg_pad_select)(RG_REAL *st, RG_REAL y0, RG_REAL z0,
                                                                       RG_REAL *lifted, RG_REAL *crash)
{
    RG_REAL up = *lifted;
    RG_FLAG below = st[RG_X] <= RG_K(0.0);
    RG_FLAG rest = (RG_FLAG)(up == RG_K(0.0)) & below;
    *crash = (up != RG_K(0.0) && below) ? RG_K(1.0) : *crash;
    *lifted = st[RG_X] > RG_K(0.0) ? RG_K(1.0) : up;
    st[RG_X] = rest ? RG_K(0.0) : st[RG_X];
    st[RG_Y] = rest ? y0 : st[RG_Y];
    st[RG_Z] = rest ? z0 : st[RG_Z];
    st[RG_VX] = rest ? (st[RG_VX] > RG_K(0.0) ? st[RG_VX] : RG_K(0.0)) : st[RG_VX];
    st[RG_VY] = rest ? RG_K(0.0) : st[RG_VY];
    st[RG_VZ] = rest ? RG_K(0.0) : st[RG_VZ];
}

#undef RG_REAL
#undef RG_K
#undef RG_FN
#undef RG_COEF
#undef RG_FLAG
#undef RG_ABS
#undef RG_UINT
#undef RG_SHIFTER
#undef RG_TWO_OVER_PI
#undef RG_PIO2_1
#undef RG_PIO2_2
#undef RG_PIO2_3
