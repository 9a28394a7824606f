/* rg_simulate_batch against rg_simulate, flight by flight and bit for bit, on rockets drawn to
 * reach every way a flight ends. */
#include <inttypes.h>
#include <math.h>
#include <stdlib.h>

#include "rocketgym/rocketgym.h"
#include "runner.h"

/* How the flights ended: the events, with the non-finite ones split by the check that fired
 * (the row's derivative: end_time = steps * dt; the step's state: one step later). */
enum { END_NONE, END_CRASH, END_GIMBAL, END_NONFINITE_ROW, END_NONFINITE_STEP, END_N };

static double log_uniform(rg_rng *r, double lo, double hi)
{
    return exp(log(lo) + (log(hi) - log(lo)) * rg_rng_uniform(r));
}

static double pick(rg_rng *r, double a, double b) { return a + (b - a) * rg_rng_uniform(r); }

/* A rocket of the model's engines with everything drawn: mostly ordinary, sometimes huge or tiny
 * magnitudes (flights that overflow), sometimes tilted and spinning (gimbal lock), sometimes
 * barely above its weight (crashes back onto the pad), sometimes overflowing on the pad. */
static void draw_rocket(rg_rng *r, const rg_params *nominal, rg_params *p)
{
    *p = *nominal;
    p->mass = log_uniform(r, 200, 5000);
    p->inertia_t = log_uniform(r, 1e2, 1e6);
    p->inertia_a = log_uniform(r, 1e2, 1e6);
    double weight = p->mass * p->gravity;
    for (int e = 0; e < p->n_engines; e++) {
        double mag = e == 0 ? weight * pick(r, 0.5, 2.0) : log_uniform(r, 1.0, 1e5);
        for (int a = 0; a < 3; a++)
            p->force[e][a] = e == 0 ? (a == 0 ? mag : mag * pick(r, -0.05, 0.05)) : mag * pick(r, -1, 1);
        for (int a = 0; a < 3; a++)
            p->position[e][a] = pick(r, -5, 5);
    }
    p->always_on = 1u | ((uint32_t)rg_rng_below(r, 1u << p->n_engines) & ~1u);
    for (int j = 0; j < RG_NSTATE; j++)
        p->initial[j] = 0;
    switch (rg_rng_below(r, 8)) {
    case 0: // overflows at once or after a while
        p->mass = rg_rng_below(r, 2) ? 1e-300 : log_uniform(r, 1e-30, 1e-10);
        p->force[0][0] = rg_rng_below(r, 2) ? 1e300 : 1e30;
        break;
    case 1: // spins up until its rates overflow
        p->inertia_t = p->inertia_a = 1e-300;
        p->force[1][1] = 1e10;
        break;
    case 2: // tilted and turning
        for (int j = RG_PSI; j < RG_NSTATE; j++)
            p->initial[j] = pick(r, -1.5, 1.5);
        p->initial[RG_X] = pick(r, -2, 10);
        p->initial[RG_VX] = pick(r, -5, 5);
        break;
    case 3: // a rocket just above its weight whose thrusters turn it over: back onto the pad
        p->force[0][0] = weight * pick(r, 1.01, 1.2);
        p->force[1][1] = log_uniform(r, 1e3, 1e5);
        p->always_on |= 2u;
        break;
    case 4: // pitch only: the planar exemption of the gimbal check
        p->force[0][1] = p->force[0][2] = 0;
        p->always_on = 1u;
        p->initial[RG_THETA] = pick(r, -1.5, 1.5);
        p->initial[RG_DTHETA] = pick(r, -2, 2);
        break;
    case 5: // held on the pad by a downward thrust while a thruster's acceleration overflows: the
            // pad zeroes the speeds that are not finite, only the row's derivative shows them
        p->mass = 1e-300;
        p->force[0][0] = -1e10;
        p->force[1][1] = 1e10;
        p->always_on |= 2u;
        break;
    case 6: // on the pad, rolling, a sideways acceleration (2e308 |cos roll|, 2e308 |sin roll|) that
            // overflows only in the first rows (roll below 0.45 rad of the 0.8 it reaches in the 8 s
            // flights): only their derivatives show it, as the pad zeroes the speed it overflows
        p->mass = 1e-298;
        for (int a = 0; a < 3; a++)
            p->force[0][a] = p->force[1][a] = p->position[1][a] = 0;
        p->force[1][2] = 2e10;
        p->always_on = 3u;
        p->initial[RG_DPHI] = 0.1;
        break;
    default: break;
    }
}

static int same_result(const rg_sim_result *a, const rg_sim_result *b)
{
    return a->steps == b->steps && memcmp(&a->max_altitude, &b->max_altitude, sizeof a->max_altitude) == 0 &&
           memcmp(a->final_state, b->final_state, sizeof a->final_state) == 0 && a->failure == b->failure &&
           memcmp(&a->end_time, &b->end_time, sizeof a->end_time) == 0;
}

static int end_of(const rg_sim_result *r, double dt)
{
    switch (r->failure) {
    case RG_FAILURE_CRASH: return END_CRASH;
    case RG_FAILURE_GIMBAL: return END_GIMBAL;
    case RG_FAILURE_NONFINITE: return r->end_time == (double)r->steps * dt ? END_NONFINITE_ROW : END_NONFINITE_STEP;
    default: return END_NONE;
    }
}

/* Flies n drawn rockets both ways under o; counts the ends into ends. */
static void compare(const rg_params *nominal, const rg_sim_opts *o, uint64_t seed, int64_t n, int64_t ends[END_N])
{
    rg_params *p = malloc((size_t)n * sizeof *p);
    rg_sim_result *got = malloc((size_t)n * sizeof *got);
    assert_non_null(p);
    assert_non_null(got);
    rg_rng r;
    rg_rng_seed(&r, seed);
    for (int64_t i = 0; i < n; i++)
        draw_rocket(&r, nominal, &p[i]);
    assert_int_equal(rg_simulate_batch(p, n, o, got), RG_OK);
    for (int64_t i = 0; i < n; i++) {
        rg_sim_result want;
        assert_int_equal(rg_simulate(&p[i], o, NULL, NULL, NULL, &want), RG_OK);
        if (!same_result(&want, &got[i]))
            fail_msg("rocket %" PRId64 " (seed %llu, integrator %d, substeps %d, ground %d): rg_simulate steps %" PRId64
                     " max %.17g "
                     "failure %d at %.17g; batch steps %" PRId64 " max %.17g failure %d at %.17g",
                     i, (unsigned long long)seed, o->integrator, o->substeps, o->ground, want.steps, want.max_altitude,
                     want.failure, want.end_time, got[i].steps, got[i].max_altitude, got[i].failure, got[i].end_time);
        ends[end_of(&want, o->dt)]++;
    }
    free(p);
    free(got);
}

static void batch_flights_are_rg_simulate_bit_for_bit_for_every_ending(void **state)
{
    (void)state;
    char err[RG_ERRLEN];
    rg_model *m = NULL;
    if (rg_model_load("builtin:sensitivity", &m, err, sizeof err))
        fail_msg("%s", err);
    rg_params nominal;
    rg_model_nominal(m, &nominal, NULL);
    int64_t ends[END_N] = {0};
    uint64_t seed = 1;
    for (int integrator = 0; integrator < 2; integrator++)
        for (int substeps = 1; substeps <= 3; substeps += 2)
            for (int ground = 0; ground < 2; ground++) {
                rg_sim_opts o = {0.1, 8.0, integrator ? RG_RK4 : RG_EULER, substeps, ground};
                compare(&nominal, &o, seed++, 700, ends); // groups of 256 and a ragged last block
                o.duration = 0.04;                        // no step at all: the first row is the last
                compare(&nominal, &o, seed++, 9, ends);
            }
    rg_sim_opts one = {0.1, 3.0, RG_RK4, 1, 1};
    compare(&nominal, &one, seed++, 1, ends); // a batch of one
    for (int e = 0; e < END_N; e++)
        print_message("ending %d: %" PRId64 " flights\n", e, ends[e]);
    for (int e = 0; e < END_N; e++)
        if (ends[e] == 0)
            fail_msg("no flight ended in way %d (the draws must reach every ending)", e);
    rg_model_free(m);
}

static void batch_flights_reject_what_rg_simulate_rejects(void **state)
{
    (void)state;
    rg_params p;
    memset(&p, 0, sizeof p);
    rg_sim_result r;
    rg_sim_opts bad[] = {{0.0, 1.0, RG_RK4, 1, 0}, {0.1, -1.0, RG_RK4, 1, 0}, {0.1, INFINITY, RG_RK4, 1, 0},
                         {0.1, 1.0, RG_RK4, 0, 0}, {0.1, 1.0, 7, 1, 0},       {NAN, 1.0, RG_RK4, 1, 0}};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(rg_simulate(&p, &bad[i], NULL, NULL, NULL, &r), RG_EINVAL);
        assert_int_equal(rg_simulate_batch(&p, 1, &bad[i], &r), RG_EINVAL);
    }
    rg_sim_opts ok = {0.1, 1.0, RG_RK4, 1, 0};
    assert_int_equal(rg_simulate_batch(&p, -1, &ok, &r), RG_EINVAL);
    assert_int_equal(rg_simulate_batch(NULL, 0, &ok, NULL), RG_OK);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(batch_flights_are_rg_simulate_bit_for_bit_for_every_ending),
    cmocka_unit_test(batch_flights_reject_what_rg_simulate_rejects),
};

RG_TEST_MAIN(tests)
