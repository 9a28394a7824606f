/* Sobol indices (Saltelli design, Saltelli 2010 / Jansen estimators) and Spearman correlation. */
#include <math.h>
#include <stdlib.h>

#include "rocketgym/analysis.h"
#include "rocketgym/rng.h"
#include "runner.h"

static const double PI = 3.14159265358979323846;

static void draw_ishigami(void *user, rg_rng *rng, double *x)
{
    (void)user;
    for (int i = 0; i < 3; i++)
        x[i] = -PI + 2.0 * PI * rg_rng_uniform(rng);
}

/* Ishigami with a = 7, b = 0.1. */
static double ishigami(void *user, const double *x)
{
    (void)user;
    double s1 = sin(x[0]), s2 = sin(x[1]);
    return s1 + 7.0 * s2 * s2 + 0.1 * x[2] * x[2] * x[2] * x[2] * s1;
}

static void sobol_ishigami_within_confidence_intervals(void **state)
{
    (void)state;
    const int64_t n = 4096;
    const double S1[3] = {0.3139, 0.4424, 0.0}, ST[3] = {0.5576, 0.4424, 0.2437};
    double *y = malloc((size_t)n * 5 * sizeof *y);
    rg_sobol_index idx[3];
    assert_non_null(y);
    assert_int_equal(rg_saltelli_evaluate(3, 0, n, 2024, 2, draw_ishigami, ishigami, NULL, NULL, y), 0);
    assert_int_equal(rg_sobol_indices(3, n, y, 500, 0.95, 2024, 2, idx), 0);
    for (int i = 0; i < 3; i++) {
        print_message("x%d: S1 %.4f [%.4f, %.4f] (exact %.4f); ST %.4f [%.4f, %.4f] (exact %.4f)\n", i + 1, idx[i].S1,
                      idx[i].S1_lo, idx[i].S1_hi, S1[i], idx[i].ST, idx[i].ST_lo, idx[i].ST_hi, ST[i]);
        assert_true(idx[i].S1_lo <= S1[i] && S1[i] <= idx[i].S1_hi);
        assert_true(idx[i].ST_lo <= ST[i] && ST[i] <= idx[i].ST_hi);
        // Intervals of a useful width at this N, around the estimate.
        assert_true(idx[i].S1_hi - idx[i].S1_lo < 0.15 && idx[i].ST_hi - idx[i].ST_lo < 0.15);
        assert_true(idx[i].S1_lo <= idx[i].S1 && idx[i].S1 <= idx[i].S1_hi);
        assert_true(idx[i].ST_lo <= idx[i].ST && idx[i].ST <= idx[i].ST_hi);
    }
    free(y);
}

static void saltelli_shards_and_threads_give_identical_designs(void **state)
{
    (void)state;
    const int64_t n = 1000, w = 5;
    double *x1 = malloc((size_t)(n * w * 3) * sizeof(double)), *y1 = malloc((size_t)(n * w) * sizeof(double));
    double *x2 = malloc((size_t)(n * w * 3) * sizeof(double)), *y2 = malloc((size_t)(n * w) * sizeof(double));
    assert_true(x1 && y1 && x2 && y2);
    assert_int_equal(rg_saltelli_evaluate(3, 0, n, 7, 1, draw_ishigami, ishigami, NULL, x1, y1), 0);
    // Three shards, computed with different thread counts, concatenate to the whole.
    const int64_t cut[4] = {0, 1, 377, n};
    for (int s = 0; s < 3; s++)
        assert_int_equal(rg_saltelli_evaluate(3, cut[s], cut[s + 1], 7, s + 1, draw_ishigami, ishigami, NULL,
                                              x2 + cut[s] * w * 3, y2 + cut[s] * w),
                         0);
    assert_memory_equal(x1, x2, (size_t)(n * w * 3) * sizeof(double));
    assert_memory_equal(y1, y2, (size_t)(n * w) * sizeof(double));
    // The hybrid rows: AB_i is A with column i from B.
    for (int64_t j = 0; j < n; j++)
        for (int i = 0; i < 3; i++)
            for (int c = 0; c < 3; c++)
                assert_true(x1[(j * w + 2 + i) * 3 + c] == x1[(j * w + (c == i ? 1 : 0)) * 3 + c]);
    rg_sobol_index a[3], b[3];
    assert_int_equal(rg_sobol_indices(3, n, y1, 100, 0.95, 7, 1, a), 0);
    assert_int_equal(rg_sobol_indices(3, n, y1, 100, 0.95, 7, 2, b), 0);
    assert_memory_equal(a, b, sizeof a);
    free(x1);
    free(y1);
    free(x2);
    free(y2);
}

static void spearman_monotone_and_tied_data(void **state)
{
    (void)state;
    const double x[6] = {1, 2, 3, 4, 5, 6};
    const double up[6] = {0.1, 1, 8, 30, 31, 900}; // monotone, non-linear
    const double down[6] = {6, 5, 4, 3, 2, 1};
    const double tied[6] = {0, 0, 0, 1, 2, 3}; // ties share their average rank (2)
    const double flat[6] = {5, 5, 5, 5, 5, 5};
    assert_true(fabs(rg_spearman(x, up, 6) - 1.0) < 1e-15);
    assert_true(fabs(rg_spearman(x, down, 6) + 1.0) < 1e-15);
    // Ranks of tied: 2, 2, 2, 4, 5, 6 against 1..6: rho = 15.5 / sqrt(17.5 * 15.5).
    assert_true(fabs(rg_spearman(x, tied, 6) - 15.5 / sqrt(17.5 * 15.5)) < 1e-14);
    assert_true(isnan(rg_spearman(x, flat, 6)));
    assert_true(isnan(rg_spearman(x, up, 1)));
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(sobol_ishigami_within_confidence_intervals),
    cmocka_unit_test(saltelli_shards_and_threads_give_identical_designs),
    cmocka_unit_test(spearman_monotone_and_tied_data),
};

RG_TEST_MAIN(tests)
