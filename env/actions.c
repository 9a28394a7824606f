/* The actions' wrenches: the tables of wrenches per action (planned per batch, tabulated per
 * episode), and the actions pass per kind of space (its check, and its form for actions that are
 * not plain). */
#include <math.h>
#include <stdint.h>

#include "actions.h"
#include "batch.h"
#include "kernel.h"
#include "rhs.h"
#include "rocketgym/env.h"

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

/* The actions pass per kind of space. A box's check and pass (its floats into a wrench and the
 * engines fired) go in its slot; until a config can declare a box, there are none. */
static const rg_action_ops discrete = {discrete_check, discrete_prepare};
static const rg_action_ops *const kinds[] = {[RG_ACTION_DISCRETE] = &discrete, [RG_ACTION_BOX] = NULL};

const rg_action_ops *rg_action_kind(int32_t kind)
{
    return kind >= 0 && kind < (int32_t)(sizeof kinds / sizeof kinds[0]) ? kinds[kind] : NULL;
}

int rg_batch_plain_actions(const rg_batch *b)
{
    return b->act == &discrete && b->n_budget == 0 && b->bits <= RG_WTAB_BITS && b->thruster_cost == 0.0 && !b->tanks;
}
