/* Internal, no include guard: one integrator step of a block's lanes with the pad, written once
 * for both precisions. integrate.h includes it twice, with RG_REAL, RG_K, RG_FN, RG_COEF and
 * RG_FLAG as for rhs_stages.h (double, then float) and RG_W the lanes of a row (RG_LANES doubles,
 * then RG_LANES_F floats: two blocks side by side), all undefined at its end. */

/* The rows of one integration step, in place, RG_W lanes a row. */
typedef struct RG_FN(step_rows) {
    RG_REAL *restrict s;         // rows RG_NSTATE: the state
    RG_REAL *restrict trig;      // rows RG_NTRIG: rg_trig of s, on entry and on exit
    RG_REAL *restrict lifted;    // row 1: 1 once off the pad
    RG_REAL *restrict crash;     // row 1: 1 when a step ended back on the pad
    const RG_REAL *restrict co;  // rows CO_N: the coefficients
    const RG_REAL *restrict fm;  // rows 6: the body force and moment
    const RG_REAL *restrict air; // rows AIR_N: the air's constants (read with air only)
} RG_FN(step_rows);

/* One integrator step of h seconds of lanes [0, lanes) of r, in place, with the pad; the trig
 * rows on entry give the first stage's sines and cosines (those of the step before). rk4, ground
 * and small are constants at each call site, so each combination compiles to a branch-free loop
 * that the compiler vectorizes across the lanes (r comes by value: GCC keeps the restrict of its
 * fields). With small, the sines and cosines skip the argument reduction (rg_trig_sel): returns 1
 * when an angle was too large for that, and the step must be redone from the rows before it with
 * small = 0; without, 1 when the next step cannot take the small path. With air (a constant too),
 * the aerodynamic wrench of the air rows joins the fm rows' at every stage. */
static inline __attribute__((always_inline)) int RG_FN(step_lanes)(const RG_FN(step_rows) r, RG_REAL h, const int rk4,
                                                                   const int ground, const int small, const int lanes,
                                                                   const int air)
{
    RG_REAL *restrict s = r.s, *restrict trig = r.trig, *restrict lifted = r.lifted, *restrict crash = r.crash;
    const RG_REAL *restrict co = r.co, *restrict fm = r.fm, *restrict ar = r.air;
    RG_FLAG any = 0; // flags as wide as RG_REAL, as rg_trig_sel's
    for (int l = 0; l < lanes; l++) {
        RG_REAL st[RG_NSTATE], t[RG_NTRIG], bad = RG_K(0.0);
        RG_COEF c = RG_FN(rg_coef_load)(co + l, RG_W);
        RG_REAL F[3] = {fm[0 * RG_W + l], fm[1 * RG_W + l], fm[2 * RG_W + l]};
        RG_REAL M[3] = {fm[3 * RG_W + l], fm[4 * RG_W + l], fm[5 * RG_W + l]};
        for (int j = 0; j < RG_NSTATE; j++)
            st[j] = s[j * RG_W + l];
        for (int k = 0; k < RG_NTRIG; k++)
            t[k] = trig[k * RG_W + l];
        RG_REAL a[AIR_N];
#pragma GCC unroll 32 // unrolled whole, so the lane loop stays free of control flow and vectorizes
        for (int k = 0; air && k < AIR_N; k++)
            a[k] = ar[k * RG_W + l];
        if (rk4)
            RG_FN(rg_rk4_step_trig)(&c, F, M, h, st, t, small, &bad, a, air);
        else
            RG_FN(rg_euler_step_trig)(&c, F, M, h, st, t, a, air);
        if (ground)
            RG_FN(rg_pad_select)(st, s[RG_Y * RG_W + l], s[RG_Z * RG_W + l], &lifted[l], &crash[l]);
        for (int j = 0; j < RG_NSTATE; j++)
            s[j * RG_W + l] = st[j];
        RG_FN(rg_trig_sel)(st, t, small, &bad);
        for (int k = 0; k < RG_NTRIG; k++)
            trig[k * RG_W + l] = t[k];
        if (!small) // whether the next step can take the small path
            bad = RG_FN(rg_angles_small)(st) ? RG_K(0.0) : RG_K(1.0);
        any |= (RG_FLAG)(bad != RG_K(0.0));
    }
    return any != 0;
}

#undef RG_REAL
#undef RG_K
#undef RG_FN
#undef RG_COEF
#undef RG_FLAG
#undef RG_W
