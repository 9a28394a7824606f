/* Internal: the integration pass (kernel.h): substeps of the blocks' states under their fm rows,
 * with the pad, in double or in single precision. */
#ifndef RG_INTEGRATE_H
#define RG_INTEGRATE_H

#include <stdint.h>
#include <string.h>

#include "batch.h"
#include "kernel.h"
#include "rhs.h"

/* Rows of a block kept before its small-angle pass: the state, lifted, crash. */
enum { KEEP_LIFTED = RG_NSTATE, KEEP_CRASH, KEEP_ROWS };

/* One integrator step of the RG_LANES environments of a block, with the pad; the trig rows hold
 * rg_trig of the state on entry and on exit (so the first stage reuses the sines and cosines of the
 * step before). rk4, ground and small are constants at each call site, so each combination
 * compiles to a branch-free loop that the compiler vectorizes across the block's lanes. With small,
 * the sines and cosines skip the argument reduction (rg_trig_sel): returns 1 when an angle was too
 * large for that, and the block must then be redone from its previous rows with small = 0. */
static inline __attribute__((always_inline)) int integrate_block(double *restrict s, double *restrict trig,
                                                                 const double *restrict co, const double *restrict fm,
                                                                 double *restrict lifted, double *restrict crash,
                                                                 double h, const int rk4, const int ground,
                                                                 const int small, const int lanes)
{
    int64_t any = 0; // 64-bit flags, as rg_trig_sel's
    for (int l = 0; l < lanes; l++) {
        double st[RG_NSTATE], t[RG_NTRIG], bad = 0.0;
        rg_coef c = rg_coef_load(co + l, RG_LANES);
        double F[3] = {fm[0 * RG_LANES + l], fm[1 * RG_LANES + l], fm[2 * RG_LANES + l]};
        double M[3] = {fm[3 * RG_LANES + l], fm[4 * RG_LANES + l], fm[5 * RG_LANES + l]};
        for (int j = 0; j < RG_NSTATE; j++)
            st[j] = s[j * RG_LANES + l];
        for (int k = 0; k < RG_NTRIG; k++)
            t[k] = trig[k * RG_LANES + l];
        if (rk4)
            rg_rk4_step_trig(&c, F, M, h, st, t, small, &bad);
        else
            rg_euler_step_trig(&c, F, M, h, st, t);
        if (ground)
            rg_pad_select(st, s[RG_Y * RG_LANES + l], s[RG_Z * RG_LANES + l], &lifted[l], &crash[l]);
        for (int j = 0; j < RG_NSTATE; j++)
            s[j * RG_LANES + l] = st[j];
        rg_trig_sel(st, t, small, &bad);
        for (int k = 0; k < RG_NTRIG; k++)
            trig[k * RG_LANES + l] = t[k];
        if (!small) // whether the next step can take the small path
            bad = rg_angles_small(st) ? 0.0 : 1.0;
        any |= (int64_t)(bad != 0.0);
    }
    return any != 0;
}

/* Copies n rows of a block, 32 bytes at a time (memcpy would become a rep movs of 8 bytes at a
 * time, or a call). */
static inline __attribute__((always_inline)) void copy_rows(double *restrict dst, const double *restrict src,
                                                            const int n)
{
#pragma GCC unroll 32
    for (int j = 0; j < n * RG_LANES; j += 4) {
        v4d x;
        memcpy(&x, src + j, sizeof x);
        memcpy(dst + j, &x, sizeof x);
    }
}

/* Puts back the rows kept before the small-angle pass, and their sines and cosines
 * (rg_trig of the state: what the trig rows held, bit for bit). Rare: only when an angle grew. */
static inline __attribute__((always_inline)) void restore_block(double *restrict s, double *restrict trig,
                                                                double *restrict lifted, double *restrict crash,
                                                                const double *restrict keep, const int lanes)
{
    for (int l = 0; l < lanes; l++) {
        double st[RG_NSTATE], t[RG_NTRIG];
        for (int j = 0; j < RG_NSTATE; j++)
            s[j * RG_LANES + l] = st[j] = keep[j * RG_LANES + l];
        lifted[l] = keep[KEEP_LIFTED * RG_LANES + l];
        crash[l] = keep[KEEP_CRASH * RG_LANES + l];
        rg_trig(st, t);
        for (int q = 0; q < RG_NTRIG; q++)
            trig[q * RG_LANES + l] = t[q];
    }
}

/* Lanes of the single-precision kernel: two blocks side by side (one AVX-512 vector of floats). */
#define RG_LANES_F (2 * RG_LANES)

/* Rows [0, rows) of two blocks (RG_LANES doubles each) into float rows of RG_LANES_F lanes,
 * src0's first, and back (dst1 NULL: the second half is dropped). Each row is converted and
 * stored as one vector, so the loop that reads the rows loads what one store wrote (a load
 * spanning two smaller stores would wait for both to reach the cache). */
static inline __attribute__((always_inline)) void to_float2(float (*restrict dst)[RG_LANES_F], const double *src0,
                                                            const double *src1, const size_t rows)
{
    _Static_assert(RG_LANES_F == 16 && RG_LANES == 8, "two blocks of 8 doubles make a row of 16 floats");
    for (size_t j = 0; j < rows; j++) {
        v8d x, y;
        memcpy(&x, src0 + j * RG_LANES, sizeof x);
        memcpy(&y, src1 + j * RG_LANES, sizeof y);
        v8f fx = __builtin_convertvector(x, v8f), fy = __builtin_convertvector(y, v8f);
        v16f f = __builtin_shufflevector(fx, fy, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
        memcpy(dst[j], &f, sizeof f);
    }
}

static inline __attribute__((always_inline)) void to_double2(double *restrict dst0, double *restrict dst1,
                                                             const float (*restrict src)[RG_LANES_F], const size_t rows)
{
    // Plain loops: GCC vectorizes each as one widening conversion per 8 lanes (its lowering of a
    // vector-extension conversion splits it into four), loading halves of what one store wrote.
    for (size_t j = 0; j < rows; j++) {
        for (size_t l = 0; l < RG_LANES; l++)
            dst0[j * RG_LANES + l] = (double)src[j][l];
        if (dst1)
            for (size_t l = 0; l < RG_LANES; l++)
                dst1[j * RG_LANES + l] = (double)src[j][RG_LANES + l];
    }
}

/* The rows the single-precision kernel integrates, as float lanes. */
typedef struct rows_f {
    _Alignas(64) float s[RG_NSTATE][RG_LANES_F];
    float t[RG_NTRIG][RG_LANES_F];
    float lifted[RG_LANES_F], crash[RG_LANES_F];
} rows_f;

/* One integrator step of width float lanes from in into out, with the pad; small as for
 * rg_trig_sel. Returns 1 when an angle was too large: with small, for the small path (redo with
 * small = 0); without, for the next step's. */
static inline __attribute__((always_inline)) int step_rows_f(const rows_f *restrict in, rows_f *restrict out,
                                                             const float (*restrict co)[RG_LANES_F],
                                                             const float (*restrict fm)[RG_LANES_F], float h,
                                                             const int rk4, const int ground, const int small,
                                                             const int width)
{
    int32_t any = 0; // 32-bit flags, as rg_trig_sel_f's
    for (int l = 0; l < width; l++) {
        float st[RG_NSTATE], tt[RG_NTRIG], bad = 0.0f, up = in->lifted[l], cr = in->crash[l];
        rg_coef_f c = rg_coef_load_f(co[0] + l, RG_LANES_F);
        float F[3] = {fm[0][l], fm[1][l], fm[2][l]}, M[3] = {fm[3][l], fm[4][l], fm[5][l]};
        for (int j = 0; j < RG_NSTATE; j++)
            st[j] = in->s[j][l];
        for (int j = 0; j < RG_NTRIG; j++)
            tt[j] = in->t[j][l];
        if (rk4)
            rg_rk4_step_trig_f(&c, F, M, h, st, tt, small, &bad);
        else
            rg_euler_step_trig_f(&c, F, M, h, st, tt);
        if (ground)
            rg_pad_select_f(st, in->s[RG_Y][l], in->s[RG_Z][l], &up, &cr);
        rg_trig_sel_f(st, tt, small, &bad);
        for (int j = 0; j < RG_NSTATE; j++)
            out->s[j][l] = st[j];
        for (int j = 0; j < RG_NTRIG; j++)
            out->t[j][l] = tt[j];
        out->lifted[l] = up;
        out->crash[l] = cr;
        if (!small) // whether the next step can take the small path
            bad = rg_angles_small_f(st) ? 0.0f : 1.0f;
        any |= (int32_t)(bad != 0.0f);
    }
    return any != 0;
}

/* One integrator step, in float, of blocks k0 and, when pair, k0 + 1, with the pad: their rows are
 * converted to float lanes side by side (without a second block, the first one twice), integrated
 * as width lanes (RG_LANES_F; 1 for a batch of one), small angles first (redone in full when one
 * is not small), and the state, the trig rows and the flags are written back as doubles. Each
 * lane computes the same float operations wherever it sits, so the results do not depend on the
 * pairing, the width or the thread split. The trig rows on entry give the first stage's sines
 * and cosines, as in the double kernel. */
static inline __attribute__((always_inline)) void integrate_single(rg_batch *b, int k0, int pair, const int rk4,
                                                                   const int ground, const int width)
{
    // Per thread, not on the stack (a sanitizer's fake stack frames do not keep the vector
    // alignment the compiler counts on; see integrate_blocks).
    static _Thread_local rows_f in, out;
    static _Thread_local _Alignas(64) float co[CO_N][RG_LANES_F], fm[6][RG_LANES_F];
    const size_t o0 = (size_t)k0 * RG_LANES, o1 = o0 + RG_LANES;
    if (width == 1) { // a batch of one: its lane only
        for (int j = 0; j < RG_NSTATE; j++)
            in.s[j][0] = (float)b->s[(size_t)j * RG_LANES];
        for (int j = 0; j < RG_NTRIG; j++)
            in.t[j][0] = (float)b->trig[(size_t)j * RG_LANES];
        for (int j = 0; j < CO_N; j++)
            co[j][0] = (float)b->co[(size_t)j * RG_LANES];
        for (int j = 0; j < 6; j++)
            fm[j][0] = (float)b->fm[(size_t)j * RG_LANES];
        in.lifted[0] = (float)b->lifted[0];
        in.crash[0] = (float)b->crash[0];
    } else {
        // Without a second block, the first one twice: its copy's lanes compute what it does
        // (finite, like every padding lane) and are dropped on the way back.
        const size_t p1 = pair ? o1 : o0;
        to_float2(in.s, b->s + o0 * RG_NSTATE, b->s + p1 * RG_NSTATE, RG_NSTATE);
        to_float2(in.t, b->trig + o0 * RG_NTRIG, b->trig + p1 * RG_NTRIG, RG_NTRIG);
        to_float2(co, b->co + o0 * CO_N, b->co + p1 * CO_N, CO_N);
        to_float2(fm, b->fm + o0 * 6, b->fm + p1 * 6, 6);
        to_float2(&in.lifted, b->lifted + o0, b->lifted + p1, 1);
        to_float2(&in.crash, b->crash + o0, b->crash + p1, 1);
    }
    const float h = (float)b->h;
    // Small angles first, unless a block ended its last step with a large one (as in double mode).
    int large = b->large[k0] || (pair && b->large[k0 + 1]);
    if (!rk4 || large || step_rows_f(&in, &out, co, fm, h, rk4, ground, 1, width))
        large = step_rows_f(&in, &out, co, fm, h, rk4, ground, 0, width);
    b->large[k0] = (uint8_t)large;
    if (pair)
        b->large[k0 + 1] = (uint8_t)large;
    if (width == 1) {
        for (int j = 0; j < RG_NSTATE; j++)
            b->s[(size_t)j * RG_LANES] = (double)out.s[j][0];
        for (int j = 0; j < RG_NTRIG; j++)
            b->trig[(size_t)j * RG_LANES] = (double)out.t[j][0];
        b->lifted[0] = (double)out.lifted[0];
        b->crash[0] = (double)out.crash[0];
        return;
    }
    to_double2(b->s + o0 * RG_NSTATE, pair ? b->s + o1 * RG_NSTATE : NULL, out.s, RG_NSTATE);
    to_double2(b->trig + o0 * RG_NTRIG, pair ? b->trig + o1 * RG_NTRIG : NULL, out.t, RG_NTRIG);
    to_double2(b->lifted + o0, pair ? b->lifted + o1 : NULL, &out.lifted, 1);
    to_double2(b->crash + o0, pair ? b->crash + o1 : NULL, &out.crash, 1);
}

static inline __attribute__((always_inline)) void integrate_blocks(rg_batch *b, int blo, int bhi, const int rk4,
                                                                   const int ground, const int lanes, const int single)
{
    if (single) {
        for (int k = blo; k < bhi; k += 2)
            integrate_single(b, k, bhi - k >= 2, rk4, ground, lanes == 1 ? 1 : RG_LANES_F);
        return;
    }
    for (int k = blo; k < bhi; k++) {
        double *s = b->s + (size_t)k * RG_NSTATE * RG_LANES, *trig = b->trig + (size_t)k * RG_NTRIG * RG_LANES;
        double *lifted = b->lifted + (size_t)k * RG_LANES, *crash = b->crash + (size_t)k * RG_LANES;
        const double *co = b->co + (size_t)k * CO_N * RG_LANES, *fm = b->fm + (size_t)k * 6 * RG_LANES;
        // Small angles first (the common case), redone in full when one is not small; a block
        // that ended its last step with a large angle goes the full way at once.
        // The block as it was, to redo in full: per thread, not on the stack (a sanitizer's fake
        // stack frames do not keep the vector alignment the compiler counts on).
        static _Thread_local double keep[KEEP_ROWS * RG_LANES];
        if (rk4 && !b->large[k]) {
            copy_rows(keep, s, RG_NSTATE);
            copy_rows(keep + (size_t)KEEP_LIFTED * RG_LANES, lifted, 1);
            copy_rows(keep + (size_t)KEEP_CRASH * RG_LANES, crash, 1);
            if (!integrate_block(s, trig, co, fm, lifted, crash, b->h, rk4, ground, 1, lanes))
                continue;
            b->large[k] = 1;
            restore_block(s, trig, lifted, crash, keep, lanes);
        }
        int large = integrate_block(s, trig, co, fm, lifted, crash, b->h, rk4, ground, 0, lanes);
        b->large[k] = (uint8_t)large;
    }
}

#endif
