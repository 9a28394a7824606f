/* rg_simulate_batch: rg_simulate for many rockets at once, flown side by side in the blocks of
 * the batch kernel (kernel.h) and ended one by one as rg_simulate ends each, with its numbers.
 *
 * A flight in which anything stops being finite is flown again by rg_simulate itself, whose
 * result it takes; the batch only has to notice every such flight. rg_simulate checks each row's
 * derivative before it steps; the kernel computes that derivative too, as the first stage of the
 * next step, but does not report it. When it is not finite, the next step's state is not finite
 * either (the stage enters every later stage and the sum with a positive weight: inf stays inf or
 * turns NaN), unless the pad rewrites the state. So the derivative is checked here only on the
 * rows where no step follows or the pad may hide it: the last row, and the rows on the pad. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "batch.h"
#include "rhs.h"
#include "rocketgym/error.h"
#include "rocketgym/sim.h"
#include "sim_internal.h"

/* Flights per batch: their rows stay in the core's caches. */
#define GROUP 256

#define ROW RG_AT

typedef struct group {
    rg_batch b;
    const rg_params *p;     // the group's rockets
    const rg_sim_opts *o;   // and how they fly
    rg_sim_result *out;     // and their results
    int m;                  // flights in the group
    double *hit;            // the state a crash substep left, per flight (RG_NSTATE each)
    double max[GROUP];      // m, largest X over the rows so far
    double c0[GROUP];       // cos theta of the last row
    double live[GROUP];     // 1 while the flight runs, else 0
    uint8_t crashed[GROUP]; // 1 when this step's crash left its state in hit
    int nlive;
} group;

static void state_of(const double *rows, int i, double *st)
{
    for (int j = 0; j < RG_NSTATE; j++)
        st[j] = ROW(rows, RG_NSTATE, j, i);
}

static int all_finite(const double *s)
{
    for (int j = 0; j < RG_NSTATE; j++)
        if (!isfinite(s[j]))
            return 0;
    return 1;
}

/* Whether rg_simulate's check of the row with state s passes: its derivative is finite. */
static int derivative_finite(const rg_params *p, const double *s)
{
    rg_coef c;
    double F[3], M[3], ds[RG_NSTATE];
    rg_coef_init(&c, p);
    rg_wrench(p, p->always_on, F, M);
    double air[AIR_N];
    const double *a = rg_params_air(p) ? air : NULL;
    if (a)
        rg_air_rows(p, air);
    rg_rhs(&c, F, M, s, ds, a);
    return all_finite(ds);
}

/* derivative_finite for flight i in its own state st (that of its rows): from its rows, which
 * hold the same coefficients and wrench and, the kernel keeps them so, rg_trig of st. */
static int rows_derivative_finite(const group *g, int i, const double *st)
{
    const rg_batch *b = &g->b;
    rg_coef c = rg_coef_load(&ROW(b->co, CO_N, 0, i), RG_LANES);
    double F[3], M[3], t[RG_NTRIG], ds[RG_NSTATE];
    for (int k = 0; k < 3; k++) {
        F[k] = ROW(b->fm, 6, k, i);
        M[k] = ROW(b->fm, 6, 3 + k, i);
    }
    for (int k = 0; k < RG_NTRIG; k++)
        t[k] = ROW(b->trig, RG_NTRIG, k, i);
    double a[AIR_N];
    for (int k = 0; b->air_on && k < AIR_N; k++)
        a[k] = ROW(b->air, AIR_N, k, i);
    rg_rhs_trig(&c, F, M, st, t, ds, a, b->air_on);
    return all_finite(ds);
}

/* Lane i flies a rocket at rest at the origin with no engine (finite, small angles) once its
 * flight ended, so it never slows its block down. */
static void park(group *g, int i)
{
    rg_batch *b = &g->b;
    for (int j = 0; j < RG_NSTATE; j++)
        ROW(b->s, RG_NSTATE, j, i) = 0.0;
    for (int k = 0; k < RG_NTRIG; k++)
        ROW(b->trig, RG_NTRIG, k, i) = (k & 1) ? 1.0 : 0.0; // sin 0, cos 0
    for (int k = 0; k < 6; k++)
        ROW(b->fm, 6, k, i) = 0.0;
    b->lifted[i] = 1.0;
    b->crash[i] = 0.0;
}

static void end_flight(group *g, int i, const double *st, int64_t steps, int event, double t)
{
    rg_sim_result *r = &g->out[i];
    r->steps = steps;
    r->max_altitude = g->max[i];
    memcpy(r->final_state, st, sizeof r->final_state);
    r->failure = event;
    r->end_time = t;
    g->live[i] = 0.0;
    g->nlive--;
    park(g, i);
}

/* Flight i, in which something stopped being finite, flown again by rg_simulate. */
static void fly_alone(group *g, int i)
{
    rg_simulate(&g->p[i], g->o, NULL, NULL, NULL, &g->out[i]); // the options were checked
    g->live[i] = 0.0;
    g->nlive--;
    park(g, i);
}

/* Row k of live flight i, in state st (own: that of its rows), after a step that set event (0 if
 * none), as rg_simulate reads it: the check of its derivative (where it can decide), the max, the
 * end. */
static void take_row(group *g, int i, const double *st, int own, int64_t k, int64_t n, int event, double dt)
{
    const int last = event || k == n, held = g->b.ground && g->b.lifted[i] == 0.0;
    if ((last || held) && !(own ? rows_derivative_finite(g, i, st) : derivative_finite(&g->p[i], st))) {
        fly_alone(g, i);
        return;
    }
    if (st[RG_X] > g->max[i])
        g->max[i] = st[RG_X];
    if (last)
        end_flight(g, i, st, k, event, (double)k * dt);
}

/* Live flight i after step k -> k + 1, one lane at a time: any case. */
static void after_step(group *g, int i, int64_t k, int64_t n, double dt)
{
    double st[RG_NSTATE];
    if (g->crashed[i])
        memcpy(st, g->hit + (size_t)i * RG_NSTATE, sizeof st);
    else
        state_of(g->b.s, i, st);
    if (!all_finite(st)) { // the state, or the derivative of the row before it
        fly_alone(g, i);
        return;
    }
    double c1 = ROW(g->b.trig, RG_NTRIG, RG_T_CTH, i);
    int event = g->crashed[i] || g->b.crash[i] != 0.0 ? RG_FAILURE_CRASH
                : rg_gimbal_lock(st, g->c0[i], c1)    ? RG_FAILURE_GIMBAL
                                                      : RG_FAILURE_NONE;
    g->c0[i] = c1;
    take_row(g, i, st, !g->crashed[i], k + 1, n, event, dt);
}

/* a when keep, else b, by masking bits: a select the compiler keeps branch-free. */
static inline double select_bits(int64_t keep, double a, double b)
{
    uint64_t ab, bb, m = (uint64_t)0 - (uint64_t)(keep != 0);
    memcpy(&ab, &a, sizeof ab);
    memcpy(&bb, &b, sizeof bb);
    ab = (ab & m) | (bb & ~m);
    memcpy(&a, &ab, sizeof a);
    return a;
}

/* The common case of block blk's live flights after a step (finite, no event, not the last row,
 * off the pad), in one branch-free pass over the lanes: takes the row, and marks in odd the
 * lanes after_step must see. */
static inline __attribute__((always_inline)) void common_rows(const double *restrict s, const double *restrict trig,
                                                              const double *restrict lifted,
                                                              const double *restrict crash, const double *restrict live,
                                                              double *restrict max, double *restrict c0,
                                                              int64_t *restrict odd, int64_t ground, int64_t last)
{
    for (int l = 0; l < RG_LANES; l++) {
        // A sum that is finite has finite terms (an inf or a NaN term makes it inf or NaN); one that
        // overflows only sends the lane to after_step, which checks term by term.
        double sum = 0.0;
        for (int j = 0; j < RG_NSTATE; j++)
            sum += s[j * RG_LANES + l];
        int64_t fin = (sum - sum) == 0.0;
        double c1 = trig[RG_T_CTH * RG_LANES + l], x = s[RG_X * RG_LANES + l], m0 = max[l], c = c0[l];
        int64_t planar = (s[RG_DPSI * RG_LANES + l] == 0.0) & (s[RG_DPHI * RG_LANES + l] == 0.0);
        int64_t gimbal = (planar ^ 1) & ((fabs(c1) < RG_GIMBAL_COS) | ((c1 > 0.0) ^ (c > 0.0)));
        int64_t o = (fin ^ 1) | gimbal | (crash[l] != 0.0) | (ground & (lifted[l] == 0.0)) | last | (live[l] == 0.0);
        odd[l] = o;
        max[l] = select_bits(o | (x <= m0) | (x != x), m0, x);
        c0[l] = select_bits(o, c, c1);
    }
}

/* Live flights of block blk after step k -> k + 1: common_rows, then after_step for the rest. */
static inline __attribute__((always_inline)) void after_step_block(group *g, int blk, int64_t k, int64_t n, double dt)
{
    const rg_batch *b = &g->b;
    size_t o = (size_t)blk * RG_LANES;
    int64_t odd[RG_LANES];
    common_rows(b->s + o * RG_NSTATE, b->trig + o * RG_NTRIG, b->lifted + o, b->crash + o, g->live + o, g->max + o,
                g->c0 + o, odd, b->ground, k + 1 == n);
    for (int l = 0; l < RG_LANES; l++)
        if (odd[l] && g->live[o + (size_t)l] != 0.0)
            after_step(g, blk * RG_LANES + l, k, n, dt);
}

/* One step of every live flight: the substeps over the blocks that hold one, each flight stopped
 * at a crash as rg_simulate stops it (its state kept in hit; the lane itself flies on). */
static void step(group *g)
{
    rg_batch *b = &g->b;
    const int blocks = (g->m + RG_LANES - 1) / RG_LANES;
    int run[GROUP / RG_LANES];
    for (int k = 0; k < blocks; k++) {
        run[k] = 0;
        for (int l = 0; l < RG_LANES; l++)
            run[k] |= g->live[k * RG_LANES + l] != 0.0;
    }
    const int stops = b->ground && b->substeps > 1; // a crash can stop a step before its end
    if (stops)
        memset(g->crashed, 0, sizeof g->crashed);
    for (int j = 0; j < b->substeps; j++) {
        for (int k0 = 0; k0 < blocks;) { // runs of blocks with a live flight
            if (!run[k0]) {
                k0++;
                continue;
            }
            int k1 = k0;
            while (k1 < blocks && run[k1])
                k1++;
            rg_batch_substep(b, k0 * RG_LANES, k1 * RG_LANES < g->m ? k1 * RG_LANES : g->m);
            k0 = k1;
        }
        if (stops)
            for (int i = 0; i < g->m; i++)
                if (g->live[i] != 0.0 && !g->crashed[i] && b->crash[i] != 0.0) {
                    g->crashed[i] = 1;
                    state_of(b->s, i, g->hit + (size_t)i * RG_NSTATE);
                }
    }
}

/* Flies the group to its end. Cloned per instruction set, so the passes over the lanes run as
 * wide as the kernel (each lane's arithmetic is the same whichever clone runs). */
__attribute__((target_clones("avx512f", "avx2", "default"))) static void fly_group(group *g, const rg_sim_opts *o)
{
    rg_batch *b = &g->b;
    const int64_t n = lround(o->duration / o->dt);
    g->o = o;
    g->nlive = g->m;
    for (int i = 0; i < g->m; i++) {
        double st[RG_NSTATE];
        rg_batch_load(b, i, &g->p[i]);
        memset(&g->out[i], 0, sizeof g->out[i]);
        g->live[i] = 1.0;
        g->max[i] = g->p[i].initial[RG_X];
        g->c0[i] = ROW(b->trig, RG_NTRIG, RG_T_CTH, i);
        state_of(b->s, i, st);
        take_row(g, i, st, 1, 0, n, RG_FAILURE_NONE, o->dt);
    }
    for (int i = g->m; i < b->stride; i++) { // the last block's spare lanes
        g->live[i] = g->max[i] = g->c0[i] = 0.0;
        park(g, i);
    }
    for (int64_t k = 0; g->nlive > 0; k++) {
        step(g);
        for (int blk = 0; blk < (g->m + RG_LANES - 1) / RG_LANES; blk++)
            after_step_block(g, blk, k, n, o->dt);
    }
}

int rg_simulate_batch(const rg_params *p, int64_t n, const rg_sim_opts *o, rg_sim_result *out)
{
    if (n < 0 || (n > 0 && (!p || !out)) || !rg_sim_opts_ok(o))
        return RG_EINVAL;
    if (n == 0)
        return RG_OK;
    // The batch flies all in air or all in a vacuum: a mixed array flies one by one.
    for (int64_t i = 1; i < n; i++)
        if (rg_params_air(&p[i]) != rg_params_air(&p[0])) {
            for (int64_t j = 0; j < n; j++) {
                int rc = rg_simulate(&p[j], o, NULL, NULL, NULL, &out[j]);
                if (rc)
                    return rc;
            }
            return RG_OK;
        }
    group *g = malloc(sizeof *g); // fly_group sets the per-flight rows
    if (!g)
        return RG_ENOMEM;
    memset(g->crashed, 0, sizeof g->crashed);
    int width = n < GROUP ? (int)n : GROUP;
    int rc = rg_batch_init_flights(&g->b, width, o->dt, o->substeps, o->integrator, o->ground);
    g->b.air_on = rg_params_air(&p[0]);
    g->hit = rc ? NULL : malloc((size_t)g->b.stride * RG_NSTATE * sizeof *g->hit);
    if (!rc && !g->hit)
        rc = RG_ENOMEM;
    for (int64_t i0 = 0; !rc && i0 < n; i0 += GROUP) {
        g->p = p + i0;
        g->out = out + i0;
        g->m = n - i0 < GROUP ? (int)(n - i0) : GROUP;
        fly_group(g, o);
    }
    if (g->b.s)
        rg_batch_free(&g->b);
    free(g->hit);
    free(g);
    return rc;
}
