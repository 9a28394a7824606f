/* Internal: the integration pass (kernel.h): substeps of the blocks' states under their fm rows,
 * with the pad, in double or in single precision. */
#ifndef RG_INTEGRATE_H
#define RG_INTEGRATE_H

#include <stdint.h>
#include <string.h>

#include "batch.h"
#include "kernel.h"
#include "rhs.h"

/* Lanes of the single-precision kernel: two blocks side by side (one AVX-512 vector of floats). */
#define RG_LANES_F (2 * RG_LANES)

/* Rows of a block kept before its small-angle pass: the state, lifted, crash. */
enum { KEEP_LIFTED = RG_NSTATE, KEEP_CRASH, KEEP_ROWS };

/* step_lanes (double, RG_LANES lanes a row) and step_lanes_f (float, RG_LANES_F). */
#define RG_REAL double
#define RG_K(x) x
#define RG_FN(name) name
#define RG_COEF rg_coef
#define RG_FLAG int64_t
#define RG_W RG_LANES
#include "integrate_lanes.h" // which undefines them
#define RG_REAL float
#define RG_K(x) x##f
#define RG_FN(name) name##_f
#define RG_COEF rg_coef_f
#define RG_FLAG int32_t
#define RG_W RG_LANES_F
#include "integrate_lanes.h"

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
    float co[CO_N][RG_LANES_F], fm[6][RG_LANES_F];
    float air[AIR_N][RG_LANES_F];
} rows_f;

/* Blocks k0 and, when pair, k0 + 1 into float lanes side by side, width of them (RG_LANES_F; 1
 * for a batch of one). */
static inline __attribute__((always_inline)) void rows_to_float(const rg_batch *b, int k0, int pair, rows_f *f,
                                                                const int width, const int air)
{
    if (width == 1) { // a batch of one: its lane only
        for (int j = 0; j < RG_NSTATE; j++)
            f->s[j][0] = (float)b->s[(size_t)j * RG_LANES];
        for (int j = 0; j < RG_NTRIG; j++)
            f->t[j][0] = (float)b->trig[(size_t)j * RG_LANES];
        for (int j = 0; j < CO_N; j++)
            f->co[j][0] = (float)b->co[(size_t)j * RG_LANES];
        for (int j = 0; j < 6; j++)
            f->fm[j][0] = (float)b->fm[(size_t)j * RG_LANES];
        for (int j = 0; air && j < AIR_N; j++)
            f->air[j][0] = (float)b->air[(size_t)j * RG_LANES];
        f->lifted[0] = (float)b->lifted[0];
        f->crash[0] = (float)b->crash[0];
        return;
    }
    // Without a second block, the first one twice: its copy's lanes compute what it does
    // (finite, like every padding lane) and are dropped on the way back.
    const size_t o0 = (size_t)k0 * RG_LANES, p1 = pair ? o0 + RG_LANES : o0;
    to_float2(f->s, b->s + o0 * RG_NSTATE, b->s + p1 * RG_NSTATE, RG_NSTATE);
    to_float2(f->t, b->trig + o0 * RG_NTRIG, b->trig + p1 * RG_NTRIG, RG_NTRIG);
    to_float2(f->co, b->co + o0 * CO_N, b->co + p1 * CO_N, CO_N);
    to_float2(f->fm, b->fm + o0 * 6, b->fm + p1 * 6, 6);
    if (air)
        to_float2(f->air, b->air + o0 * AIR_N, b->air + p1 * AIR_N, AIR_N);
    to_float2(&f->lifted, b->lifted + o0, b->lifted + p1, 1);
    to_float2(&f->crash, b->crash + o0, b->crash + p1, 1);
}

/* f's rows for step_lanes_f (as block_step_rows). */
static inline __attribute__((always_inline)) step_rows_f float_step_rows(rows_f *f)
{
    const step_rows_f r = {f->s[0], f->t[0], f->lifted, f->crash, f->co[0], f->fm[0], f->air[0]};
    return r;
}

/* One integrator step, in float, of blocks k0 and, when pair, k0 + 1, with the pad: their rows are
 * converted to float lanes side by side (without a second block, the first one twice), integrated
 * as width lanes (RG_LANES_F; 1 for a batch of one), small angles first (redone in full when one
 * is not small: from the rows again), and the state, the trig rows and the flags are written back
 * as doubles. Each
 * lane computes the same float operations wherever it sits, so the results do not depend on the
 * pairing, the width or the thread split. The trig rows on entry give the first stage's sines
 * and cosines, as in the double kernel. */
static inline __attribute__((always_inline)) void integrate_single(rg_batch *b, int k0, int pair, const int rk4,
                                                                   const int ground, const int width, const int air)
{
    // Per thread, not on the stack (a sanitizer's fake stack frames do not keep the vector
    // alignment the compiler counts on; see integrate_blocks).
    static _Thread_local rows_f f;
    rows_to_float(b, k0, pair, &f, width, air);
    const float h = (float)b->h;
    // Small angles first, unless a block ended its last step with a large one (as in double mode).
    int large = b->large[k0] || (pair && b->large[k0 + 1]);
    if (!rk4 || large || step_lanes_f(float_step_rows(&f), h, rk4, ground, 1, width, air)) {
        if (rk4 && !large) // the small path failed: again from the rows, which it left unchanged
            rows_to_float(b, k0, pair, &f, width, air);
        large = step_lanes_f(float_step_rows(&f), h, rk4, ground, 0, width, air);
    }
    b->large[k0] = (uint8_t)large;
    if (pair)
        b->large[k0 + 1] = (uint8_t)large;
    if (width == 1) {
        for (int j = 0; j < RG_NSTATE; j++)
            b->s[(size_t)j * RG_LANES] = (double)f.s[j][0];
        for (int j = 0; j < RG_NTRIG; j++)
            b->trig[(size_t)j * RG_LANES] = (double)f.t[j][0];
        b->lifted[0] = (double)f.lifted[0];
        b->crash[0] = (double)f.crash[0];
        return;
    }
    const size_t o0 = (size_t)k0 * RG_LANES, o1 = o0 + RG_LANES;
    to_double2(b->s + o0 * RG_NSTATE, pair ? b->s + o1 * RG_NSTATE : NULL, f.s, RG_NSTATE);
    to_double2(b->trig + o0 * RG_NTRIG, pair ? b->trig + o1 * RG_NTRIG : NULL, f.t, RG_NTRIG);
    to_double2(b->lifted + o0, pair ? b->lifted + o1 : NULL, &f.lifted, 1);
    to_double2(b->crash + o0, pair ? b->crash + o1 : NULL, &f.crash, 1);
}

/* Block k's rows for step_lanes (a value made at each call: restrict holds within step_lanes,
 * while the rows are reached by other pointers around it). */
static inline __attribute__((always_inline)) step_rows block_step_rows(const rg_batch *b, int k)
{
    const size_t o = (size_t)k * RG_LANES;
    const step_rows r = {b->s + o * RG_NSTATE, b->trig + o * RG_NTRIG, b->lifted + o,     b->crash + o,
                         b->co + o * CO_N,     b->fm + o * 6,          b->air + o * AIR_N};
    return r;
}

static inline __attribute__((always_inline)) void integrate_blocks(rg_batch *b, int blo, int bhi, const int rk4,
                                                                   const int ground, const int lanes, const int single,
                                                                   const int air)
{
    if (single) {
        for (int k = blo; k < bhi; k += 2)
            integrate_single(b, k, bhi - k >= 2, rk4, ground, lanes == 1 ? 1 : RG_LANES_F, air);
        return;
    }
    for (int k = blo; k < bhi; k++) {
        double *s = b->s + (size_t)k * RG_NSTATE * RG_LANES, *trig = b->trig + (size_t)k * RG_NTRIG * RG_LANES;
        double *lifted = b->lifted + (size_t)k * RG_LANES, *crash = b->crash + (size_t)k * RG_LANES;
        // Small angles first (the common case), redone in full when one is not small; a block
        // that ended its last step with a large angle goes the full way at once.
        // The block as it was, to redo in full: per thread, not on the stack (a sanitizer's fake
        // stack frames do not keep the vector alignment the compiler counts on).
        static _Thread_local double keep[KEEP_ROWS * RG_LANES];
        if (rk4 && !b->large[k]) {
            copy_rows(keep, s, RG_NSTATE);
            copy_rows(keep + (size_t)KEEP_LIFTED * RG_LANES, lifted, 1);
            copy_rows(keep + (size_t)KEEP_CRASH * RG_LANES, crash, 1);
            if (!step_lanes(block_step_rows(b, k), b->h, rk4, ground, 1, lanes, air))
                continue;
            b->large[k] = 1;
            restore_block(s, trig, lifted, crash, keep, lanes);
        }
        int large = step_lanes(block_step_rows(b, k), b->h, rk4, ground, 0, lanes, air);
        b->large[k] = (uint8_t)large;
    }
}

#endif
