/* The sensors section: the noise's statistics, a gyro bias constant over an episode, a latency
 * that shifts the observation by exactly its steps, and the truth kept in the state and the info. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "rocketgym/rocketgym.h"
#include "runner.h"
#include "testutil.h"

/* The paper's rocket off the pad with the given sensors section (its JSON text, or "" for none). */
static rg_model *rocket(const char *sensors, double gravity)
{
    char json[2048], err[RG_ERRLEN];
    snprintf(json, sizeof json,
             "{\"rocket\": {\"mass\": 2513.74, \"inertia_transverse\": 171000.0, \"inertia_axial\": 451000.61},"
             " \"gravity\": %.17g,"
             " \"engines\": [{\"name\": \"M1D\", \"force\": [22000, 0, 0], \"position\": [-5, 0, 0],"
             " \"always_on\": true}, {\"name\": \"T1\", \"force\": [0, 1500, 0], \"position\": [5, 0, 0]},"
             " {\"name\": \"T2\", \"force\": [0, 0, 1500], \"position\": [5, 0, 0]}],"
             " \"sim\": {\"dt\": 0.1, \"duration\": 10, \"integrator\": \"rk4\"}%s%s}",
             gravity, *sensors ? ", \"sensors\": " : "", sensors);
    rg_model *m = NULL;
    if (rg_model_parse(json, strlen(json), "sensors", &m, err, sizeof err))
        fail_msg("%s", err);
    return m;
}

enum { X = 0, Y = 1, VX = 3, TIME_LEFT = 12, P = 15, R = 17, NOBS = 18 };

/* The noise of x and y (the two halves of each Box-Muller pair) over 10000 steps of flights (the
 * truth read from the state): zero mean, the configured variance and no correlation, within 4
 * standard errors; vx, without noise, is the truth. */
static void noise_has_the_configured_mean_and_variance(void **state)
{
    (void)state;
    const double sx = 0.5;
    rg_model *m = rocket("{\"noise\": {\"x\": 0.5, \"y\": 0.5}}", 9.81);
    rg_env *env;
    assert_int_equal(rg_env_create(m, &env, NULL, 0), 0);
    float obs[NOBS], r;
    uint8_t term = 0, trunc = 0;
    double sum[2] = {0, 0}, sum2[2] = {0, 0}, cross = 0;
    long n = 0;
    assert_int_equal(rg_env_reset(env, 3, obs, NULL), 0);
    while (n < 10000) {
        if (term || trunc)
            assert_int_equal(rg_env_reset_next(env, obs, NULL), 0);
        assert_int_equal(tu_step(env, (int32_t)(n % 4), obs, &r, &term, &trunc, NULL), 0);
        double s[RG_NSTATE];
        assert_int_equal(rg_env_state(env, s, NULL), 0);
        double ex[2] = {(double)obs[X] - s[RG_X], (double)obs[Y] - s[RG_Y]};
        assert_true(obs[VX] == (float)s[RG_VX]); // no noise configured: the truth
        for (int k = 0; k < 2; k++) {
            sum[k] += ex[k];
            sum2[k] += ex[k] * ex[k];
        }
        cross += ex[0] * ex[1];
        n++;
    }
    for (int k = 0; k < 2; k++) {
        double mean = sum[k] / (double)n, var = sum2[k] / (double)n - mean * mean;
        print_message("%s noise: mean %.4g, std %.4g (configured %g)\n", k ? "y" : "x", mean, sqrt(var), sx);
        assert_true(fabs(mean) < 4 * sx / sqrt((double)n));
        assert_true(fabs(var - sx * sx) < 4 * sx * sx * sqrt(2.0 / (double)n));
    }
    assert_true(fabs(cross / (double)n) < 4 * sx * sx / sqrt((double)n));
    rg_env_free(env);
    rg_model_free(m);
}

/* With a gyro bias and no noise, the body rates a rocket at rest reports are its episode's bias,
 * the same at every step, another in the next episode, with the configured spread. */
static void gyro_bias_is_constant_over_an_episode(void **state)
{
    (void)state;
    const double sb = 0.0087;
    rg_model *m = rocket("{\"gyro_bias\": 0.0087}", 0);
    rg_env *env;
    assert_int_equal(rg_env_create(m, &env, NULL, 0), 0);
    float obs[NOBS], first[NOBS], r;
    uint8_t term, trunc;
    double sum2 = 0;
    const int episodes = 2000;
    for (int e = 0; e < episodes; e++) {
        assert_int_equal(e ? rg_env_reset_next(env, first, NULL) : rg_env_reset(env, 5, first, NULL), 0);
        for (int k = 0; k < 5; k++) {
            assert_int_equal(tu_step(env, 0, obs, &r, &term, &trunc, NULL), 0);
            for (int j = P; j <= R; j++)
                assert_true(obs[j] == first[j]); // at rest, no torque: the bias alone
        }
        for (int j = P; j <= R; j++)
            sum2 += (double)first[j] * (double)first[j];
    }
    double sd = sqrt(sum2 / (3.0 * episodes));
    print_message("gyro bias: std %.4g (configured %g)\n", sd, sb);
    assert_true(fabs(sd - sb) < 4 * sb / sqrt(2.0 * 3 * episodes));
    rg_env_free(env);
    rg_model_free(m);
}

/* A latency of k steps reports at step n what the sensors read at step n - k (the first
 * observation before that); time_left is current; the state and the info stay the truth. */
static void latency_shifts_the_observation_by_exactly_its_steps(void **state)
{
    (void)state;
    for (int k = 1; k <= 4; k++) {
        char sec[64];
        snprintf(sec, sizeof sec, "{\"latency\": %d}", k);
        rg_model *m0 = rocket("{\"latency\": 0}", 9.81), *mk = rocket(sec, 9.81);
        rg_env *a, *b;
        assert_int_equal(rg_env_create(m0, &a, NULL, 0), 0);
        assert_int_equal(rg_env_create(mk, &b, NULL, 0), 0);
        float hist[64][NOBS], obs[NOBS], r;
        uint8_t term, trunc;
        rg_info ia, ib;
        assert_int_equal(rg_env_reset(a, 9, hist[0], NULL), 0);
        assert_int_equal(rg_env_reset(b, 9, obs, NULL), 0);
        assert_memory_equal(hist[0], obs, sizeof obs);
        for (int n = 1; n < 40; n++) {
            int32_t act = (int32_t)((n / 3) % 4);
            assert_int_equal(tu_step(a, act, hist[n], &r, &term, &trunc, &ia), 0);
            assert_int_equal(tu_step(b, act, obs, &r, &term, &trunc, &ib), 0);
            const float *want = hist[n - k >= 0 ? n - k : 0];
            for (int j = 0; j < NOBS; j++)
                assert_true(obs[j] == (j == TIME_LEFT ? hist[n][j] : want[j]));
            double sa[RG_NSTATE], sb[RG_NSTATE];
            assert_int_equal(rg_env_state(a, sa, NULL), 0);
            assert_int_equal(rg_env_state(b, sb, NULL), 0);
            assert_memory_equal(sa, sb, sizeof sa);
            assert_true(ib.altitude == sb[RG_X] && ia.altitude == ib.altitude && ia.tilt == ib.tilt);
        }
        rg_env_free(a);
        rg_env_free(b);
        rg_model_free(m0);
        rg_model_free(mk);
    }
}

/* The same seed gives the same noisy observations; the info keeps the true altitude. */
static void sensors_are_deterministic_per_seed_and_the_info_is_the_truth(void **state)
{
    (void)state;
    rg_model *m = rocket("{\"noise\": {\"x\": 0.5, \"p\": 0.001}, \"gyro_bias\": 0.0087, \"latency\": 1}", 9.81);
    rg_env *a, *b;
    assert_int_equal(rg_env_create(m, &a, NULL, 0), 0);
    assert_int_equal(rg_env_create(m, &b, NULL, 0), 0);
    float oa[NOBS], ob[NOBS], r;
    uint8_t term, trunc;
    rg_info info;
    assert_int_equal(rg_env_reset(a, 11, oa, NULL), 0);
    assert_int_equal(rg_env_reset(b, 11, ob, NULL), 0);
    int differs = 0;
    for (int n = 0; n < 30; n++) {
        assert_int_equal(tu_step(a, 1, oa, &r, &term, &trunc, &info), 0);
        assert_int_equal(tu_step(b, 1, ob, &r, &term, &trunc, NULL), 0);
        assert_memory_equal(oa, ob, sizeof oa);
        double s[RG_NSTATE];
        assert_int_equal(rg_env_state(a, s, NULL), 0);
        assert_true(info.altitude == s[RG_X]);
        differs |= oa[X] != (float)s[RG_X];
    }
    assert_true(differs);
    rg_env_free(a);
    rg_env_free(b);
    rg_model_free(m);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(noise_has_the_configured_mean_and_variance),
    cmocka_unit_test(gyro_bias_is_constant_over_an_episode),
    cmocka_unit_test(latency_shifts_the_observation_by_exactly_its_steps),
    cmocka_unit_test(sensors_are_deterministic_per_seed_and_the_info_is_the_truth),
};

RG_TEST_MAIN(tests)
