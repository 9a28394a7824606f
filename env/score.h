/* Internal: the scoring pass (kernel.h): each block's derived values, failures, rewards, returns,
 * step counts, ends and the observation elements of its rows, branch-free; and the float
 * conversions the observation shares with the lanes. */
#ifndef RG_SCORE_H
#define RG_SCORE_H

#include <stdint.h>
#include <string.h>

#include "batch.h"
#include "rhs.h"

/* Observation-side values of a state: cos(tilt), the inertial up vector's body y and z
 * components, and the body rates. */
static inline __attribute__((always_inline)) void aux_of_trig(const double *st, const double *t, double *a)
{
    double sps = t[RG_T_SPS], cps = t[RG_T_CPS], sth = t[RG_T_STH], cth = t[RG_T_CTH], sph = t[RG_T_SPH],
           cph = t[RG_T_CPH];
    double dps = st[RG_DPSI], dth = st[RG_DTHETA], dph = st[RG_DPHI];
    a[AUX_COS_TILT] = cps * cth;
    a[AUX_UP_Y] = cps * sth * sph - sps * cph;
    a[AUX_UP_Z] = cps * sth * cph + sps * sph;
    a[AUX_P] = dph - dps * sth;
    a[AUX_Q] = dth * cph + dps * cth * sph;
    a[AUX_R] = -dth * sph + dps * cth * cph;
}

/* v when keep, else +0, by masking bits: a select of computed values that the compiler could
 * sink into a branch (and then refuse to vectorize, as a trapping operation) otherwise. */
static inline __attribute__((always_inline)) double keep_or_zero(double v, int keep)
{
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    bits &= 0u - (uint64_t)(keep != 0);
    memcpy(&v, &bits, sizeof v);
    return v;
}

/* v, or +0 when v is not finite or beyond FLT_MAX (a NaN fails the comparison): a double that
 * converts to a float without overflow. */
static inline __attribute__((always_inline)) double float_range_or_zero(double v)
{
    return keep_or_zero(v, fabs(v) <= 3.4028234663852886e38);
}

/* v as a float, 0 when v is not finite or beyond FLT_MAX. */
static inline __attribute__((always_inline)) float finite_or_zero(double v)
{
    // Masks the bits, then converts: branch-free, so vector loops need no if-conversion (which a
    // conversion that could raise an overflow flag would block).
    return (float)float_range_or_zero(v);
}

/* a when keep, else b, by masking bits (see keep_or_zero). */
static inline __attribute__((always_inline)) double select_bits(int keep, double a, double b)
{
    uint64_t ab, bb, m = 0u - (uint64_t)(keep != 0);
    memcpy(&ab, &a, sizeof ab);
    memcpy(&bb, &b, sizeof bb);
    ab = (ab & m) | (bb & ~m);
    memcpy(&a, &ab, sizeof a);
    return a;
}

/* The terms of a batch's scoring, the same for every block. */
typedef struct score_terms {
    double cost;      // per thruster fired
    double penalty;   // of a failure
    double max_steps; // the step limit
    int forfeit;      // a failure forfeits the return (RG_ON_FAILURE_FORFEIT)
} score_terms;

/* Scores block k's step in its rows: aux, failures, rewards, returns, step counts,
 * ends, and the observation elements (obd as doubles when wide, else obf as floats; the same
 * floats in the end); what finish_lane did lane by lane, in the same operations. Every load is
 * unconditional and every choice a select, so the loop stays branch-free and vectorizes: over
 * the block's 8 lanes at once, as the floats set it (a double row in two 256-bit vectors on AVX2, four 128-bit on the
 * baseline), or with wide (doubles only) one 512-bit vector a row. */
static inline __attribute__((always_inline)) void score_block(const rg_block rows, const score_terms k, const int lanes,
                                                              const int wide)
{
    // The loop vectorizes only when the compiler knows that no store to one row changes another:
    // the rows come by value, whose restrict fields GCC keeps (it drops those of a pointer's).
    const double *restrict s = rows.s, *restrict trig = rows.trig, *restrict crash = rows.crash,
                           *restrict lim = rows.lim;
    const double *restrict xprev = rows.xprev, *restrict hsteps = rows.hsteps, *restrict nfired = rows.nfired;
    double *restrict aux = rows.aux, *restrict fail = rows.fail, *restrict steps = rows.steps, *restrict ret = rows.ret;
    double *restrict max_alt = rows.max_alt, *restrict ended = rows.ended, *restrict reward = rows.reward;
    double *restrict obd = rows.obd;
    float *restrict obf = rows.obf;
    const double cost = k.cost, penalty = k.penalty, max_steps = k.max_steps;
    const int forfeit = k.forfeit;
    for (int l = 0; l < lanes; l++) {
        double st[RG_NSTATE], t[RG_NTRIG], a[AUX_N];
        for (int j = 0; j < RG_NSTATE; j++)
            st[j] = s[j * RG_LANES + l];
        for (int q = 0; q < RG_NTRIG; q++)
            t[q] = trig[q * RG_LANES + l];
        aux_of_trig(st, t, a);
        for (int q = 0; q < AUX_N; q++)
            aux[q * RG_LANES + l] = a[q];
        double sum = 0;
        for (int j = 0; j < RG_NSTATE; j++)
            sum += st[j];
        double x = st[RG_X], gain = x - xprev[l], crashed = crash[l], limit = lim[l];
        double n = steps[l] + 1.0, h = hsteps[l], r0 = ret[l], m0 = max_alt[l];
        int finite = (sum - sum) == 0.0;
        double f = a[AUX_COS_TILT] < limit ? (double)RG_FAILURE_TILT : (double)RG_FAILURE_NONE;
        f = crashed != 0.0 ? (double)RG_FAILURE_CRASH : f;
        f = finite ? f : (double)RG_FAILURE_NONFINITE;
        int failed = f != (double)RG_FAILURE_NONE;
        double r = keep_or_zero(gain, finite);
        r = r - cost * nfired[l];
        double rf = select_bits(forfeit, -r0, keep_or_zero(r, finite) - penalty);
        r = select_bits(failed, rf, r);
        int over = n >= (h < max_steps ? h : max_steps); // at the horizon or the step limit
        ended[l] = select_bits(failed, 1.0, select_bits(over, 2.0, 0.0));
        max_alt[l] = select_bits(finite & (x > m0), x, m0);
        ret[l] = r0 + r;
        reward[l] = r;
        steps[l] = n;
        fail[l] = f;
        if (wide) {
            for (int j = 0; j < RG_NSTATE; j++)
                obd[j * RG_LANES + l] = float_range_or_zero(st[j]);
            obd[RG_NSTATE * RG_LANES + l] = 1.0 - n / h;
            for (int q = 1; q < AUX_N; q++)
                obd[(RG_NSTATE + q) * RG_LANES + l] = float_range_or_zero(a[q]);
        } else { // the same values, converted here (GCC vectorizes only this spelling well)
            for (int j = 0; j < RG_NSTATE; j++)
                obf[j * RG_LANES + l] = finite_or_zero(st[j]);
            obf[RG_NSTATE * RG_LANES + l] = (float)(1.0 - n / h);
            for (int q = 1; q < AUX_N; q++)
                obf[(RG_NSTATE + q) * RG_LANES + l] = finite_or_zero(a[q]);
        }
    }
}

static inline __attribute__((always_inline)) void aux_block(rg_batch *b, int k, const int lanes, const int wide)
{
    const score_terms terms = {b->thruster_cost, b->penalty, (double)b->max_steps,
                               b->fail_mode == RG_ON_FAILURE_FORFEIT};
    score_block(rg_block_of(b, k), terms, lanes, wide);
}

#endif
