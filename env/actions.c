/* The actions' wrenches: the tables of wrenches per action (planned per batch, tabulated per
 * episode), and the actions pass per kind of space (its check, and its form for actions that are
 * not plain). */
#include <math.h>
#include <stdint.h>
#include <string.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "action_config.h"
#include "actions.h"
#include "batch.h"
#include "gimbal.h"
#include "kernel.h"
#include "propellant.h"
#include "rhs.h"
#include "rocketgym/env.h"
#include "valve.h"

/* Returns the engines action fires, always-on ones (the mask always) included, no budgets applied. */
uint32_t rg_batch_action_mask(const rg_batch *b, uint32_t always, int32_t action)
{
    uint32_t mask = always;
    for (int k = 0; k < b->bits; k++)
        if ((action >> k) & 1)
            mask |= 1u << b->engine_of_bit[k];
    return mask;
}

/* Plans rg_batch_tabulate_wrench for a small action space (b->mtab, b->wadd). An action whose highest
 * engine is one it chose extends the action without that engine by one addition, which is the
 * last addition of sum_wrench's ascending order too, so the table is the same bit for bit. */
void rg_batch_plan_wrench(rg_batch *b, uint32_t always)
{
    if (b->bits > RG_WTAB_BITS)
        return;
    b->mtab[0] = rg_batch_action_mask(b, always, 0);
    b->wadd[0] = -1;
    for (int32_t a = 1; a < (1 << b->bits); a++) {
        int top = 31 - __builtin_clz((unsigned)a);
        int e = b->engine_of_bit[top];
        uint32_t rest = b->mtab[a & ~(1 << top)], mask = b->mtab[a] = rest | (1u << e); // = rg_batch_action_mask(a)
        b->wadd[a] = !((rest >> e) & 1u) && (mask >> e) == 1u ? e : -1;
    }
}

/* Writes the sum of lane L's engine wrenches in mask into w, in ascending engine order. */
void rg_batch_sum_wrench(const rg_lane *L, uint32_t mask, double w[6])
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

/* Tabulates lane i's wrench per action, when the action space is small, as rg_batch_plan_wrench planned. */
void rg_batch_tabulate_wrench(const rg_batch *b, rg_lane *L)
{
    if (b->bits > RG_WTAB_BITS)
        return;
    for (int32_t a = 0; a < (1 << b->bits); a++) {
        if (b->wadd[a] >= 0)
            add_wrench(L->wtab[a], L->wtab[a & ~(1 << (31 - __builtin_clz((unsigned)a)))], L->fm[b->wadd[a]]);
        else
            rg_batch_sum_wrench(L, b->mtab[a], L->wtab[a]);
    }
}

/* Returns the largest force magnitude (N) in lane L's table of wrenches. */
double rg_batch_largest_force(const rg_batch *b, const rg_lane *L)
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

/* A discrete action is an int32_t mask over the controllable engines. */
static int discrete_check(const rg_batch *b, const void *buf, int n)
{
    const int32_t *actions = buf;
    uint32_t limit = 1u << b->bits, bad = 0;
    for (int i = 0; i < n; i++) // branch-free first (it vectorizes), then find the first
        bad |= (uint32_t)actions[i] >= limit;
    for (int i = 0; bad && i < n; i++)
        if ((uint32_t)actions[i] >= limit)
            return i;
    return -1;
}

int rg_batch_check_actions(const rg_batch *b, const void *actions, int n) { return b->act->check(b, actions, n); }

/* prepare_range for discrete actions that are not plain (rg_batch_plain_actions): budgets, counts or
 * no table, compiled once rather than into every physics variant. */
static void discrete_prepare(rg_batch *b, int c0, int c1, const void *actions, int idle_ended)
{
    prepare_range(b, c0, c1, actions, idle_ended, 0);
}

/* A discrete action of a throttled space: a mask over the thrusters plus 2^bits x a level's index. */
static int throttled_check(const rg_batch *b, const void *buf, int n)
{
    const int32_t *actions = buf;
    const uint32_t limit = (uint32_t)b->acfg->n_levels << b->bits;
    for (int i = 0; i < n; i++)
        if ((uint32_t)actions[i] >= limit)
            return i;
    return -1;
}

/* A box action is b->dims floats: any finite value is in (clipped), NaN and infinities are not. */
static int box_check(const rg_batch *b, const void *buf, int n)
{
    const float *duty = buf;
    size_t count = (size_t)n * (size_t)b->dims;
    uint32_t bad = 0;
    for (size_t k = 0; k < count; k++) { // branch-free first (it vectorizes), then find the first
        uint32_t u;
        memcpy(&u, &duty[k], sizeof u);
        bad |= (u & 0x7f800000u) == 0x7f800000u; // exponent all ones: an infinity or NaN
    }
    for (size_t k = 0; bad && k < count; k++)
        if (!isfinite(duty[k]))
            return (int)(k / (size_t)b->dims);
    return -1;
}

/* A thruster's duty: clipped to [0, 1] (-0 to +0), and 0 below the minimum on-time's share. */
static inline float thruster_duty(float u, float min_duty)
{
    u = u > 0.0f ? (u < 1.0f ? u : 1.0f) : 0.0f;
    return u < min_duty ? 0.0f : u;
}

/* The throttle's share of the step for command u, from lane L's throttle after the last step
 * (the first-order lag's mean over the step); with advance, L's throttle moves to the step's end. */
static inline double throttle_share(const rg_action_config *ac, rg_lane *L, double u, int advance)
{
    const double gap = L->throttle - u;
    if (advance)
        L->throttle = u + gap * ac->lag_keep;
    return u + gap * ac->lag_mean;
}

/* Writes lane i's wrench for its engines' shares of the step c (per engine, config order; the
 * always-on ones 1 or the throttle's share) into its column fm of the fm rows, spending budgets
 * by share x dt and propellant by share; returns the engines fired (those of share > 0). The
 * wrench adds share x each engine's in engine order from 0: x 1 and + 0 are exact, so shares of 1
 * and 0 give the discrete table's wrenches bit for bit (rg_batch_sum_wrench's order). keep (an
 * idle lane): the shares last reported stay. */
static uint32_t shares_lane(rg_batch *b, int i, double *fm, double *c, int keep)
{
    rg_lane *L = &b->lanes[i];
    const int n = L->p.n_engines;
    for (int k = 0; k < b->n_budget; k++) { // as prepare_lane's, by the share of the step
        int e = b->engine_of_bit[b->budget_bit[k]];
        if (!(c[e] > 0))
            continue;
        double spend = c[e] * b->dt;
        if (L->budget_left[e] > 0)
            L->budget_left[e] = L->budget_left[e] > spend ? L->budget_left[e] - spend : 0.0;
        else
            c[e] = 0; // exhausted: the thruster no longer fires
    }
    double w[6] = {0, 0, 0, 0, 0, 0};
    uint32_t mask = 0;
    for (int e = 0; e < n; e++) {
        for (int k = 0; k < 6; k++)
            w[k] += c[e] * L->fm[e][k];
        mask |= c[e] > 0 ? 1u << e : 0u;
    }
    for (int k = 0; k < 6; k++)
        fm[(size_t)k * RG_LANES] = w[k];
    if (b->tanks) // burnout, the tanks' flow at each share, the step's mass
        mask = rg_propellant_step(b, i, mask, c, fm);
    if (b->thruster_cost != 0.0) { // the cost per share: a discrete step's count at 0 and 1
        double fired = 0;
        for (int d = 0; d < b->bits; d++)
            fired += (mask >> b->engine_of_bit[d]) & 1u ? c[b->engine_of_bit[d]] : 0.0;
        b->nfired[i] = fired;
    }
    for (int e = 0; !keep && e < n; e++)
        L->duty[e] = (float)c[e];
    return mask;
}

/* Lane i's shares for the b->dims duties at duty (checked; NULL: idle, duties 0 and the throttle
 * held) into c, then its wrench (shares_lane). */
static uint32_t box_lane(rg_batch *b, int i, double *fm, const float *duty)
{
    rg_lane *L = &b->lanes[i];
    const rg_action_config *ac = b->acfg;
    double c[RG_MAX_ENGINES];
    for (int e = 0; e < L->p.n_engines; e++)
        c[e] = (double)((L->p.always_on >> e) & 1u);
    for (int d = 0; duty && d < b->bits; d++)
        c[b->engine_of_bit[d]] = (double)thruster_duty(duty[d], ac->min_duty);
    if (ac->throttle_engine >= 0) { // clipped to [floor, 1]
        float u = duty ? duty[b->bits] : 1.0f, lo = (float)ac->floor;
        u = u > lo ? (u < 1.0f ? u : 1.0f) : lo;
        c[ac->throttle_engine] = throttle_share(ac, L, (double)u, duty != NULL);
    }
    if (ac->valve_delay > 0 && duty)
        rg_valve_shares(b, L, c);
    return shares_lane(b, i, fm, c, duty == NULL);
}

/* The column of lane i in the fm rows. */
static inline double *fm_column(rg_batch *b, int i)
{
    return b->fm + ((size_t)i / RG_LANES * 6 * RG_LANES + (size_t)i % RG_LANES); // i >= 0: a shift and a mask
}

/* The box's pass over lanes [c0, c1): prepare_range's, an idle lane at duty 0 keeping its mask. */
static void box_prepare(rg_batch *b, int c0, int c1, const void *actions, int idle_ended)
{
    const float *duty = actions;
    for (int i = c0; i < c1; i++) {
        int idle = idle_ended && b->done[i];
        uint32_t mask = box_lane(b, i, fm_column(b, i), idle ? NULL : duty + (size_t)i * (size_t)b->dims);
        b->fired[i] = idle ? b->fired[i] : mask;
    }
}

/* box_prepare with a gimbal: a running lane's angles move towards its last two commands and
 * turn the engine's wrench first (gimbal.h); an idle lane's hold. */
static void box_gimbal_prepare(rg_batch *b, int c0, int c1, const void *actions, int idle_ended)
{
    const float *duty = actions;
    const int g = b->dims - 2; // the gimbal's pitch and yaw commands come last
    for (int i = c0; i < c1; i++) {
        const int idle = idle_ended && b->done[i];
        const float *u = idle ? NULL : duty + (size_t)i * (size_t)b->dims;
        if (u)
            rg_gimbal_step(b->acfg, &b->lanes[i], u + g);
        uint32_t mask = box_lane(b, i, fm_column(b, i), u);
        b->fired[i] = idle ? b->fired[i] : mask;
    }
}

/* Lane i's shares for the discrete action of a throttled space or one with a valve delay (NULL:
 * idle, the throttle and the valves' commands held): the mask's 0 or 1 for each thruster, the
 * throttle's lag (throttle_share), delivered late through the valves (valve.h). */
static uint32_t discrete_shares_lane(rg_batch *b, int i, double *fm, const int32_t *action)
{
    rg_lane *L = &b->lanes[i];
    const rg_action_config *ac = b->acfg;
    const int32_t a = action ? *action : 0;
    double c[RG_MAX_ENGINES];
    for (int e = 0; e < L->p.n_engines; e++)
        c[e] = (double)((L->p.always_on >> e) & 1u);
    for (int d = 0; d < b->bits; d++)
        c[b->engine_of_bit[d]] = (double)((a >> d) & 1);
    if (ac->throttle_engine >= 0)
        c[ac->throttle_engine] = throttle_share(ac, L, action ? ac->levels[a >> b->bits] : L->throttle, action != NULL);
    if (ac->valve_delay > 0 && action)
        rg_valve_shares(b, L, c);
    return shares_lane(b, i, fm, c, action == NULL);
}

/* The pass of a throttled or valved discrete space over lanes [c0, c1), as box_prepare. */
static void discrete_shares_prepare(rg_batch *b, int c0, int c1, const void *actions, int idle_ended)
{
    const int32_t *a = actions;
    for (int i = c0; i < c1; i++) {
        int idle = idle_ended && b->done[i];
        uint32_t mask = discrete_shares_lane(b, i, fm_column(b, i), idle ? NULL : a + i);
        b->fired[i] = idle ? b->fired[i] : mask;
    }
}

/* Two doubles side by side: a wrench is three of them (the same IEEE products and sums as six
 * scalars, in half the instructions of the baseline instruction set); v2du loads them from
 * doubles aligned to 8 bytes. */
typedef double v2d __attribute__((vector_size(16)));
typedef double v2du __attribute__((vector_size(16), aligned(8)));

/* Writes the wrench of three pairs (Fx Fy, Fz Mx, My Mz) into column fm of the fm rows. */
static inline void store_wrench(double *fm, v2d wa, v2d wb, v2d wc)
{
    fm[0] = wa[0];
    fm[RG_LANES] = wa[1];
    fm[(size_t)2 * RG_LANES] = wb[0];
    fm[(size_t)3 * RG_LANES] = wb[1];
    fm[(size_t)4 * RG_LANES] = wc[0];
    fm[(size_t)5 * RG_LANES] = wc[1];
}

/* Lanes [c0, c1) of box_plain_prepare, bits (a constant at the call) duties each; idle: a lane
 * may have ended (it then fires at duty 0 and keeps its mask and duties). */
static inline __attribute__((always_inline)) void box_plain_lanes(rg_batch *b, int c0, int c1, const float *duty,
                                                                  const int idle, const int bits)
{
    int eng[RG_WTAB_BITS];
    for (int d = 0; d < bits; d++)
        eng[d] = b->engine_of_bit[d];
    for (int i = c0; i < c1; i++) {
        rg_lane *L = &b->lanes[i];
        const int off = idle && b->done[i];
        const float *u = duty + (size_t)i * (size_t)bits;
        const v2du *w0 = (const v2du *)L->wtab[0];
        v2d wa = w0[0], wb = w0[1], wc = w0[2];
        uint32_t mask = b->mtab[0];
        for (int d = 0; d < bits; d++) {
            float v = u[d] < 1.0f ? u[d] : 1.0f; // clipped to [0, 1] (-0 to +0)
            v = v > 0.0f ? v : 0.0f;
            v = off ? 0.0f : v;
            const v2d x = {(double)v, (double)v};
            const v2du *f = (const v2du *)L->fm[eng[d]];
            wa += x * f[0];
            wb += x * f[1];
            wc += x * f[2];
            mask |= v > 0.0f ? 1u << eng[d] : 0u;
            L->duty[eng[d]] = off ? L->duty[eng[d]] : v;
        }
        store_wrench(fm_column(b, i), wa, wb, wc);
        b->fired[i] = off ? b->fired[i] : mask;
    }
}

#if defined(__SSE2__)
/* box_plain_lanes of lane i (running) of four thrusters, engines e0 .. e0 + 3 (box_plain's always-on
 * engines come first, so its thrusters follow one another), its duties at u: the four clipped at
 * once (min, then max: the scalar selects' results, -0 to +0), the fired mask of the table's, the
 * wrench the same products and sums in the same order. */
static inline __attribute__((always_inline)) void box_plain4(rg_batch *b, int i, const float *u)
{
    rg_lane *L = &b->lanes[i];
    const int e0 = b->engine_of_bit[0];
    const __m128 zero = _mm_setzero_ps(), v = _mm_max_ps(_mm_min_ps(_mm_loadu_ps(u), _mm_set1_ps(1.0f)), zero);
    b->fired[i] = b->mtab[_mm_movemask_ps(_mm_cmpgt_ps(v, zero))];
    _mm_storeu_ps(&L->duty[e0], v);
    const __m128d lo = _mm_cvtps_pd(v), hi = _mm_cvtps_pd(_mm_movehl_ps(v, v));
    const __m128d x[4] = {_mm_unpacklo_pd(lo, lo), _mm_unpackhi_pd(lo, lo), _mm_unpacklo_pd(hi, hi),
                          _mm_unpackhi_pd(hi, hi)};
    __m128d wa = _mm_loadu_pd(L->wtab[0]), wb = _mm_loadu_pd(L->wtab[0] + 2), wc = _mm_loadu_pd(L->wtab[0] + 4);
    for (int d = 0; d < 4; d++) {
        const double *f = L->fm[e0 + d];
        wa = _mm_add_pd(wa, _mm_mul_pd(x[d], _mm_loadu_pd(f)));
        wb = _mm_add_pd(wb, _mm_mul_pd(x[d], _mm_loadu_pd(f + 2)));
        wc = _mm_add_pd(wc, _mm_mul_pd(x[d], _mm_loadu_pd(f + 4)));
    }
    double *fm = fm_column(b, i);
    _mm_storel_pd(fm, wa);
    _mm_storeh_pd(fm + RG_LANES, wa);
    _mm_storel_pd(fm + (size_t)2 * RG_LANES, wb);
    _mm_storeh_pd(fm + (size_t)3 * RG_LANES, wb);
    _mm_storel_pd(fm + (size_t)4 * RG_LANES, wc);
    _mm_storeh_pd(fm + (size_t)5 * RG_LANES, wc);
}
#endif

/* box_prepare when nothing but the duties shapes the wrench (box_plain): the always-on engines,
 * which come first, are the table's idle wrench (their sum in engine order from 0), and each
 * thruster adds duty x its wrench, in engine order; the same operations as box_lane's. A block
 * without an idle lane skips the idle tests; four thrusters (the take-off tasks') go four at a
 * time where the instruction set has 4-float vectors. */
static void box_plain_prepare(rg_batch *b, int c0, int c1, const void *actions, int idle_ended)
{
    const float *duty = actions;
    for (int k0 = c0; k0 < c1; k0 += RG_LANES) {
        const int k1 = c1 - k0 < RG_LANES ? c1 : k0 + RG_LANES, idle = idle_ended && block_done(b, k0, k1);
#if defined(__SSE2__)
        if (b->bits == 4 && !idle) {
            for (int i = k0; i < k1; i++)
                box_plain4(b, i, duty + (size_t)i * 4);
            continue;
        }
#endif
        if (b->bits == 4)
            box_plain_lanes(b, k0, k1, duty, idle, 4);
        else
            box_plain_lanes(b, k0, k1, duty, 1, b->bits);
    }
}

/* discrete_shares_prepare when no budget and no thruster count shape a step (the ladder's rungs in
 * air), over lanes [c0, c1), valves (a constant at the call) when the thrusters have a delay: each
 * lane's shares as discrete_shares_lane's (the always-on engines and the thrusters its action fires
 * from the mask table, the throttle's share for its engine, then what the valves deliver), its
 * wrench the same products and sums in engine order as shares_lane's over the engines that fire,
 * two doubles at a time, then the propellant's step as shares_lane's: bit for bit
 * discrete_shares_prepare. */
static inline __attribute__((always_inline)) void shares_plain_lanes(rg_batch *b, int c0, int c1, const int32_t *act,
                                                                     int idle_ended, const int valves)
{
    const rg_action_config *ac = b->acfg;
    const int te = ac->throttle_engine, bits = b->bits;
    const uint32_t thrusters = (1u << bits) - 1u;
    for (int i = c0; i < c1; i++) {
        rg_lane *L = &b->lanes[i];
        const int idle = idle_ended && b->done[i], n = L->p.n_engines;
        const int32_t a = idle ? 0 : act[i];
        const uint32_t on = b->mtab[(uint32_t)a & thrusters]; // always-on engines and the thrusters it fires
        double c[RG_MAX_ENGINES];
        for (int e = 0; e < n; e++) {
            c[e] = (double)((on >> e) & 1u);
            if (!valves)
                L->duty[e] = idle ? L->duty[e] : (float)c[e];
        }
        if (te >= 0) {
            c[te] = throttle_share(ac, L, idle ? L->throttle : ac->levels[a >> bits], !idle);
            if (!valves)
                L->duty[te] = idle ? L->duty[te] : (float)c[te];
        }
        uint32_t mask = on; // then the engines of share > 0
        if (valves) {       // the thrusters' shares delivered (an idle lane's are 0)
            if (!idle)
                rg_valve_shares(b, L, c);
            mask = 0;
            for (int e = 0; e < n; e++) {
                mask |= c[e] > 0 ? 1u << e : 0u;
                L->duty[e] = idle ? L->duty[e] : (float)c[e];
            }
        }
        // An engine of share 0 adds +-0 to a sum that starts at +0 and is never -0: it changes
        // nothing, so the sum runs over the engines that fire alone, in engine order.
        v2d wa = {0.0, 0.0}, wb = {0.0, 0.0}, wc = {0.0, 0.0};
        for (uint32_t m = valves || te < 0 ? mask : on | 1u << te; m; m &= m - 1u) {
            const int e = __builtin_ctz(m);
            const v2d x = {c[e], c[e]};
            const v2du *f = (const v2du *)L->fm[e];
            wa += x * f[0];
            wb += x * f[1];
            wc += x * f[2];
        }
        double *fm = fm_column(b, i);
        store_wrench(fm, wa, wb, wc);
        if (!valves && te >= 0)
            mask = (on & ~(1u << te)) | (c[te] > 0 ? 1u << te : 0u);
        if (b->tanks) // burnout, the tanks' flow at each share, the step's mass
            mask = rg_propellant_step(b, i, mask, c, fm);
        b->fired[i] = idle ? b->fired[i] : mask;
    }
}

static void shares_plain_prepare(rg_batch *b, int c0, int c1, const void *actions, int idle_ended)
{
    if (b->acfg->valve_delay > 0)
        shares_plain_lanes(b, c0, c1, actions, idle_ended, 1);
    else
        shares_plain_lanes(b, c0, c1, actions, idle_ended, 0);
}

/* A discrete step fires an engine for the whole step or not at all. */
static void discrete_intensity(const rg_batch *b, int i, float *intensity)
{
    for (int e = 0; e < b->lanes[i].p.n_engines; e++)
        intensity[e] = (float)((b->fired[i] >> e) & 1u);
}

/* A box (or throttled) step fires an engine that fired for its share (a reset lane, none). */
static void box_intensity(const rg_batch *b, int i, float *intensity)
{
    const rg_lane *L = &b->lanes[i];
    for (int e = 0; e < L->p.n_engines; e++)
        intensity[e] = (b->fired[i] >> e) & 1u ? L->duty[e] : 0.0f;
}

void rg_batch_intensity(const rg_batch *b, int i, float *intensity) { b->act->intensity(b, i, intensity); }

/* The actions passes: per kind of space, and its forms (rg_batch_actions chooses). */
static const rg_action_ops discrete = {discrete_check, discrete_prepare, discrete_intensity};
static const rg_action_ops throttled = {throttled_check, discrete_shares_prepare, box_intensity};
static const rg_action_ops throttled_plain = {throttled_check, shares_plain_prepare, box_intensity};
static const rg_action_ops box = {box_check, box_prepare, box_intensity};
static const rg_action_ops box_plain = {box_check, box_plain_prepare, box_intensity};
static const rg_action_ops valved = {discrete_check, discrete_shares_prepare, box_intensity};
static const rg_action_ops valved_plain = {discrete_check, shares_plain_prepare, box_intensity};
static const rg_action_ops box_gimbal = {box_check, box_gimbal_prepare, box_intensity};
static const rg_action_ops *const kinds[] = {[RG_ACTION_DISCRETE] = &discrete, [RG_ACTION_BOX] = &box};

const rg_action_ops *rg_action_kind(int32_t kind)
{
    return kind >= 0 && kind < (int32_t)(sizeof kinds / sizeof kinds[0]) ? kinds[kind] : NULL;
}

/* Whether b's steps need neither budgets nor a thruster count and its mask table holds every
 * action (bits <= RG_WTAB_BITS): the plain passes' condition. */
static int plain_counts(const rg_batch *b)
{
    return b->n_budget == 0 && b->bits <= RG_WTAB_BITS && b->thruster_cost == 0.0;
}

const rg_action_ops *rg_batch_actions(const rg_batch *b, uint32_t always)
{
    const rg_action_config *ac = b->acfg;
    if (ac->gimbal_engine >= 0) // a box's (action_config.c refuses a discrete one)
        return &box_gimbal;
    const int plain = plain_counts(b), te = ac->throttle_engine;
    if (ac->kind == RG_ACTION_DISCRETE && (te >= 0 || ac->valve_delay > 0)) // shares, not the mask's 0 and 1
        return te >= 0 ? (plain ? &throttled_plain : &throttled) : (plain ? &valved_plain : &valved);
    const int always_first = (always & (always + 1)) == 0 && ac->min_duty == 0.0f && ac->valve_delay == 0; // 0..01..1
    return ac->kind == RG_ACTION_BOX && plain && !b->tanks && te < 0 && always_first ? &box_plain : kinds[ac->kind];
}

int rg_batch_plain_actions(const rg_batch *b) { return b->act == &discrete && plain_counts(b) && !b->tanks; }
