/* Internal: the actions pass, the first of a step (kernel.h): each lane's wrench for its action
 * into the fm rows, budgets spent, engines fired. The one place an action of a space's kind
 * (RG_ACTION_*) becomes a wrench: a table of functions per kind (rg_action_kind), chosen once by
 * rg_batch_init. The plain form of a discrete action (rg_batch_plain_actions) is inlined into every
 * physics variant; the rest runs once, outside, through the kind's functions. */
#ifndef RG_ACTIONS_H
#define RG_ACTIONS_H

#include <stdint.h>

#include "batch.h"
#include "kernel.h"
#include "propellant.h"

/* The actions pass of one kind of action space: what a step does with the actions it is given. */
typedef struct rg_action_ops {
    // The index of the first of the n actions at actions outside the space, or -1.
    int (*check)(const rg_batch *b, const void *actions, int n);
    // The actions pass of lanes [c0, c1) (c0 a multiple of RG_LANES) for actions the physics
    // variants do not inline: each lane's wrench into the fm rows and its fired mask, an idle lane
    // (ended, when idle_ended) firing nothing and keeping its mask, as prepare_range.
    void (*prepare)(rg_batch *b, int c0, int c1, const void *actions, int idle_ended);
    // Lane i's share of its last step each engine fired (n_engines floats).
    void (*intensity)(const rg_batch *b, int i, float *intensity);
} rg_action_ops;

/* The actions pass of kind (RG_ACTION_*), or NULL for a kind it has none for. */
const rg_action_ops *rg_action_kind(int32_t kind);

/* The form of b's kind of space that its model's action section and its fields need (rg_batch_init
 * sets b->act to it once the rest is set), always the always-on engines' mask, in this order: a
 * gimballed box's; a discrete space's of shares, throttled or through valves of a delay (from the
 * mask table when no budget and no thruster count shape a step); a box's without the table's
 * checks when nothing but the duties shapes the wrench; else the kind's own. */
const rg_action_ops *rg_batch_actions(const rg_batch *b, uint32_t always);

/* The engines action fires, always-on ones (always) included, no budgets applied. */
uint32_t rg_batch_action_mask(const rg_batch *b, uint32_t always, int32_t action);

/* Plans the wrench tables of a small action space (b->mtab, b->wadd) for rg_batch_init. */
void rg_batch_plan_wrench(rg_batch *b, uint32_t always);

/* The sum of lane L's engine wrenches in mask, in ascending engine order. */
void rg_batch_sum_wrench(const rg_lane *L, uint32_t mask, double w[6]);

/* Tabulates lane L's wrench per action, as rg_batch_plan_wrench planned, at its episode's start. */
void rg_batch_tabulate_wrench(const rg_batch *b, rg_lane *L);

/* The largest force magnitude (N) in lane L's table of wrenches. */
double rg_batch_largest_force(const rg_batch *b, const rg_lane *L);

/* 1 when actions are discrete and need no budgets, no thruster count, no propellant, and the wrench and mask
 * tables hold them: the variants then run prepare_range inlined, the rest b->act->prepare. */
int rg_batch_plain_actions(const rg_batch *b);

/* Writes lane i's wrench for action into its column fm of the fm rows, spending thruster budgets;
 * returns the engines fired. plain (a constant at each call site): the batch has rg_batch_plain_actions. */
static inline __attribute__((always_inline)) uint32_t prepare_lane(rg_batch *b, int i, double *fm, int32_t action,
                                                                   const int plain)
{
    rg_lane *L = &b->lanes[i];
    if (plain) { // no budgets, a table, free thrusters (rg_batch_plain_actions)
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
        mask = rg_batch_action_mask(b, L->p.always_on, action);
        rg_batch_sum_wrench(L, mask, w);
        for (int k = 0; k < 6; k++)
            fm[(size_t)k * RG_LANES] = w[k];
    }
    if (b->tanks) // burnout, the tanks' flow, the step's mass
        mask = rg_propellant_step(b, i, mask, NULL, fm);
    // r - 0 * 0 is r: with free thrusters the count (0 from rg_batch_init on) is not needed.
    if (b->thruster_cost != 0.0)
        b->nfired[i] = (double)__builtin_popcount(mask & ~L->p.always_on);
    return mask;
}

/* Writes the wrenches of lanes [c0, c1) (c0 a multiple of RG_LANES) into the fm rows and their
 * fired masks, a block at a time; an idle lane (ended, to be reset or held) fires nothing and
 * keeps its mask. plain: a constant, rg_batch_plain_actions(b). */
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

#endif
