/* Internal: the observation pass (kernel.h): the elements of the rows transposed into each
 * environment's observation, eight columns at a time in registers. */
#ifndef RG_OBSERVE_H
#define RG_OBSERVE_H

#include <string.h>

#include "batch.h"
#include "kernel.h"

/* Transposes an 8 x 8 block of floats in registers (unpack, shuffle, then swap the 128-bit halves).
 * __builtin_shufflevector: GCC (12 on) and clang both have it. */
static inline __attribute__((always_inline)) void transpose8(const v8f in[8], v8f out[8])
{
    v8f t[8], u[8];
#pragma GCC unroll 8
    for (int k = 0; k < 8; k += 2) {
        t[k] = __builtin_shufflevector(in[k], in[k + 1], 0, 8, 1, 9, 4, 12, 5, 13);
        t[k + 1] = __builtin_shufflevector(in[k], in[k + 1], 2, 10, 3, 11, 6, 14, 7, 15);
    }
#pragma GCC unroll 8
    for (int k = 0; k < 8; k += 4) {
        u[k] = __builtin_shufflevector(t[k], t[k + 2], 0, 1, 8, 9, 4, 5, 12, 13);
        u[k + 1] = __builtin_shufflevector(t[k], t[k + 2], 2, 3, 10, 11, 6, 7, 14, 15);
        u[k + 2] = __builtin_shufflevector(t[k + 1], t[k + 3], 0, 1, 8, 9, 4, 5, 12, 13);
        u[k + 3] = __builtin_shufflevector(t[k + 1], t[k + 3], 2, 3, 10, 11, 6, 7, 14, 15);
    }
#pragma GCC unroll 8
    for (int k = 0; k < 4; k++) {
        out[k] = __builtin_shufflevector(u[k], u[k + 4], 0, 1, 2, 3, 8, 9, 10, 11);
        out[k + 4] = __builtin_shufflevector(u[k], u[k + 4], 4, 5, 6, 7, 12, 13, 14, 15);
    }
}

/* Writes observation elements [j0, j0 + 8) of block k's eight environments from its obd (wide)
 * or obf rows. */
static inline __attribute__((always_inline)) void obs_columns(const rg_batch *b, int k, int j0, float *obs,
                                                              const int wide)
{
    const size_t row0 = ((size_t)k * RG_OBF_ROWS + (size_t)j0) * RG_LANES;
    const size_t size = (size_t)b->obs_size; // read once: the stores could alias b
    v8f in[8], out[8];
#pragma GCC unroll 8
    for (int j = 0; j < 8; j++) {
        if (wide) { // one conversion of a 512-bit row
            v8d x;
            memcpy(&x, b->obd + row0 + (size_t)j * RG_LANES, sizeof x);
            in[j] = __builtin_convertvector(x, v8f);
        } else {
            memcpy(&in[j], b->obf + row0 + (size_t)j * RG_LANES, sizeof in[j]);
        }
    }
    transpose8(in, out);
#pragma GCC unroll 8
    for (int l = 0; l < 8; l++)
        memcpy(obs + ((size_t)k * RG_LANES + (size_t)l) * size + (size_t)j0, &out[l], sizeof out[l]);
}

/* Writes the observation elements that come from the rows (the first RG_OBF_ROWS) of the
 * environments [lo, hi): a full block by transposing its rows in registers (the last columns
 * [RG_OBF_ROWS - 8, RG_OBF_ROWS) overlap the ones before, with the same values), another lane by
 * lane. */
static inline __attribute__((always_inline)) void write_obs_rows(const rg_batch *b, int lo, int hi, float *obs,
                                                                 const int wide)
{
    _Static_assert(RG_LANES == 8 && RG_OBF_ROWS >= 16 && RG_OBF_ROWS <= 24, "three 8-column transpositions");
    for (int i = lo; i < hi;) {
        if (i % RG_LANES == 0 && hi - i >= RG_LANES) {
            obs_columns(b, i / RG_LANES, 0, obs, wide);
            obs_columns(b, i / RG_LANES, 8, obs, wide);
            obs_columns(b, i / RG_LANES, RG_OBF_ROWS - 8, obs, wide);
            i += RG_LANES;
            continue;
        }
        size_t at = (size_t)i / RG_LANES * RG_OBF_ROWS * RG_LANES + (size_t)i % RG_LANES;
        float *o = obs + (size_t)i * (size_t)b->obs_size;
        for (int j = 0; j < RG_OBF_ROWS; j++)
            o[j] = wide ? (float)b->obd[at + (size_t)j * RG_LANES] : b->obf[at + (size_t)j * RG_LANES];
        i++;
    }
}

#endif
