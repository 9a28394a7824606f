/* Linearization about the paper's operating point (section II.F, Figures 7-10 and 35). */
#include <math.h>

#include "rocketgym/analysis.h"
#include "rocketgym/error.h"
#include "rocketgym/model.h"
#include "rocketgym/sim.h"
#include "runner.h"
#include "situation.h"

/* The paper's rocket, situation 1 (all engines), linearized analytically. */
static void paper(rg_params *p, rg_linear *lin, int situation)
{
    rg_model *m = NULL;
    char err[RG_ERRLEN];
    uint32_t mask;
    if (rg_model_load("builtin:paper", &m, err, sizeof err))
        fail_msg("%s", err);
    rg_model_nominal(m, p, NULL);
    assert_int_equal(rg_situation_mask(m, situation, &mask, err, sizeof err), 0);
    assert_int_equal(rg_linearize(p, mask, RG_JAC_ANALYTIC, lin), 0);
    rg_model_free(m);
}

static void linearize_paper_eigenvalues(void **state)
{
    (void)state;
    rg_params p;
    rg_linear lin;
    paper(&p, &lin, 1);
    // Figure 35: eight zeros, then -0.1481 +- 0.1481i and 0.1481 +- 0.1481i.
    for (int j = 0; j < 8; j++) {
        assert_true(fabs(lin.eig_re[j]) < 1e-9);
        assert_true(fabs(lin.eig_im[j]) < 1e-9);
    }
    const double sign_re[4] = {-1, -1, 1, 1}, sign_im[4] = {1, -1, 1, -1};
    for (int j = 0; j < 4; j++) {
        assert_true(fabs(lin.eig_re[8 + j] - sign_re[j] * 0.1481) < 5e-5);
        assert_true(fabs(lin.eig_im[8 + j] - sign_im[j] * 0.1481) < 5e-5);
    }
    // They solve lambda^4 = -(F_lat (h/2) / I_t)^2 exactly (the notes).
    double c = 1500.0 * 5.0 / 171000.0, mag = sqrt(c / 2.0);
    for (int j = 8; j < 12; j++) {
        assert_true(fabs(fabs(lin.eig_re[j]) - mag) < 1e-12);
        assert_true(fabs(fabs(lin.eig_im[j]) - mag) < 1e-12);
    }
    assert_false(lin.stable);
    assert_true(fabs(lin.max_real - 0.1481) < 5e-5);
}

static void linearize_paper_a_matrix_entries(void **state)
{
    (void)state;
    rg_params p;
    rg_linear lin;
    paper(&p, &lin, 1);
    // Figure 7's magnitudes: Fx/m = 8.7519, F_lat/m = 0.5967, F_lat (h/2) / I_t = 0.0439.
    const struct {
        int r, c;
        double v;
    } e[] = {
        {RG_VX, RG_PSI, -0.5967},
        {RG_VX, RG_THETA, 0.5967},
        {RG_VY, RG_PSI, 8.7519},
        {RG_VY, RG_PHI, -0.5967},
        {RG_VZ, RG_THETA, -8.7519},
        {RG_VZ, RG_PHI, 0.5967},
        {RG_DPSI, RG_PHI, -0.0439},
        {RG_DTHETA, RG_PHI, -0.0439},
        {RG_DPHI, RG_THETA, 0.0439},
        {RG_X, RG_VX, 1},
        {RG_Y, RG_VY, 1},
        {RG_Z, RG_VZ, 1},
        {RG_PSI, RG_DPSI, 1},
        {RG_THETA, RG_DTHETA, 1},
        {RG_PHI, RG_DPHI, 1},
    };
    int nonzero = 0;
    for (int r = 0; r < RG_NSTATE; r++)
        for (int c = 0; c < RG_NSTATE; c++)
            nonzero += lin.A[r][c] != 0;
    assert_int_equal(nonzero, (int)(sizeof e / sizeof e[0]));
    for (size_t i = 0; i < sizeof e / sizeof e[0]; i++) {
        double got = lin.A[e[i].r][e[i].c];
        if (fabs(got - e[i].v) > 5e-5)
            fail_msg("A[%s][%s] = %.6f, expected %.4f", rg_state_name(e[i].r), rg_state_name(e[i].c), got, e[i].v);
    }
    assert_true(fabs(lin.A[RG_VY][RG_PSI] - 22000.0 / 2513.74) < 1e-12);
}

static void linearize_paper_b_main_engine_entry(void **state)
{
    (void)state;
    rg_params p;
    rg_linear lin;
    paper(&p, &lin, 1);
    assert_int_equal(lin.n_inputs, 3);
    // Figure 8: 1.0e-03 * 0.3978 at Xdot for the main engine, nothing else in its column.
    assert_true(fabs(lin.B[RG_VX][0] - 3.978e-4) < 5e-8);
    for (int r = 0; r < RG_NSTATE; r++)
        if (r != RG_VX)
            assert_true(lin.B[r][0] == 0);
    // C picks X, Y, Z (Figure 9); D is zero (Figure 10).
    for (int o = 0; o < RG_NOUTPUT; o++)
        for (int j = 0; j < RG_NSTATE; j++)
            assert_true(lin.C[o][j] == (o == j ? 1.0 : 0.0));
    for (int o = 0; o < RG_NOUTPUT; o++)
        for (int i = 0; i < lin.n_inputs; i++)
            assert_true(lin.D[o][i] == 0);
}

static void linearize_paper_point_is_not_equilibrium(void **state)
{
    (void)state;
    rg_params p;
    rg_linear lin;
    paper(&p, &lin, 1);
    assert_false(lin.equilibrium);
    assert_true(fabs(lin.f0[RG_VX] - (22000.0 / 2513.74 - 9.81)) < 1e-12); // thrust below weight
    assert_true(fabs(lin.f0[RG_VY] - 1500.0 / 2513.74) < 1e-12);           // the thrusters push
    assert_true(fabs(lin.f0[RG_DPSI] - 7500.0 / 171000.0) < 1e-12);        // and turn it
    // Situation 2 with thrust set to the weight is a true equilibrium.
    paper(&p, &lin, 2);
    p.force[0][0] = p.mass * p.gravity;
    assert_int_equal(rg_linearize(&p, lin.mask, RG_JAC_ANALYTIC, &lin), 0);
    assert_true(lin.equilibrium);
    assert_true(lin.stable); // all eigenvalues zero: not unstable by the eigenvalue test
}

static double urand(rg_rng *r, double lo, double hi) { return lo + (hi - lo) * rg_rng_uniform(r); }

static void jacobian_analytic_matches_central_differences(void **state)
{
    (void)state;
    rg_params p;
    rg_linear lin;
    paper(&p, &lin, 1);
    // Give the engines offsets and odd directions so every moment component and coupling is exercised.
    p.position[0][1] = 0.3;
    p.position[1][2] = -0.4;
    p.force[2][0] = 200;
    rg_rng rng;
    rg_rng_seed(&rng, 42);
    for (int trial = 0; trial < 50; trial++) {
        double s[RG_NSTATE], u[RG_MAX_ENGINES] = {0};
        double Aa[RG_NSTATE][RG_NSTATE], Ac[RG_NSTATE][RG_NSTATE];
        double Ba[RG_NSTATE][RG_MAX_ENGINES], Bc[RG_NSTATE][RG_MAX_ENGINES];
        for (int j = 0; j < RG_NSTATE; j++)
            s[j] = trial == 0 ? lin.x0[j] : urand(&rng, j < RG_PSI ? -100 : -1.0, j < RG_PSI ? 100 : 1.0);
        if (trial)
            s[RG_THETA] = urand(&rng, -1.2, 1.2); // away from gimbal lock
        for (int i = 0; i < p.n_engines; i++)
            u[i] = trial == 0 ? lin.u0[i] : urand(&rng, 0, 25000);
        assert_int_equal(rg_jacobian(&p, s, u, RG_JAC_ANALYTIC, Aa, Ba), 0);
        assert_int_equal(rg_jacobian(&p, s, u, RG_JAC_CENTRAL, Ac, Bc), 0);
        for (int r = 0; r < RG_NSTATE; r++) {
            for (int c = 0; c < RG_NSTATE; c++)
                if (fabs(Aa[r][c] - Ac[r][c]) > 1e-6 * fmax(1.0, fabs(Aa[r][c])))
                    fail_msg("trial %d: A[%s][%s] analytic %.12g, central %.12g", trial, rg_state_name(r),
                             rg_state_name(c), Aa[r][c], Ac[r][c]);
            for (int i = 0; i < p.n_engines; i++)
                if (fabs(Ba[r][i] - Bc[r][i]) > 1e-9 * fmax(1e-3, fabs(Ba[r][i])))
                    fail_msg("trial %d: B[%s][%d] analytic %.12g, central %.12g", trial, rg_state_name(r), i, Ba[r][i],
                             Bc[r][i]);
        }
    }
}

typedef struct maxdiff {
    double d;
    int rows;
} maxdiff;

static int track(void *user, double t, const double nl[RG_NSTATE], const double li[RG_NSTATE])
{
    maxdiff *m = user;
    (void)t;
    for (int j = 0; j < RG_NSTATE; j++)
        m->d = fmax(m->d, fabs(nl[j] - li[j]));
    m->rows++;
    return 0;
}

static void linear_compare_matches_nonlinear_vertical_flight(void **state)
{
    (void)state;
    rg_params p;
    rg_linear lin;
    paper(&p, &lin, 2); // M1D only: vertical flight, where the linear model is exact
    rg_sim_opts o = {0.1, 15.0, RG_EULER, 1, 0};
    double u[RG_MAX_ENGINES] = {22000.0 * 1.5, 0, 0};
    maxdiff md = {0, 0};
    rg_sim_result r;
    assert_int_equal(rg_linear_compare(&p, &lin, u, &o, track, &md, &r), 0);
    assert_int_equal(md.rows, 151);
    assert_true(md.d < 1e-9);
    // 1.5 x 22000 N lifts: X(15 s) by Euler = a dt^2 n (n - 1) / 2.
    double a = 33000.0 / 2513.74 - 9.81;
    assert_true(fabs(r.final_state[RG_X] - a * 0.01 * 150 * 149 / 2) < 1e-6);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(linearize_paper_eigenvalues),
    cmocka_unit_test(linearize_paper_a_matrix_entries),
    cmocka_unit_test(linearize_paper_b_main_engine_entry),
    cmocka_unit_test(linearize_paper_point_is_not_equilibrium),
    cmocka_unit_test(jacobian_analytic_matches_central_differences),
    cmocka_unit_test(linear_compare_matches_nonlinear_vertical_flight),
};

RG_TEST_MAIN(tests)
