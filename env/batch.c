#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "batch.h"
#include "rhs.h"
#include "rocketgym/error.h"

#define AT RG_AT
#define S_(k, i) AT(b->s, RG_NSTATE, k, i)
#define CO_(k, i) AT(b->co, CO_N, k, i)
#define FM_(k, i) AT(b->fm, 6, k, i)
#define AUX_(k, i) AT(b->aux, AUX_N, k, i)
#define TRIG_(k, i) AT(b->trig, RG_NTRIG, k, i)

/* Returns n zeroed doubles on a cache line of their own (a row of a block is one line, so no
 * vector load or store of a row spans two), or NULL. */
static double *alloc_block_rows(size_t n)
{
    _Static_assert(RG_LANES * sizeof(double) == 64, "a row of a block is one 64-byte line");
    double *p = aligned_alloc(64, n * sizeof(double)); // n is a multiple of RG_LANES
    if (p)
        memset(p, 0, n * sizeof(double));
    return p;
}

/* Allocates the blocked rows of n environments (b->n, b->stride) and, when with_lanes, their
 * episode records; padding lanes hold a harmless rocket at rest. Returns 0 or RG_ENOMEM. */
static int alloc_rows(rg_batch *b, int n, int with_lanes)
{
    b->n = n;
    b->stride = (n + RG_LANES - 1) / RG_LANES * RG_LANES;
    size_t row = (size_t)b->stride;
    size_t doubles = row * (RG_NSTATE + CO_N + 6 + 2 + AUX_N + RG_NTRIG + 10);
    double *all = alloc_block_rows(doubles);
    b->obd = alloc_block_rows(row * RG_OBF_ROWS);
    b->obf = (float *)b->obd; // the same rows as floats (the 256-bit variants)
    b->large = calloc(row / RG_LANES, 1);
    b->done = calloc(row, 1);
    b->fired = calloc(row, sizeof *b->fired);
    b->lanes = with_lanes ? calloc((size_t)n, sizeof *b->lanes) : NULL;
    if (!all || !b->obd || !b->large || !b->done || !b->fired || (with_lanes && !b->lanes)) {
        free(all);
        free(b->obd);
        free(b->large);
        free(b->done);
        free(b->fired);
        free(b->lanes);
        b->obd = NULL;
        b->obf = NULL;
        b->large = NULL;
        b->done = NULL;
        b->fired = NULL;
        b->lanes = NULL;
        return RG_ENOMEM;
    }
    b->s = all;
    b->co = b->s + RG_NSTATE * row;
    b->fm = b->co + CO_N * row;
    b->lifted = b->fm + 6 * row;
    b->crash = b->lifted + row;
    b->aux = b->crash + row;
    b->trig = b->aux + AUX_N * row;
    b->lim = b->trig + RG_NTRIG * row;
    b->xprev = b->lim + row;
    b->fail = b->xprev + row;
    b->steps = b->fail + row;
    b->hsteps = b->steps + row;
    b->ret = b->hsteps + row;
    b->max_alt = b->ret + row;
    b->nfired = b->max_alt + row;
    b->ended = b->nfired + row;
    b->reward = b->ended + row;
    // Padding lanes hold a harmless rocket at rest (angles 0) so the vector loops never see 0/0.
    for (int i = 0; i < b->stride; i++) {
        for (int k = 0; k < CO_N; k++)
            CO_(k, i) = 1.0;
        TRIG_(RG_T_CPS, i) = TRIG_(RG_T_CTH, i) = TRIG_(RG_T_CPH, i) = 1.0;
    }
    return RG_OK;
}

/* Returns the engines action fires, always-on ones (the mask always) included, no budgets applied. */
static uint32_t action_mask(const rg_batch *b, uint32_t always, int32_t action)
{
    uint32_t mask = always;
    for (int k = 0; k < b->bits; k++)
        if ((action >> k) & 1)
            mask |= 1u << b->engine_of_bit[k];
    return mask;
}

/* Plans tabulate_wrench for a small action space (b->mtab, b->wadd). An action whose highest
 * engine is one it chose extends the action without that engine by one addition, which is the
 * last addition of sum_wrench's ascending order too, so the table is the same bit for bit. */
static void plan_wrench(rg_batch *b, uint32_t always)
{
    if (b->bits > RG_WTAB_BITS)
        return;
    b->mtab[0] = action_mask(b, always, 0);
    b->wadd[0] = -1;
    for (int32_t a = 1; a < (1 << b->bits); a++) {
        int top = 31 - __builtin_clz((unsigned)a);
        int e = b->engine_of_bit[top];
        uint32_t rest = b->mtab[a & ~(1 << top)], mask = b->mtab[a] = rest | (1u << e); // = action_mask(a)
        b->wadd[a] = !((rest >> e) & 1u) && (mask >> e) == 1u ? e : -1;
    }
}

int rg_batch_init(rg_batch *b, const rg_model *m, int n)
{
    memset(b, 0, sizeof *b);
    if (!m || n < 1)
        return RG_EINVAL;
    b->m = m;
    b->obs_size = rg_obs_size(m);
    b->bits = rg_action_bits(m);
    for (int k = 0; k < b->bits; k++) {
        b->engine_of_bit[k] = rg_action_engine(m, k);
        if (rg_model_engine_has_budget(m, b->engine_of_bit[k]))
            b->budget_bit[b->n_budget++] = k;
    }
    uint32_t always = 0;
    for (int e = 0; e < rg_model_engine_count(m); e++)
        always |= rg_model_engine_always_on(m, e) ? 1u << e : 0u;
    plan_wrench(b, always);
    b->dt = rg_model_dt(m);
    b->substeps = rg_model_substeps(m);
    b->h = b->dt / b->substeps;
    b->integrator = rg_model_integrator(m);
    b->precision = rg_model_precision(m);
    b->ground = rg_model_ground(m);
    b->fail_mode = rg_model_failure(m, &b->penalty, &b->thruster_cost);
    b->max_steps = INT32_MAX;
    return alloc_rows(b, n, 1);
}

int rg_batch_init_flights(rg_batch *b, int n, double dt, int substeps, int integrator, int ground)
{
    memset(b, 0, sizeof *b);
    if (n < 1 || substeps < 1)
        return RG_EINVAL;
    b->dt = dt;
    b->substeps = substeps;
    b->h = dt / substeps;
    b->integrator = integrator;
    b->ground = ground;
    b->max_steps = INT32_MAX;
    return alloc_rows(b, n, 0);
}

void rg_batch_free(rg_batch *b)
{
    free(b->s);
    free(b->obd);
    free(b->large);
    free(b->done);
    free(b->fired);
    free(b->lanes);
    memset(b, 0, sizeof *b);
}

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

static void write_obs(const rg_batch *b, int i, float *o)
{
    const rg_lane *L = &b->lanes[i];
    for (int j = 0; j < RG_NSTATE; j++)
        o[j] = finite_or_zero(S_(j, i));
    o[12] = (float)(1.0 - (double)L->steps / (double)L->horizon_steps);
    for (int k = 1; k < AUX_N; k++)
        o[12 + k] = finite_or_zero(AUX_(k, i));
    for (int k = 0; k < b->n_budget; k++) {
        int e = b->engine_of_bit[b->budget_bit[k]];
        o[12 + AUX_N + k] = (float)(L->budget_left[e] / L->p.budget[e]);
    }
}

void rg_batch_state(const rg_batch *b, int i, double *st)
{
    for (int j = 0; j < RG_NSTATE; j++)
        st[j] = S_(j, i);
}

static inline void store_state(rg_batch *b, int i, const double *st)
{
    for (int j = 0; j < RG_NSTATE; j++)
        S_(j, i) = st[j];
}

/* Computes environment i's trig rows from its state, as the kernel of its precision leaves them
 * after a step (rg_trig: the small-angle path when it is exact, the full one otherwise; single
 * precision: rg_trig_f of the state rounded to float), so a lane reset, held or restored steps
 * as one the kernel stepped. */
static void store_trig(rg_batch *b, int i)
{
    if (b->precision == RG_PRECISION_SINGLE) {
        // Element by element between the rows and the float arrays (a vector load of what
        // scalar stores have just written waits for them to reach the cache).
        float sf[RG_NSTATE], tf[RG_NTRIG];
        for (int j = 0; j < RG_NSTATE; j++)
            sf[j] = (float)S_(j, i);
        rg_trig_f(sf, tf);
        for (int k = 0; k < RG_NTRIG; k++)
            TRIG_(k, i) = (double)tf[k];
        return;
    }
    double st[RG_NSTATE], t[RG_NTRIG], bad = 0.0;
    rg_batch_state(b, i, st);
    rg_trig_sel(st, t, 1, &bad);
    if (bad != 0.0)
        rg_trig(st, t);
    for (int k = 0; k < RG_NTRIG; k++)
        TRIG_(k, i) = t[k];
}

/* Computes environment i's trig and aux rows from its state. */
static void store_aux(rg_batch *b, int i)
{
    double st[RG_NSTATE], t[RG_NTRIG], a[AUX_N];
    store_trig(b, i);
    rg_batch_state(b, i, st);
    for (int k = 0; k < RG_NTRIG; k++)
        t[k] = TRIG_(k, i);
    aux_of_trig(st, t, a);
    for (int k = 0; k < AUX_N; k++)
        AUX_(k, i) = a[k];
}

/* Writes the sum of lane L's engine wrenches in mask into w, in ascending engine order. */
static void sum_wrench(const rg_lane *L, uint32_t mask, double w[6])
{
    for (int k = 0; k < 6; k++)
        w[k] = 0;
    for (int e = 0; e < L->p.n_engines; e++)
        if ((mask >> e) & 1u)
            for (int k = 0; k < 6; k++)
                w[k] += L->fm[e][k];
}

/* w = x + y, element by element (distinct arrays: one vector addition and a half). */
static inline void add_wrench(double *restrict w, const double *restrict x, const double *restrict y)
{
    for (int k = 0; k < 6; k++)
        w[k] = x[k] + y[k];
}

/* Tabulates lane i's wrench per action, when the action space is small, as plan_wrench planned. */
static void tabulate_wrench(const rg_batch *b, rg_lane *L)
{
    if (b->bits > RG_WTAB_BITS)
        return;
    for (int32_t a = 0; a < (1 << b->bits); a++) {
        if (b->wadd[a] >= 0)
            add_wrench(L->wtab[a], L->wtab[a & ~(1 << (31 - __builtin_clz((unsigned)a)))], L->fm[b->wadd[a]]);
        else
            sum_wrench(L, b->mtab[a], L->wtab[a]);
    }
}

/* Returns the largest force magnitude (N) in lane L's table of wrenches. */
static double largest_tabulated_force(const rg_batch *b, const rg_lane *L)
{
    // The largest square, then one sqrt: sqrt is correctly rounded and monotonic, so this is the
    // largest of the magnitudes bit for bit; a NaN leaves best, and a square is never -0.
    double best = 0;
    for (int32_t a = 0; a < (1 << b->bits); a++) {
        double f2 = L->wtab[a][0] * L->wtab[a][0] + L->wtab[a][1] * L->wtab[a][1] + L->wtab[a][2] * L->wtab[a][2];
        best = f2 > best ? f2 : best;
    }
    return sqrt(best);
}

/* Copies lane i's fields that the vector loop reads into its rows. */
static void rows_of_lane(rg_batch *b, int i)
{
    const rg_lane *L = &b->lanes[i];
    b->lim[i] = L->cos_tilt_limit;
    b->steps[i] = (double)L->steps;
    b->hsteps[i] = (double)L->horizon_steps;
    b->ret[i] = L->ret;
    b->max_alt[i] = L->max_alt;
    b->xprev[i] = L->x_prev;
    b->done[i] = L->ended;
    b->fired[i] = L->fired;
}

/* Writes the rows of a rocket p at its start into lane i: coefficients, state, pad, no crash. */
static void start_rows(rg_batch *b, int i, const rg_params *p)
{
    rg_coef c;
    rg_coef_init(&c, p);
    CO_(CO_INV_M, i) = c.inv_m;
    CO_(CO_G, i) = c.g;
    CO_(CO_IT, i) = c.it;
    CO_(CO_IA, i) = c.ia;
    CO_(CO_INV_IT, i) = c.inv_it;
    CO_(CO_INV_IA, i) = c.inv_ia;
    store_state(b, i, p->initial);
    b->lifted[i] = (!b->ground || p->initial[RG_X] > 0) ? 1.0 : 0.0;
    b->crash[i] = 0.0;
}

/* Starts a new episode in lane i from its PRNG. */
static void start_episode(rg_batch *b, int i, float *obs)
{
    rg_lane *L = &b->lanes[i];
    rg_params *p = &L->p;
    rg_model_sample(b->m, &L->rng, p, &L->task);
    start_rows(b, i, p);
    for (int e = 0; e < p->n_engines; e++) {
        rg_engine_wrench(p, e, L->fm[e]);
        L->budget_left[e] = p->budget[e];
    }
    L->cos_tilt_limit = cos(L->task.tilt_limit);
    long hs = lround(L->task.duration / b->dt);
    L->horizon_steps = (int32_t)(hs < 1 ? 1 : hs);
    L->horizon = (double)L->horizon_steps * b->dt;
    L->bound = rg_vertical_bound(p, L->horizon);
    L->x_prev = p->initial[RG_X];
    L->max_alt = p->initial[RG_X];
    L->ret = 0;
    L->steps = 0;
    L->failure = RG_FAILURE_NONE;
    L->fired = 0;
    L->ended = 0;
    L->episodes++;
    rows_of_lane(b, i);
    store_aux(b, i);
    if (obs)
        write_obs(b, i, obs);
    // The wrench table last: its vector loads of the engines' wrenches, stored a scalar at a
    // time above, would otherwise wait for those stores to reach the cache.
    tabulate_wrench(b, L);
    L->ceiling = b->bits <= RG_WTAB_BITS ? rg_ceiling_of_force(p, L->horizon, largest_tabulated_force(b, L))
                                         : rg_altitude_ceiling(p, L->horizon);
}

void rg_batch_reset(rg_batch *b, int i, uint64_t seed, float *obs)
{
    rg_rng_seed(&b->lanes[i].rng, seed);
    b->lanes[i].episodes = 0;
    start_episode(b, i, obs);
}

void rg_batch_reset_next(rg_batch *b, int i, float *obs) { start_episode(b, i, obs); }

int rg_batch_check_actions(const rg_batch *b, const int32_t *actions, int n)
{
    uint32_t limit = 1u << b->bits, bad = 0;
    for (int i = 0; i < n; i++) // branch-free first (it vectorizes), then find the first
        bad |= (uint32_t)actions[i] >= limit;
    for (int i = 0; bad && i < n; i++)
        if ((uint32_t)actions[i] >= limit)
            return i;
    return -1;
}

/* Writes lane i's wrench for action into its column fm of the fm rows, spending thruster budgets;
 * returns the engines fired. plain (a constant at each call site): the batch has plain_actions. */
static inline __attribute__((always_inline)) uint32_t prepare_lane(rg_batch *b, int i, double *fm, int32_t action,
                                                                   const int plain)
{
    rg_lane *L = &b->lanes[i];
    if (plain) { // no budgets, a table, free thrusters (plain_actions)
        const double *w = L->wtab[action];
        for (int k = 0; k < 6; k++)
            fm[(size_t)k * RG_LANES] = w[k];
        return b->mtab[action];
    }
    for (int k = 0; k < b->n_budget; k++) {
        int bit = b->budget_bit[k], e = b->engine_of_bit[bit];
        if (!((action >> bit) & 1))
            continue;
        if (L->budget_left[e] > 0)
            L->budget_left[e] = L->budget_left[e] > b->dt ? L->budget_left[e] - b->dt : 0.0;
        else
            action &= ~((int32_t)1 << bit); // exhausted: the thruster no longer fires
    }
    uint32_t mask;
    if (b->bits <= RG_WTAB_BITS) {
        mask = b->mtab[action];
        const double *w = L->wtab[action];
        for (int k = 0; k < 6; k++)
            fm[(size_t)k * RG_LANES] = w[k];
    } else {
        double w[6];
        mask = action_mask(b, L->p.always_on, action);
        sum_wrench(L, mask, w);
        for (int k = 0; k < 6; k++)
            fm[(size_t)k * RG_LANES] = w[k];
    }
    // r - 0 * 0 is r: with free thrusters the count (0 from rg_batch_init on) is not needed.
    if (b->thruster_cost != 0.0)
        b->nfired[i] = (double)__builtin_popcount(mask & ~L->p.always_on);
    return mask;
}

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
        rg_coef c = {co[CO_INV_M * RG_LANES + l], co[CO_G * RG_LANES + l],      co[CO_IT * RG_LANES + l],
                     co[CO_IA * RG_LANES + l],    co[CO_INV_IT * RG_LANES + l], co[CO_INV_IA * RG_LANES + l]};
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

typedef double v4d __attribute__((vector_size(32)));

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

/* Scores block k's step in its rows: aux, failures, rewards, returns, step counts,
 * ends, and the observation elements (obd as doubles when wide, else obf as floats; the same
 * floats in the end); what finish_lane did lane by lane, in the same operations. Every load is
 * unconditional and every choice a select, so the loop stays branch-free and vectorizes: over
 * the block's 8 lanes at once, as the floats set it (a double row in two 256-bit vectors on AVX2, four 128-bit on the
 * baseline), or with wide (doubles only) one 512-bit vector a row. */
static inline __attribute__((always_inline)) void
score_block(const double *restrict s, const double *restrict trig, const double *restrict crash,
            const double *restrict lim, const double *restrict xprev, const double *restrict hsteps,
            const double *restrict nfired, double *restrict aux, double *restrict fail, double *restrict steps,
            double *restrict ret, double *restrict max_alt, double *restrict ended, double *restrict reward,
            double *restrict obd, float *restrict obf, double cost, double penalty, double max_steps, int forfeit,
            const int lanes, const int wide)
{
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
    size_t o1 = (size_t)k * RG_LANES;
    score_block(b->s + o1 * RG_NSTATE, b->trig + o1 * RG_NTRIG, b->crash + o1, b->lim + o1, b->xprev + o1,
                b->hsteps + o1, b->nfired + o1, b->aux + o1 * AUX_N, b->fail + o1, b->steps + o1, b->ret + o1,
                b->max_alt + o1, b->ended + o1, b->reward + o1, b->obd + o1 * RG_OBF_ROWS, b->obf + o1 * RG_OBF_ROWS,
                b->thruster_cost, b->penalty, (double)b->max_steps, b->fail_mode == RG_ON_FAILURE_FORFEIT, lanes, wide);
}

/* Eight float vectors (v8f) and the 8 x 8 transposition of their elements: out[l][j] = in[j][l]. */
typedef float v8f __attribute__((vector_size(32)));
typedef double v8d __attribute__((vector_size(64)));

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
        size_t at = (size_t)(i / RG_LANES) * RG_OBF_ROWS * RG_LANES + (size_t)(i % RG_LANES);
        float *o = obs + (size_t)i * (size_t)b->obs_size;
        for (int j = 0; j < RG_OBF_ROWS; j++)
            o[j] = wide ? (float)b->obd[at + (size_t)j * RG_LANES] : b->obf[at + (size_t)j * RG_LANES];
        i++;
    }
}

/* Lanes of the single-precision kernel: two blocks side by side (one AVX-512 vector of floats). */
#define RG_LANES_F (2 * RG_LANES)

typedef float v16f __attribute__((vector_size(64)));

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
        rg_coef_f c = {co[CO_INV_M][l], co[CO_G][l], co[CO_IT][l], co[CO_IA][l], co[CO_INV_IT][l], co[CO_INV_IA][l]};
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
                                                                   const int ground, const int lanes)
{
    if (b->precision == RG_PRECISION_SINGLE) {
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

/* What one environment step of physics reads and writes beside the batch, indexed by
 * environment, and what it does with ended episodes. */
typedef struct step_io {
    const int32_t *actions;
    float *obs, *rewards;
    uint8_t *terminated, *truncated;
    int autoreset, hold; // the mode of rg_batch_step
    int plain;           // plain_actions
} step_io;

/* Writes lane i's counters that its rows hold while it steps (steps, return, maximum altitude,
 * X before the step, engines fired) into *L: the rows are the truth from rows_of_lane on, and the
 * lane takes them back when its episode ends or a snapshot copies it. */
static void lane_counters(const rg_batch *b, int i, rg_lane *L)
{
    L->steps = (int32_t)b->steps[i];
    L->ret = b->ret[i];
    L->max_alt = b->max_alt[i];
    L->x_prev = b->xprev[i];
    L->fired = b->fired[i];
}

/* Completes lane i's observation o with its budgets (physics wrote the elements from the rows). */
static void budget_obs(const rg_batch *b, int i, float *o)
{
    const rg_lane *L = &b->lanes[i];
    for (int k = 0; k < b->n_budget; k++) {
        int e = b->engine_of_bit[b->budget_bit[k]];
        o[RG_OBF_ROWS + k] = (float)(L->budget_left[e] / L->p.budget[e]);
    }
}

/* Takes the end of lane i's episode from the rows (aux_block scored it), or its running on (in
 * single mode, an ended lane stepped again), with its observation o. */
static void finish_lane(rg_batch *b, int i, float *o)
{
    rg_lane *L = &b->lanes[i];
    size_t blk = (size_t)i / RG_LANES, l = (size_t)i % RG_LANES;
    L->ended = b->done[i] = (uint8_t)b->ended[i];
    if (L->ended == 1)
        L->failure = (int32_t)b->fail[i];
    budget_obs(b, i, o);
    if (L->ended) { // a held lane's rows come back from the lane (rows_of_lane)
        lane_counters(b, i, L);
        rg_batch_state(b, i, L->final_state);
        for (int k = 0; k < AUX_N; k++)
            L->final_aux[k] = b->aux[(blk * AUX_N + (size_t)k) * RG_LANES + l];
        memcpy(L->final_obs, o, (size_t)b->obs_size * sizeof *o);
    }
}

/* 1 when actions need no budgets, no thruster count, and the wrench and mask tables hold them. */
static int plain_actions(const rg_batch *b)
{
    return b->n_budget == 0 && b->bits <= RG_WTAB_BITS && b->thruster_cost == 0.0;
}

/* 1 when a lane of [k0, k1) (a block, or the last one's lanes) had ended before this step: a full
 * block is tested a word of done at a time. */
static inline int block_done(const rg_batch *b, int k0, int k1)
{
    _Static_assert(RG_LANES % 8 == 0, "done is read 8 bytes at a time");
    uint64_t any = 0, w;
    if (k1 - k0 == RG_LANES) {
        for (int l = 0; l < RG_LANES; l += 8) {
            memcpy(&w, b->done + k0 + l, sizeof w);
            any |= w;
        }
        return any != 0;
    }
    for (int i = k0; i < k1; i++)
        any |= b->done[i];
    return any != 0;
}

/* 1 when a lane of [k0, k1) has ended, before or in this step: most blocks have none, and the
 * lane loop then skips them. The ended rows are 0, 1 or 2, so their sum is 0 only when all are. */
static int block_has_ended(const rg_batch *b, int k0, int k1)
{
    double sum = 0.0;
    if (k1 - k0 == RG_LANES) // a constant count: the additions unroll
        for (int l = 0; l < RG_LANES; l++)
            sum += b->ended[k0 + l];
    else
        for (int i = k0; i < k1; i++)
            sum += b->ended[i];
    return sum != 0.0 || block_done(b, k0, k1);
}

/* Writes the wrenches of lanes [c0, c1) (c0 a multiple of RG_LANES) into the fm rows and their
 * fired masks, a block at a time; an idle lane (ended, to be reset or held) fires nothing and
 * keeps its mask. plain: a constant, plain_actions(b). */
static inline __attribute__((always_inline)) void prepare_range(rg_batch *b, int c0, int c1, const int32_t *actions,
                                                                int idle_ended, const int plain)
{
    for (int k0 = c0; k0 < c1; k0 += RG_LANES) {
        double *fm = b->fm + (size_t)k0 * 6;
        int n = c1 - k0 < RG_LANES ? c1 - k0 : RG_LANES;
        if (!idle_ended || !block_done(b, k0, k0 + n)) { // no idle lane in the block
            for (int l = 0; l < n; l++)
                b->fired[k0 + l] = prepare_lane(b, k0 + l, fm + l, actions[k0 + l], plain);
            continue;
        }
        for (int l = 0; l < n; l++) {
            int i = k0 + l, idle = b->done[i] != 0;
            uint32_t mask = prepare_lane(b, i, fm + l, idle ? 0 : actions[i], plain);
            b->fired[i] = idle ? b->fired[i] : mask;
        }
    }
}

/* prepare_range for actions that are not plain (plain_actions): budgets, counts or no table,
 * compiled once rather than into every physics variant. */
static void prepare_lanes(rg_batch *b, int c0, int c1, const int32_t *actions, int idle_ended)
{
    prepare_range(b, c0, c1, actions, idle_ended, 0);
}

/* After physics, lane i: its budgets, the end of its episode, or its reset or hold when it had
 * ended before the step (idle lanes, when autoreset or hold). */
static void after_physics(rg_batch *b, int i, const step_io *io)
{
    float *o = io->obs + (size_t)i * (size_t)b->obs_size;
    if (!b->done[i] && b->ended[i] == 0.0) { // running on: physics wrote all but the budgets
        budget_obs(b, i, o);
        return;
    }
    // done mirrors the lane's ended: testing it spares a load from the lane (cold since the
    // lane's last step) in front of the branch.
    if (!b->done[i] || !(io->autoreset || io->hold)) { // physics wrote the reward and the flags
        finish_lane(b, i, o);
        return;
    }
    rg_lane *L = &b->lanes[i];
    if (io->autoreset) {
        start_episode(b, i, o);
    } else {
        // Held: undo what the vector loop integrated, and repeat the final observation
        // (x_prev: the X it integrated from, as for a lane that steps).
        L->x_prev = b->xprev[i];
        store_state(b, i, L->final_state);
        store_trig(b, i);
        rows_of_lane(b, i);
        for (int k = 0; k < AUX_N; k++)
            AUX_(k, i) = L->final_aux[k];
        memcpy(o, L->final_obs, (size_t)b->obs_size * sizeof *o);
    }
    if (io->rewards)
        io->rewards[i] = 0.0f;
    if (io->terminated)
        io->terminated[i] = L->ended == 1;
    if (io->truncated)
        io->truncated[i] = L->ended == 2;
}

/* Writes block k's X before the step into its xprev row. */
static inline __attribute__((always_inline)) void xprev_row(rg_batch *b, int k, const int lanes)
{
    double *restrict xprev = b->xprev + (size_t)k * RG_LANES;
    const double *restrict x = b->s + ((size_t)k * RG_NSTATE + RG_X) * RG_LANES;
    for (int l = 0; l < lanes; l++)
        xprev[l] = x[l];
}

/* Writes the rewards (as floats) and the ended flags of environments [lo, hi) from the rows. */
static inline __attribute__((always_inline)) void write_outputs(const rg_batch *b, int lo, int hi, const step_io *io)
{
    const double *restrict reward = b->reward, *restrict ended = b->ended;
    float *restrict rewards = io->rewards;
    uint8_t *restrict terminated = io->terminated, *restrict truncated = io->truncated;
    if (rewards)
        for (int i = lo; i < hi; i++)
            rewards[i] = finite_or_zero(reward[i]);
    if (terminated)
        for (int i = lo; i < hi; i++)
            terminated[i] = ended[i] == 1.0;
    if (truncated)
        for (int i = lo; i < hi; i++)
            truncated[i] = ended[i] == 2.0;
}

/* One integrator step of h seconds of blocks [blo, bhi). */
static inline __attribute__((always_inline)) void substep_blocks(rg_batch *b, int blo, int bhi, const int lanes)
{
    if (b->integrator == RG_RK4) {
        if (b->ground)
            integrate_blocks(b, blo, bhi, 1, 1, lanes);
        else
            integrate_blocks(b, blo, bhi, 1, 0, lanes);
    } else {
        if (b->ground)
            integrate_blocks(b, blo, bhi, 0, 1, lanes);
        else
            integrate_blocks(b, blo, bhi, 0, 0, lanes);
    }
}

/* After physics, the lanes of [i0, i1) (i0 a multiple of RG_LANES) that need it, a block at a
 * time: budgets, ends of episodes, resets and holds (after_physics). */
static void lanes_after(rg_batch *b, int i0, int i1, const step_io *io)
{
    for (int k0 = i0; k0 < i1; k0 += RG_LANES) {
        int k1 = i1 - k0 < RG_LANES ? i1 : k0 + RG_LANES;
        if (b->n_budget || block_has_ended(b, k0, k1))
            for (int i = k0; i < k1; i++)
                after_physics(b, i, io);
    }
}

/* substeps integrator steps of environments [lo, hi), lanes per block. With io, one environment
 * step of rg_batch_step: RG_STEP_BLOCKS blocks at a time through the actions' wrenches, the xprev
 * rows, the substeps, the scoring and the observation rows (so the rows that one pass writes and
 * the next reads stay in the first-level cache), then the rewards and flags of io, and the lanes
 * that need more (budgets, ends, resets, holds); without (flights, rg_batch_substep), the
 * integration alone. */
static inline __attribute__((always_inline)) void physics_lanes(rg_batch *b, int lo, int hi, int substeps,
                                                                const step_io *io, const int lanes, const int wide)
{
    int blo = lo / RG_LANES, bhi = (hi + RG_LANES - 1) / RG_LANES;
    if (!io) {
        for (int k = 0; k < substeps; k++)
            substep_blocks(b, blo, bhi, lanes);
        return;
    }
    const int idle_ended = io->autoreset || io->hold;
    for (int k0 = blo; k0 < bhi; k0 += RG_STEP_BLOCKS) {
        int k1 = bhi - k0 > RG_STEP_BLOCKS ? k0 + RG_STEP_BLOCKS : bhi;
        int i0 = k0 * RG_LANES, i1 = hi - i0 > RG_STEP_BLOCKS * RG_LANES ? k1 * RG_LANES : hi;
        if (io->plain) // the table's copies, in the variant; the rest once, outside
            prepare_range(b, i0, i1, io->actions, idle_ended, 1);
        else
            prepare_lanes(b, i0, i1, io->actions, idle_ended);
        for (int k = k0; k < k1; k++)
            xprev_row(b, k, lanes);
        for (int k = 0; k < substeps; k++)
            substep_blocks(b, k0, k1, lanes);
        for (int k = k0; k < k1; k++)
            aux_block(b, k, lanes, wide);
        write_obs_rows(b, i0, i1, io->obs, wide);
    }
    write_outputs(b, lo, hi, io);
    lanes_after(b, lo, hi, io);
}

/* Integrates environments [lo, hi) (lo a multiple of RG_LANES) by substeps integrator steps and,
 * with io, takes them through a whole environment step (physics_lanes). Every lane computes the
 * same IEEE operations whichever variant runs, so results never depend on the width, the
 * instruction set or the thread split. A batch of one skips the padding lanes. wide (a constant
 * per variant): 512-bit vectors, which score in doubles alone (score_block). */
static inline __attribute__((always_inline)) void physics_any(rg_batch *b, int lo, int hi, int substeps,
                                                              const step_io *io, const int wide)
{
    if (b->n == 1)
        physics_lanes(b, lo, hi, substeps, io, 1, wide);
    else
        physics_lanes(b, lo, hi, substeps, io, RG_LANES, wide);
}

/* AVX-512 with one 512-bit register per row of a block (the compilers' default would split each
 * into two 256-bit halves): GCC spells it in the target, clang as a minimum vector width. */
#if defined(__clang__)
#define RG_TARGET_AVX512 __attribute__((target("avx512f"), min_vector_width(512)))
#else
#define RG_TARGET_AVX512 __attribute__((target("avx512f,prefer-vector-width=512")))
#endif

/* physics on AVX-512. */
RG_TARGET_AVX512 static void physics_avx512(rg_batch *b, int lo, int hi, int substeps, const step_io *io)
{
    physics_any(b, lo, hi, substeps, io, 1);
}

/* physics on AVX2 (the variant valgrind runs). */
__attribute__((target("avx2"))) static void physics_avx2(rg_batch *b, int lo, int hi, int substeps, const step_io *io)
{
    physics_any(b, lo, hi, substeps, io, 0);
}

/* physics on the baseline instruction set. */
static void physics_base(rg_batch *b, int lo, int hi, int substeps, const step_io *io)
{
    physics_any(b, lo, hi, substeps, io, 0);
}

/* Runs the physics variant for the widest vectors the processor has. */
static void physics(rg_batch *b, int lo, int hi, int substeps, const step_io *io)
{
    if (__builtin_cpu_supports("avx512f"))
        physics_avx512(b, lo, hi, substeps, io);
    else if (__builtin_cpu_supports("avx2"))
        physics_avx2(b, lo, hi, substeps, io);
    else
        physics_base(b, lo, hi, substeps, io);
}

void rg_batch_substep(rg_batch *b, int lo, int hi) { physics(b, lo, hi, 1, NULL); }

void rg_batch_load(rg_batch *b, int i, const rg_params *p)
{
    double F[3], M[3];
    start_rows(b, i, p);
    rg_wrench(p, p->always_on, F, M);
    for (int k = 0; k < 3; k++) {
        FM_(k, i) = F[k];
        FM_(3 + k, i) = M[k];
    }
    store_trig(b, i);
    b->large[i / RG_LANES] = 0;
}

void rg_batch_step(rg_batch *b, int lo, int hi, const int32_t *actions, float *obs, float *rewards, uint8_t *terminated,
                   uint8_t *truncated, int mode)
{
    const int hold = mode == RG_BATCH_HOLD;
    // What happens to an ended episode follows the mode of this call, so switching
    // rg_vec_set_autoreset between steps resets (or holds) environments that already ended.
    const int autoreset = mode == RG_BATCH_AUTORESET;
    step_io io = {actions, obs, rewards, terminated, truncated, autoreset, hold, plain_actions(b)};
    physics(b, lo, hi, b->substeps, &io);
}

void rg_batch_info(const rg_batch *b, int i, rg_info *info)
{
    const rg_lane *L = &b->lanes[i];
    double st[RG_NSTATE];
    rg_batch_state(b, i, st);
    info->altitude = isfinite(st[RG_X]) ? st[RG_X] : 0.0;
    int32_t steps = (int32_t)b->steps[i]; // the rows hold the counters (lane_counters)
    info->max_altitude = b->max_alt[i];
    info->time = (double)steps * b->dt;
    double ct = AUX_(AUX_COS_TILT, i);
    info->tilt = isfinite(ct) ? acos(fmax(-1.0, fmin(1.0, ct))) : 0.0;
    info->bound = L->bound;
    info->ceiling = L->ceiling;
    info->horizon = L->horizon;
    info->episode_return = b->ret[i];
    info->fired = b->fired[i];
    info->steps = steps;
    info->failure = L->failure;
    info->episodes = L->episodes;
}

/* A lane's snapshot: everything of environment i, whatever block it sits in. */
#define SNAP_ROWS (RG_NSTATE + CO_N + 6 + 2 + AUX_N)
typedef struct rg_lane_snapshot {
    char magic[8];       // RG_SNAPSHOT_MAGIC
    uint64_t model_hash; // FNV-1a of the model's config text
    uint64_t size;       // sizeof(rg_lane_snapshot)
    rg_lane lane;
    double rows[SNAP_ROWS];
} rg_lane_snapshot;

static const char snapshot_magic[8] = {'R', 'G', 'S', 'N', 'A', 'P', 0, 2}; // 2: no mask table in the lane

size_t rg_batch_snapshot_size(void) { return sizeof(rg_lane_snapshot); }

static uint64_t model_hash(const rg_model *m)
{
    uint64_t h = 1469598103934665603u;
    for (const unsigned char *c = (const unsigned char *)rg_model_source(m); *c; c++)
        h = (h ^ *c) * 1099511628211u;
    return h;
}

/* The lane's rows in the blocked arrays, in snapshot order. */
static double *snap_row(rg_batch *b, int k, int i)
{
    if (k < RG_NSTATE)
        return &S_(k, i);
    if ((k -= RG_NSTATE) < CO_N)
        return &CO_(k, i);
    if ((k -= CO_N) < 6)
        return &FM_(k, i);
    if ((k -= 6) == 0)
        return &b->lifted[i];
    if (k == 1)
        return &b->crash[i];
    return &AUX_(k - 2, i);
}

void rg_batch_snapshot(const rg_batch *b, int i, void *buf)
{
    rg_lane_snapshot s;
    memset(&s, 0, sizeof s);
    memcpy(s.magic, snapshot_magic, sizeof s.magic);
    s.model_hash = model_hash(b->m);
    s.size = sizeof s;
    s.lane = b->lanes[i];
    lane_counters(b, i, &s.lane);
    for (int k = 0; k < SNAP_ROWS; k++)
        s.rows[k] = *snap_row((rg_batch *)b, k, i);
    memcpy(buf, &s, sizeof s);
}

int rg_batch_restore(rg_batch *b, int i, const void *buf, size_t len)
{
    rg_lane_snapshot s;
    if (len != sizeof s)
        return RG_EMISMATCH;
    memcpy(&s, buf, sizeof s);
    if (memcmp(s.magic, snapshot_magic, sizeof s.magic) != 0 || s.size != sizeof s)
        return RG_EPARSE;
    if (s.model_hash != model_hash(b->m))
        return RG_EMISMATCH;
    const rg_lane *L = &s.lane;
    // The integers that index or bound anything must be in range; the rest is data.
    if (L->p.n_engines != rg_model_engine_count(b->m) || L->horizon_steps < 1 || L->steps < 0 ||
        L->failure < RG_FAILURE_NONE || L->failure > RG_FAILURE_NONFINITE || L->ended > 2 || L->episodes < 0)
        return RG_EPARSE;
    b->lanes[i] = s.lane;
    for (int k = 0; k < SNAP_ROWS; k++)
        *snap_row(b, k, i) = s.rows[k];
    store_trig(b, i);
    rows_of_lane(b, i);
    return RG_OK;
}

void rg_batch_budget_left(const rg_batch *b, int i, double *left)
{
    const rg_lane *L = &b->lanes[i];
    for (int e = 0; e < L->p.n_engines; e++)
        left[e] = L->budget_left[e];
}
