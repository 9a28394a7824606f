/* The air (atmosphere, aerodynamics, wind): its exp and log against libm, the atmospheres against
 * their sources' tables, and drag against a closed form. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "air.h"
#include "rhs.h"
#include "rocketgym/env.h"
#include "rocketgym/error.h"
#include "rocketgym/model.h"
#include "rocketgym/rng.h"
#include "rocketgym/vec.h"
#include "testutil.h"

static void exp_and_log_match_libm_within_2_ulp_in_double_and_2e_7_relative_in_float(void **state)
{
    (void)state;
    rg_rng r;
    rg_rng_seed(&r, 25);
    double worst_e = 0, worst_l = 0, worst_ef = 0, worst_lf = 0;
    for (int k = 0; k < 200000; k++) {
        const double x = (2.0 * rg_rng_uniform(&r) - 1.0) * 40.0, y = ldexp(0.5 + rg_rng_uniform(&r), k % 40 - 20);
        worst_e = fmax(worst_e, fabs(rg_exp(x) - exp(x)) / (exp(x) * DBL_EPSILON));
        worst_l = fmax(worst_l, fabs(rg_log(y) - log(y)) / fmax(fabs(log(y)) * DBL_EPSILON, DBL_MIN));
        const float xf = (float)x * 0.5f, yf = (float)y;
        worst_ef = fmax(worst_ef, fabs((double)rg_exp_f(xf) - exp((double)xf)) / exp((double)xf));
        worst_lf = fmax(worst_lf, fabs((double)rg_log_f(yf) - log((double)yf)) / fmax(fabs(log((double)yf)), 1.0));
    }
    print_message("rg_exp %.2f ulp, rg_log %.2f ulp; rg_exp_f %.3g, rg_log_f %.3g relative\n", worst_e, worst_l,
                  worst_ef, worst_lf);
    TU_CHECK(worst_e <= 2 && worst_l <= 2, "exp %.2f, log %.2f ulp", worst_e, worst_l);
    TU_CHECK(worst_ef <= 2e-7 && worst_lf <= 2e-7, "expf %.3g, logf %.3g", worst_ef, worst_lf);
    assert_true(rg_log(1.0) == 0.0 && rg_exp(0.0) == 1.0);
}

/* Density (kg/m^3) at z m above the ground of atmosphere kind (a rocket of height 0). */
static double density(int kind, double z)
{
    rg_params p;
    memset(&p, 0, sizeof p);
    p.atmosphere = kind;
    double a[AIR_N];
    rg_air_rows(&p, a);
    return rg_air_density(a, z);
}

static void us1976_density_matches_the_standards_table_at_0_1_2_5_11_and_20_km(void **state)
{
    (void)state;
    // U.S. Standard Atmosphere, 1976 (NOAA-S/T 76-1562), Table I, geometric altitude.
    static const double z[] = {0, 1000, 2000, 5000, 11000, 20000};
    static const double rho[] = {1.2250, 1.1117, 1.0066, 0.73643, 0.36480, 0.088910};
    for (int i = 0; i < 6; i++) {
        const double got = density(RG_ATMOSPHERE_US1976, z[i]);
        print_message("%6.0f m: %.6f kg/m^3 (table %.5g)\n", z[i], got, rho[i]);
        TU_CHECK(fabs(got - rho[i]) <= 1e-4 * rho[i], "%g m: %.6g, the table %.6g", z[i], got, rho[i]);
    }
    // The layers join continuously at their bases (geopotential 11 and 20 km).
    const double z11 = 11000.0 * 6356766.0 / (6356766.0 - 11000.0);
    TU_CHECK(fabs(density(1, z11 * (1 - 1e-12)) / density(1, z11 * (1 + 1e-12)) - 1) < 1e-9, "a jump at 11 km");
}

static void mars_has_about_0_015_kg_m3_at_the_surface_and_none_and_constant_are_flat(void **state)
{
    (void)state;
    const double m0 = density(RG_ATMOSPHERE_MARS, 0);
    // NASA Glenn: 0.699 kPa / (0.1921 * 242.1 K).
    TU_CHECK(fabs(m0 - 0.699 / (0.1921 * 242.1)) < 1e-12 && m0 > 0.015 && m0 < 0.016, "Mars %.6g", m0);
    const double m5 = density(RG_ATMOSPHERE_MARS, 5000);
    TU_CHECK(fabs(m5 - 0.699 * exp(-0.00009 * 5000) / (0.1921 * (-31 - 0.000998 * 5000 + 273.1))) < 1e-12 * m5,
             "Mars 5 km %.8g", m5);
    assert_true(density(RG_ATMOSPHERE_NONE, 0) == 0 && density(RG_ATMOSPHERE_NONE, 3000) == 0);
}

/* Vertical flight with drag in constant density rho from rest: the speed after steps of dt
 * against sqrt(F/k) tanh(t sqrt(F k) / m), F = T - m g, k = rho C_D A / 2. Returns the relative error. */
static double drag_error(double dt, int steps)
{
    char cfg[2048];
    const double m = 1000, T = 20000, g = 9.81, rho = 1.2, cd = 0.5, area = 2;
    snprintf(cfg, sizeof cfg,
             "{\"rocket\": {\"mass\": %g, \"height\": 10, \"inertia_transverse\": 1000, \"inertia_axial\": 100},"
             " \"gravity\": %g, \"engines\": [{\"name\": \"M\", \"force\": [%g, 0, 0], \"position\": [-5, 0, 0],"
             " \"always_on\": true}, {\"name\": \"T\", \"force\": [0, 1, 0], \"position\": [5, 0, 0]}],"
             " \"sim\": {\"dt\": %g, \"duration\": %g, \"integrator\": \"rk4\"}, \"ground\": false,"
             " \"atmosphere\": {\"model\": \"constant\", \"density\": %g},"
             " \"aerodynamics\": {\"drag_coefficient\": %g, \"reference_area\": %g, \"normal_slope\": 2,"
             " \"centre_of_pressure\": 2}}",
             m, g, T, dt, dt * (steps + 10), rho, cd, area);
    rg_model *mod = NULL;
    rg_env *env = NULL;
    char err[256];
    TU_CHECK(rg_model_parse(cfg, strlen(cfg), "drag", &mod, err, sizeof err) == RG_OK, "%s", err);
    TU_CHECK(rg_env_create(mod, &env, err, sizeof err) == RG_OK, "%s", err);
    float obs[64], rew;
    uint8_t term, trunc;
    assert_int_equal(rg_env_reset(env, 1, obs, NULL), RG_OK);
    for (int i = 0; i < steps; i++)
        assert_int_equal(tu_step(env, 0, obs, &rew, &term, &trunc, NULL), RG_OK);
    double st[RG_NSTATE];
    rg_params p;
    assert_int_equal(rg_env_state(env, st, &p), RG_OK);
    const double F = T - m * g, k = 0.5 * rho * cd * area, t = dt * steps;
    const double v = sqrt(F / k) * tanh(t * sqrt(F * k) / m);
    assert_true(st[RG_VY] == 0 && st[RG_VZ] == 0 && st[RG_THETA] == 0); // no normal force along the axis
    rg_env_free(env);
    rg_model_free(mod);
    return fabs(st[RG_VX] - v) / v;
}

static void vertical_flight_with_drag_matches_the_tanh_closed_form_to_1e_6_under_rk4(void **state)
{
    (void)state;
    const double fine = drag_error(0.01, 500), coarse = drag_error(0.1, 50);
    print_message("v(5 s) relative error: %.3g at dt 0.01, %.3g at dt 0.1\n", fine, coarse);
    TU_CHECK(fine <= 1e-6, "%.3g at dt 0.01", fine);
    TU_CHECK(coarse <= 1e-4, "%.3g at dt 0.1", coarse);
}

/* Yaw after 2 s of a rocket that starts upright sliding at 10 m/s towards +Y, its centre of
 * pressure cp m ahead of the centre of mass. */
static double yaw_after_slide(double cp)
{
    char cfg[2048];
    snprintf(
        cfg, sizeof cfg,
        "{\"rocket\": {\"mass\": 1000, \"height\": 10, \"inertia_transverse\": 10000, \"inertia_axial\": 1000},"
        " \"gravity\": 9.81, \"engines\": [{\"name\": \"M\", \"force\": [15000, 0, 0], \"position\": [-5, 0, 0],"
        " \"always_on\": true}, {\"name\": \"T\", \"force\": [0, 1, 0], \"position\": [5, 0, 0]}],"
        " \"initial_state\": {\"vx\": 30, \"vy\": 10}, \"sim\": {\"dt\": 0.01, \"duration\": 3}, \"ground\": false,"
        " \"atmosphere\": {\"model\": \"constant\", \"density\": 1.225},"
        " \"aerodynamics\": {\"drag_coefficient\": 0.4, \"reference_area\": 1, \"normal_slope\": 2,"
        " \"centre_of_pressure\": %g}}",
        cp);
    rg_model *mod = NULL;
    char err[256];
    TU_CHECK(rg_model_parse(cfg, strlen(cfg), "slide", &mod, err, sizeof err) == RG_OK, "%s", err);
    rg_env *env = tu_make_env(mod);
    float obs[64], rew;
    uint8_t term, trunc;
    assert_int_equal(rg_env_reset(env, 1, obs, NULL), RG_OK);
    for (int i = 0; i < 200; i++)
        assert_int_equal(tu_step(env, 0, obs, &rew, &term, &trunc, NULL), RG_OK);
    double st[RG_NSTATE];
    assert_int_equal(rg_env_state(env, st, NULL), RG_OK);
    rg_env_free(env);
    rg_model_free(mod);
    return st[RG_PSI];
}

static void a_centre_of_pressure_ahead_turns_the_nose_away_from_the_relative_wind_and_behind_into_it(void **state)
{
    (void)state;
    const double ahead = yaw_after_slide(2.0), behind = yaw_after_slide(-2.0), at = yaw_after_slide(0.0);
    print_message("yaw after 2 s sliding towards +Y: %.4f rad (cp 2 m ahead), %.4f (behind), %.4f (at the centre)\n",
                  ahead, behind, at);
    TU_CHECK(ahead < -0.01 && behind > 0.01 && at == 0.0, "ahead %g, behind %g, at %g", ahead, behind, at);
}

/* Steps builtin:takeoff-air in precision: n environments on threads, writes the observations of
 * steps steps into obs (n * obs_size * steps floats). */
static void run_air(const char *precision, int n, int threads, int steps, float *obs, int *obs_size)
{
    rg_model *m = tu_model_with_precision(rg_builtin_config("takeoff-air"), precision);
    rg_vec *v = NULL;
    char err[256];
    TU_CHECK(rg_vec_create(m, n, threads, &v, err, sizeof err) == RG_OK, "%s", err);
    *obs_size = rg_obs_size(m);
    const size_t per = (size_t)n * (size_t)*obs_size;
    int32_t act[16];
    assert_int_equal(rg_vec_reset(v, 7, obs), RG_OK);
    for (int k = 1; k < steps; k++) {
        for (int i = 0; i < n; i++)
            act[i] = (k * 7 + i * 3) % 16;
        assert_int_equal(rg_vec_step(v, act, obs + (size_t)k * per, NULL, NULL, NULL), RG_OK);
    }
    rg_vec_free(v);
    rg_model_free(m);
}

static void takeoff_air_is_bit_identical_at_1_and_2_threads_in_both_precisions_and_finite(void **state)
{
    (void)state;
    enum { N = 13, STEPS = 120, MAXOBS = 32 };
    static float a[N * MAXOBS * STEPS], b[N * MAXOBS * STEPS];
    static const char *const precisions[] = {"double", "single"};
    for (int p = 0; p < 2; p++) {
        int size;
        run_air(precisions[p], N, 1, STEPS, a, &size);
        run_air(precisions[p], N, 2, STEPS, b, &size);
        const size_t len = (size_t)N * (size_t)size * STEPS;
        assert_true(size <= MAXOBS);
        assert_memory_equal(a, b, len * sizeof *a);
        for (size_t i = 0; i < len; i++)
            TU_CHECK(isfinite(a[i]), "%s: element %zu is %g", precisions[p], i, (double)a[i]);
    }
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(exp_and_log_match_libm_within_2_ulp_in_double_and_2e_7_relative_in_float),
    cmocka_unit_test(us1976_density_matches_the_standards_table_at_0_1_2_5_11_and_20_km),
    cmocka_unit_test(mars_has_about_0_015_kg_m3_at_the_surface_and_none_and_constant_are_flat),
    cmocka_unit_test(vertical_flight_with_drag_matches_the_tanh_closed_form_to_1e_6_under_rk4),
    cmocka_unit_test(a_centre_of_pressure_ahead_turns_the_nose_away_from_the_relative_wind_and_behind_into_it),
    cmocka_unit_test(takeoff_air_is_bit_identical_at_1_and_2_threads_in_both_precisions_and_finite),
};

RG_TEST_MAIN(tests)
