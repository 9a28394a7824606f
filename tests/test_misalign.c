/* The misalignment section against the closed form of the wrench: each episode's thrust
 * direction turned by at most the angle with |F| kept, the moment about the offset centre of mass,
 * and the draws' statistics over many episodes. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "rocketgym/rocketgym.h"
#include "runner.h"
#include "testutil.h"

static const double PI = 3.14159265358979323846;
static const double MASS = 2000, IT = 171000.0, IA = 451000.61, F = 30000, DT = 0.01;

/* A rocket in zero gravity whose main engine M1D (F along the axis at -5 m, always on) is
 * misaligned by up to angle_deg, its centre of mass offset by up to offset m; one Euler step. */
static rg_model *rocket(double angle_deg, double offset)
{
    char json[2048], err[RG_ERRLEN];
    snprintf(json, sizeof json,
             "{\"rocket\": {\"mass\": %.17g, \"inertia_transverse\": %.17g, \"inertia_axial\": %.17g},"
             " \"gravity\": 0,"
             " \"engines\": [{\"name\": \"M1D\", \"force\": [%.17g, 0, 0], \"position\": [-5, 0, 0],"
             " \"always_on\": true}, {\"name\": \"T2\", \"force\": [0, 0, 1500], \"position\": [5, 0, 0]}],"
             " \"sim\": {\"dt\": %.17g, \"duration\": 1, \"integrator\": \"euler\"},"
             " \"misalignment\": {\"angle\": %.17g, \"com_offset\": %.17g, \"engines\": [\"M1D\"]}}",
             MASS, IT, IA, F, DT, angle_deg, offset);
    rg_model *m = NULL;
    if (rg_model_parse(json, strlen(json), "misalignment", &m, err, sizeof err))
        fail_msg("%s", err);
    return m;
}

/* One Euler step from rest at zero angles gives the wrench back: v = F' dt / m, and the rates
 * dtheta = M_y dt / I_t, dpsi = M_z dt / I_t, dphi = M_x dt / I_a (eq. 2d-2f at rest). */
static void episode_wrench(rg_env *env, int next, double f[3], double mom[3])
{
    float obs[32], r;
    uint8_t term, trunc;
    double s[RG_NSTATE];
    assert_int_equal(next ? rg_env_reset_next(env, obs, NULL) : rg_env_reset(env, 7, obs, NULL), 0);
    assert_int_equal(tu_step(env, 0, obs, &r, &term, &trunc, NULL), 0);
    assert_int_equal(rg_env_state(env, s, NULL), 0);
    for (int i = 0; i < 3; i++)
        f[i] = MASS * s[RG_VX + i] / DT;
    mom[0] = IA * s[RG_DPHI] / DT;
    mom[1] = IT * s[RG_DTHETA] / DT;
    mom[2] = IT * s[RG_DPSI] / DT;
}

/* The moment is (r - c) x F' for a lateral offset c = (0, cy, cz): cy and cz follow from M_y and
 * M_z, and M_x must then be their closed form. */
static void offset_of(const double f[3], const double mom[3], double *cy, double *cz, double *mx_err)
{
    const double r[3] = {-5, 0, 0};
    double rf[3] = {r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]};
    double d[3] = {mom[0] - rf[0], mom[1] - rf[1], mom[2] - rf[2]}; // = -c x F'
    *cz = -d[1] / f[0];
    *cy = d[2] / f[0];
    *mx_err = fabs(d[0] + (*cy * f[2] - *cz * f[1]));
}

static void the_wrench_is_the_closed_form_of_a_turned_thrust_about_an_offset_centre(void **state)
{
    (void)state;
    const double angle = 0.25, offset = 0.05;
    rg_model *m = rocket(angle, offset);
    rg_env *env;
    assert_int_equal(rg_env_create(m, &env, NULL, 0), 0);
    const int n = 2000;
    double sum_angle = 0, sum_rho = 0, sum_dir[2] = {0, 0};
    for (int k = 0; k < n; k++) {
        double f[3], mom[3], cy, cz, err;
        episode_wrench(env, k > 0, f, mom);
        double len = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
        assert_true(fabs(len - F) < 1e-9 * F); // |F| kept
        double a = atan2(sqrt(f[1] * f[1] + f[2] * f[2]), f[0]) * 180 / PI;
        assert_true(a <= angle * (1 + 1e-9));
        offset_of(f, mom, &cy, &cz, &err);
        assert_true(err < 1e-9 * F);
        double rho = sqrt(cy * cy + cz * cz);
        assert_true(rho <= offset * (1 + 1e-6));
        sum_angle += a;
        sum_rho += rho;
        double lat = sqrt(f[1] * f[1] + f[2] * f[2]);
        if (lat > 0) {
            sum_dir[0] += f[1] / lat;
            sum_dir[1] += f[2] / lat;
        }
    }
    // Uniform draws: mean angle and distance half the largest (within 4 standard errors of a
    // uniform, max / sqrt(12 n)), directions with no preferred side (mean of the unit vector's
    // components within 4 / sqrt(2 n)).
    double se = 4.0 / sqrt(12.0 * n);
    assert_true(fabs(sum_angle / n - angle / 2) < se * angle);
    assert_true(fabs(sum_rho / n - offset / 2) < se * offset);
    assert_true(fabs(sum_dir[0] / n) < 4.0 / sqrt(2.0 * n));
    assert_true(fabs(sum_dir[1] / n) < 4.0 / sqrt(2.0 * n));
    rg_env_free(env);
    rg_model_free(m);
}

/* The same seed draws the same misalignment; the next episode another. */
static void misalignment_is_drawn_per_episode_from_the_seed(void **state)
{
    (void)state;
    rg_model *m = rocket(0.25, 0.05);
    rg_env *a, *b;
    assert_int_equal(rg_env_create(m, &a, NULL, 0), 0);
    assert_int_equal(rg_env_create(m, &b, NULL, 0), 0);
    double fa[3], ma[3], fb[3], mb[3], fc[3], mc[3];
    episode_wrench(a, 0, fa, ma);
    episode_wrench(b, 0, fb, mb);
    assert_memory_equal(fa, fb, sizeof fa);
    assert_memory_equal(ma, mb, sizeof ma);
    episode_wrench(a, 1, fc, mc);
    assert_true(fc[1] != fa[1] && mc[1] != ma[1]);
    rg_env_free(a);
    rg_env_free(b);
    rg_model_free(m);
}

/* Zero angle and offset leave the paper's wrench exactly: F along the axis, M = r x F = 0. */
static void zero_misalignment_leaves_the_wrench_exact(void **state)
{
    (void)state;
    rg_model *m = rocket(0, 0);
    rg_env *env;
    assert_int_equal(rg_env_create(m, &env, NULL, 0), 0);
    double f[3], mom[3];
    episode_wrench(env, 0, f, mom);
    assert_true(fabs(f[0] - F) < 1e-9 * F);
    assert_true(f[1] == 0 && f[2] == 0 && mom[0] == 0 && mom[1] == 0 && mom[2] == 0);
    rg_env_free(env);
    rg_model_free(m);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(the_wrench_is_the_closed_form_of_a_turned_thrust_about_an_offset_centre),
    cmocka_unit_test(misalignment_is_drawn_per_episode_from_the_seed),
    cmocka_unit_test(zero_misalignment_leaves_the_wrench_exact),
};

RG_TEST_MAIN(tests)
