/* The equations of motion, the integrators and the launch pad against closed forms, symmetries,
 * conservation laws and convergence orders. */
#include <math.h>
#include <stdlib.h>

#include "rhs.h"
#include "rocketgym/rocketgym.h"
#include "runner.h"
#include "situation.h"

static const double PI = 3.14159265358979323846;

/* The paper's rocket (builtin:paper) at its nominal values. */
static rg_model *paper_model(rg_params *p)
{
    char err[RG_ERRLEN];
    rg_model *m = NULL;
    if (rg_model_load("builtin:paper", &m, err, sizeof err))
        fail_msg("%s", err);
    rg_model_nominal(m, p, NULL);
    return m;
}

static uint32_t situation(const rg_model *m, int n)
{
    char err[RG_ERRLEN];
    uint32_t mask = 0;
    if (rg_situation_mask(m, n, &mask, err, sizeof err))
        fail_msg("%s", err);
    return mask;
}

/* Flies p under a constant mask; returns the result (asserting success). */
static rg_sim_result fly(const rg_params *p, const rg_sim_opts *o, uint32_t mask, rg_row_fn row, void *user)
{
    rg_schedule s;
    rg_sim_result r;
    assert_int_equal(rg_schedule_constant(&s, mask), 0);
    assert_int_equal(rg_simulate(p, o, &s, row, user, &r), 0);
    rg_schedule_free(&s);
    return r;
}

/* ---- 1. vertical flight against closed forms ---- */

typedef struct vertical_check {
    double a; // net vertical acceleration
    double dt;
    int integrator;
    long rows;
    double worst; // largest scaled error seen
} vertical_check;

static int vertical_row(void *user, double t, const double s[RG_NSTATE], const double ds[RG_NSTATE], uint32_t mask)
{
    (void)ds, (void)mask;
    vertical_check *c = user;
    double n = (double)c->rows, x, v;
    if (c->integrator == RG_RK4) {
        x = 0.5 * c->a * t * t;
        v = c->a * t;
    } else {
        x = c->a * c->dt * c->dt * n * (n - 1) / 2; // sum of h * v_k, v_k = a h k
        v = c->a * c->dt * n;
    }
    double ex = fabs(s[RG_X] - x) / fmax(1.0, fabs(x));
    double ev = fabs(s[RG_VX] - v) / fmax(1.0, fabs(v));
    c->worst = fmax(c->worst, fmax(ex, ev));
    for (int j = 0; j < RG_NSTATE; j++)
        if (j != RG_X && j != RG_VX && s[j] != 0.0)
            fail_msg("t = %g: %s = %g, expected exactly 0 in vertical flight", t, rg_state_name(j), s[j]);
    c->rows++;
    return 0;
}

static void vertical_flight(int integrator, double mass)
{
    rg_params p;
    rg_model *m = paper_model(&p);
    p.mass = mass;
    rg_sim_opts o = {0.1, 15.0, integrator, 1, 0};
    vertical_check c = {22000.0 / mass - p.gravity, o.dt, integrator, 0, 0.0};
    rg_sim_result r = fly(&p, &o, situation(m, 2), vertical_row, &c);
    assert_int_equal(r.failure, RG_FAILURE_NONE);
    assert_int_equal(c.rows, 151);
    if (c.worst > 1e-9)
        fail_msg("%s: vertical flight off its closed form by %g (relative)", integrator == RG_RK4 ? "rk4" : "euler",
                 c.worst);
    rg_model_free(m);
}

static void rk4_vertical_flight_matches_half_a_t_squared(void **state)
{
    (void)state;
    vertical_flight(RG_RK4, 2513.74); // the paper's rocket sinks (F < mg)
    vertical_flight(RG_RK4, 1000.0);  // a light one rises
}

static void euler_vertical_flight_matches_its_closed_form(void **state)
{
    (void)state;
    vertical_flight(RG_EULER, 2513.74);
    vertical_flight(RG_EULER, 1000.0);
}

/* ---- 2. the paper's situations stay in their planes ---- */

typedef struct plane_check {
    const int *zero; // indices that must stay exactly 0, ended by -1
    long rows;
} plane_check;

static int plane_row(void *user, double t, const double s[RG_NSTATE], const double ds[RG_NSTATE], uint32_t mask)
{
    (void)ds, (void)mask;
    plane_check *c = user;
    for (const int *j = c->zero; *j >= 0; j++)
        if (s[*j] != 0.0)
            fail_msg("t = %g: %s = %.17g, expected exactly 0", t, rg_state_name(*j), s[*j]);
    c->rows++;
    return 0;
}

/* Flies situation n of builtin:paper with both integrators; zero[] must stay exactly 0 and
 * moving[] must end non-zero. */
static void situation_plane(int n, const int *zero, const int *moving)
{
    rg_params p;
    rg_task task;
    rg_model *m = paper_model(&p);
    rg_model_nominal(m, &p, &task);
    for (int integ = RG_EULER; integ <= RG_RK4; integ++) {
        rg_sim_opts o;
        rg_sim_opts_from_model(m, &task, &o);
        o.integrator = integ;
        plane_check c = {zero, 0};
        rg_sim_result r = fly(&p, &o, situation(m, n), plane_row, &c);
        assert_int_equal(r.failure, RG_FAILURE_NONE);
        assert_int_equal(c.rows, 151);
        for (const int *j = moving; *j >= 0; j++)
            if (!(fabs(r.final_state[*j]) > 1e-3))
                fail_msg("situation %d: %s ended at %g, expected it to move", n, rg_state_name(*j), r.final_state[*j]);
    }
    rg_model_free(m);
}

static void situation_2_keeps_y_z_and_every_angle_exactly_zero(void **state)
{
    (void)state;
    static const int zero[] = {RG_Y, RG_Z, RG_VY, RG_VZ, RG_PSI, RG_THETA, RG_PHI, RG_DPSI, RG_DTHETA, RG_DPHI, -1};
    static const int moving[] = {RG_X, RG_VX, -1};
    situation_plane(2, zero, moving);
}

static void situation_3_moves_only_in_y_and_yaw(void **state)
{
    (void)state;
    static const int zero[] = {RG_Z, RG_VZ, RG_THETA, RG_PHI, RG_DTHETA, RG_DPHI, -1};
    static const int moving[] = {RG_Y, RG_VY, RG_PSI, RG_DPSI, -1};
    situation_plane(3, zero, moving);
}

static void situation_4_moves_only_in_z_and_pitch(void **state)
{
    (void)state;
    static const int zero[] = {RG_Y, RG_VY, RG_PSI, RG_PHI, RG_DPSI, RG_DPHI, -1};
    static const int moving[] = {RG_Z, RG_VZ, RG_THETA, RG_DTHETA, -1};
    situation_plane(4, zero, moving);
}

static void lateral_thrusters_give_the_papers_moments(void **state)
{
    (void)state;
    rg_params p;
    rg_model *m = paper_model(&p);
    double F[3], M[3];
    rg_wrench(&p, 1u << rg_model_engine_index(m, "T1"), F, M);
    assert_true(F[0] == 0 && F[1] == 1500 && F[2] == 0);
    assert_true(M[0] == 0 && M[1] == 0 && M[2] == 7500);
    rg_wrench(&p, 1u << rg_model_engine_index(m, "T2"), F, M);
    assert_true(F[0] == 0 && F[1] == 0 && F[2] == 1500);
    assert_true(M[0] == 0 && M[1] == -7500 && M[2] == 0);
    rg_wrench(&p, 1u << rg_model_engine_index(m, "M1D"), F, M);
    assert_true(F[0] == 22000 && F[1] == 0 && F[2] == 0);
    assert_true(M[0] == 0 && M[1] == 0 && M[2] == 0);
    rg_model_free(m);
}

/* ---- 3. rotation ---- */

static double uniform(rg_rng *r, double lo, double hi) { return lo + (hi - lo) * rg_rng_uniform(r); }

static void random_attitude(rg_rng *r, double s[RG_NSTATE])
{
    for (int j = 0; j < RG_NSTATE; j++)
        s[j] = uniform(r, -50, 50);
    s[RG_PSI] = uniform(r, -PI, PI);
    s[RG_THETA] = uniform(r, -1.5, 1.5);
    s[RG_PHI] = uniform(r, -PI, PI);
    s[RG_DPSI] = uniform(r, -1, 1);
    s[RG_DTHETA] = uniform(r, -1, 1);
    s[RG_DPHI] = uniform(r, -1, 1);
}

static void thrust_magnitude_is_preserved_for_random_orientations(void **state)
{
    (void)state;
    rg_params p;
    rg_model *m = paper_model(&p);
    rg_rng rng;
    rg_rng_seed(&rng, 12345);
    for (int i = 0; i < 20000; i++) {
        double s[RG_NSTATE], ds[RG_NSTATE];
        double F[3] = {uniform(&rng, -30000, 30000), uniform(&rng, -3000, 3000), uniform(&rng, -3000, 3000)};
        double M[3] = {uniform(&rng, -1e4, 1e4), uniform(&rng, -1e4, 1e4), uniform(&rng, -1e4, 1e4)};
        random_attitude(&rng, s);
        rg_derivative(&p, F, M, s, ds);
        double ax = ds[RG_VX] + p.gravity, ay = ds[RG_VY], az = ds[RG_VZ];
        double lhs = p.mass * sqrt(ax * ax + ay * ay + az * az);
        double rhs = sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]);
        if (fabs(lhs - rhs) > 1e-12 * rhs)
            fail_msg("psi %g theta %g phi %g: m |a + g e_x| = %.15g but |F| = %.15g", s[RG_PSI], s[RG_THETA], s[RG_PHI],
                     lhs, rhs);
        // The body axis (F along x only) points along R e_x = (c psi c theta, s psi c theta, -s theta).
        double Fx[3] = {1000.0, 0, 0};
        rg_derivative(&p, Fx, M, s, ds);
        double k = 1000.0 / p.mass;
        assert_true(fabs((ds[RG_VX] + p.gravity) - k * cos(s[RG_PSI]) * cos(s[RG_THETA])) < 1e-12);
        assert_true(fabs(ds[RG_VY] - k * sin(s[RG_PSI]) * cos(s[RG_THETA])) < 1e-12);
        assert_true(fabs(ds[RG_VZ] + k * sin(s[RG_THETA])) < 1e-12);
    }
    rg_model_free(m);
}

static void rotation_is_the_zyx_product_and_orthonormal(void **state)
{
    (void)state;
    rg_rng rng;
    rg_rng_seed(&rng, 7);
    for (int i = 0; i < 5000; i++) {
        double ps = uniform(&rng, -PI, PI), th = uniform(&rng, -1.5, 1.5), ph = uniform(&rng, -PI, PI);
        double Rz[3][3] = {{cos(ps), -sin(ps), 0}, {sin(ps), cos(ps), 0}, {0, 0, 1}};
        double Ry[3][3] = {{cos(th), 0, sin(th)}, {0, 1, 0}, {-sin(th), 0, cos(th)}};
        double Rx[3][3] = {{1, 0, 0}, {0, cos(ph), -sin(ph)}, {0, sin(ph), cos(ph)}};
        double T[3][3] = {{0}}, W[3][3] = {{0}}, R[3][3];
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++)
                for (int c = 0; c < 3; c++)
                    T[a][b] += Rz[a][c] * Ry[c][b];
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++)
                for (int c = 0; c < 3; c++)
                    W[a][b] += T[a][c] * Rx[c][b];
        rg_rotation(ps, th, ph, R);
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) {
                if (fabs(R[a][b] - W[a][b]) > 1e-14)
                    fail_msg("R[%d][%d] = %.17g, Rz Ry Rx gives %.17g", a, b, R[a][b], W[a][b]);
                double dot = 0;
                for (int c = 0; c < 3; c++)
                    dot += R[a][c] * R[b][c];
                assert_true(fabs(dot - (a == b ? 1.0 : 0.0)) < 1e-14);
            }
        double det = R[0][0] * (R[1][1] * R[2][2] - R[1][2] * R[2][1]) -
                     R[0][1] * (R[1][0] * R[2][2] - R[1][2] * R[2][0]) +
                     R[0][2] * (R[1][0] * R[2][1] - R[1][1] * R[2][0]);
        assert_true(fabs(det - 1.0) < 1e-14);
    }
}

static void tilt_is_the_angle_between_the_axis_and_the_vertical(void **state)
{
    (void)state;
    rg_rng rng;
    rg_rng_seed(&rng, 99);
    for (int i = 0; i < 2000; i++) {
        double s[RG_NSTATE], R[3][3];
        random_attitude(&rng, s);
        rg_rotation(s[RG_PSI], s[RG_THETA], s[RG_PHI], R);
        double want = acos(fmax(-1.0, fmin(1.0, R[0][0]))); // body x in the inertial frame, dotted with e_x
        assert_true(fabs(rg_tilt(s) - want) < 1e-9);
    }
    double zero[RG_NSTATE] = {0};
    assert_true(rg_tilt(zero) == 0.0);
}

/* ---- 4. torque-free rotation ---- */

/* A generic attitude and rates, well away from gimbal lock. */
static void tumbling_state(double s[RG_NSTATE])
{
    memset(s, 0, RG_NSTATE * sizeof s[0]);
    s[RG_PSI] = 0.3;
    s[RG_THETA] = 0.4;
    s[RG_PHI] = -0.7;
    s[RG_DPSI] = 0.05;
    s[RG_DTHETA] = -0.03;
    s[RG_DPHI] = 0.2;
}

typedef struct drift {
    double energy, momentum, min_cos_theta;
} drift;

/* Integrates torque-free rotation for T seconds at step h; returns the largest relative drifts. */
static drift torque_free_drift(const rg_params *p, double T, double h)
{
    double s[RG_NSTATE], L0[3], L[3];
    double F[3] = {0, 0, 0}, M[3] = {0, 0, 0};
    tumbling_state(s);
    double E0 = rg_rotational_energy(p, s);
    rg_angular_momentum(p, s, L0);
    double L0n = sqrt(L0[0] * L0[0] + L0[1] * L0[1] + L0[2] * L0[2]);
    drift d = {0, 0, 1};
    long n = lround(T / h);
    for (long k = 0; k < n; k++) {
        rg_integrate(p, RG_RK4, F, M, h, s);
        double E = rg_rotational_energy(p, s);
        rg_angular_momentum(p, s, L);
        double dl =
            sqrt((L[0] - L0[0]) * (L[0] - L0[0]) + (L[1] - L0[1]) * (L[1] - L0[1]) + (L[2] - L0[2]) * (L[2] - L0[2]));
        d.energy = fmax(d.energy, fabs(E - E0) / E0);
        d.momentum = fmax(d.momentum, dl / L0n);
        d.min_cos_theta = fmin(d.min_cos_theta, fabs(cos(s[RG_THETA])));
    }
    return d;
}

static void rk4_conserves_rotational_energy_without_torque(void **state)
{
    (void)state;
    rg_params p;
    rg_model *m = paper_model(&p);
    drift d = torque_free_drift(&p, 60.0, 1e-3);
    assert_true(d.min_cos_theta > 0.5); // the test stays away from gimbal lock
    if (!(d.energy < 1e-8))
        fail_msg("rotational energy drifted by %g (relative)", d.energy);
    // The attitude really changed (the rates are not a fixed point).
    double s[RG_NSTATE], ref[RG_NSTATE], F[3] = {0}, M[3] = {0};
    tumbling_state(s);
    memcpy(ref, s, sizeof ref);
    for (int k = 0; k < 10000; k++)
        rg_integrate(&p, RG_RK4, F, M, 1e-3, s);
    assert_true(fabs(s[RG_DPSI] - ref[RG_DPSI]) + fabs(s[RG_DTHETA] - ref[RG_DTHETA]) > 1e-3);
    rg_model_free(m);
}

static void rk4_conserves_angular_momentum_without_torque(void **state)
{
    (void)state;
    rg_params p;
    rg_model *m = paper_model(&p);
    drift d = torque_free_drift(&p, 60.0, 1e-3);
    assert_true(d.min_cos_theta > 0.5);
    if (!(d.momentum < 1e-8))
        fail_msg("inertial angular momentum drifted by %g (relative)", d.momentum);
    // And for a slender body (I_a < I_t; the paper's has I_a > I_t).
    p.inertia_a = 0.3 * p.inertia_t;
    d = torque_free_drift(&p, 60.0, 1e-3);
    assert_true(d.min_cos_theta > 0.3);
    if (!(d.momentum < 1e-8 && d.energy < 1e-8))
        fail_msg("I_a < I_t: momentum drift %g, energy drift %g", d.momentum, d.energy);
    rg_model_free(m);
}

static void torque_changes_angular_momentum_at_the_applied_rate(void **state)
{
    (void)state;
    // dL/dt = R M (inertial torque); checked by central difference over one small rk4 step pair.
    rg_params p;
    rg_model *m = paper_model(&p);
    double s[RG_NSTATE], a[RG_NSTATE], b[RG_NSTATE], La[3], Lb[3], R[3][3];
    double F[3] = {0}, M[3] = {300.0, -7500.0, 7500.0};
    double h = 1e-3;
    tumbling_state(s);
    memcpy(a, s, sizeof a);
    memcpy(b, s, sizeof b);
    rg_integrate(&p, RG_RK4, F, M, h, a);
    rg_integrate(&p, RG_RK4, F, M, -h, b);
    rg_angular_momentum(&p, a, La);
    rg_angular_momentum(&p, b, Lb);
    rg_rotation(s[RG_PSI], s[RG_THETA], s[RG_PHI], R);
    for (int i = 0; i < 3; i++) {
        double want = R[i][0] * M[0] + R[i][1] * M[1] + R[i][2] * M[2];
        double got = (La[i] - Lb[i]) / (2 * h);
        if (fabs(got - want) > 1e-4 * 7500)
            fail_msg("dL[%d]/dt = %.10g, R M gives %.10g", i, got, want);
    }
    rg_model_free(m);
}

/* ---- 5. convergence order ---- */

/* A nonlinear flight: all engines fire and the rocket tumbles from a generic attitude. */
static void convergence_flight(const rg_params *p, int integrator, double h, double T, double s[RG_NSTATE])
{
    double F[3], M[3];
    rg_wrench(p, 0x7u, F, M);
    tumbling_state(s);
    s[RG_DPSI] = 0.3;
    s[RG_DTHETA] = -0.2;
    s[RG_DPHI] = 1.5;
    long n = lround(T / h);
    for (long k = 0; k < n; k++)
        rg_integrate(p, integrator, F, M, h, s);
}

static double state_error(const double a[RG_NSTATE], const double b[RG_NSTATE])
{
    double e = 0;
    for (int j = 0; j < RG_NSTATE; j++)
        e = fmax(e, fabs(a[j] - b[j]));
    return e;
}

static void check_order(int integrator, const double *hs, int nh, double want)
{
    rg_params p;
    rg_model *m = paper_model(&p);
    const double T = 4.0;
    double ref[RG_NSTATE], s[RG_NSTATE], err[8];
    convergence_flight(&p, RG_RK4, 1e-4, T, ref);
    assert_true(fabs(cos(ref[RG_THETA])) > 0.2);
    for (int i = 0; i < nh; i++) {
        convergence_flight(&p, integrator, hs[i], T, s);
        err[i] = state_error(s, ref);
        if (getenv("RG_VERBOSE"))
            fprintf(stderr, "dt %g error %.3g\n", hs[i], err[i]);
    }
    for (int i = 1; i < nh; i++) {
        double order = log(err[i - 1] / err[i]) / log(hs[i - 1] / hs[i]);
        if (fabs(order - want) > 0.3)
            fail_msg("%s: dt %g -> %g: error %.3g -> %.3g, order %.3f, expected %g",
                     integrator == RG_RK4 ? "rk4" : "euler", hs[i - 1], hs[i], err[i - 1], err[i], order, want);
    }
    rg_model_free(m);
}

static void rk4_converges_at_order_4(void **state)
{
    (void)state;
    static const double hs[] = {0.1, 0.05, 0.025, 0.0125};
    check_order(RG_RK4, hs, 4, 4.0);
}

static void euler_converges_at_order_1(void **state)
{
    (void)state;
    static const double hs[] = {0.01, 0.005, 0.0025, 0.00125};
    check_order(RG_EULER, hs, 4, 1.0);
}

/* ---- 6. the launch pad ---- */

/* builtin:paper with "ground": true, the given mass, integrator and initial vx. */
static rg_model *pad_model(double mass, const char *integrator, double vx, rg_params *p, rg_task *task)
{
    char json[1024], err[RG_ERRLEN];
    snprintf(json, sizeof json,
             "{\"rocket\": {\"mass\": %.17g, \"height\": 10.0, \"inertia_transverse\": 171000.0, "
             "\"inertia_axial\": 451000.61},"
             " \"gravity\": 9.81,"
             " \"engines\": ["
             "  {\"name\": \"M1D\", \"force\": [22000, 0, 0], \"position\": [-5, 0, 0], \"always_on\": true},"
             "  {\"name\": \"T1\", \"force\": [0, 1500, 0], \"position\": [5, 0, 0]},"
             "  {\"name\": \"T2\", \"force\": [0, 0, 1500], \"position\": [5, 0, 0]}],"
             " \"initial_state\": {\"vx\": %.17g},"
             " \"sim\": {\"dt\": 0.1, \"duration\": 15, \"integrator\": \"%s\", \"substeps\": 1},"
             " \"ground\": true}",
             mass, vx, integrator);
    rg_model *m = NULL;
    if (rg_model_parse(json, strlen(json), "pad.json", &m, err, sizeof err))
        fail_msg("%s", err);
    assert_int_equal(rg_model_ground(m), 1);
    rg_model_nominal(m, p, task);
    return m;
}

typedef struct pad_check {
    long rows;
    long off_pad; // rows with X != 0
    double last_x;
} pad_check;

static int pad_row(void *user, double t, const double s[RG_NSTATE], const double ds[RG_NSTATE], uint32_t mask)
{
    (void)t, (void)ds, (void)mask;
    pad_check *c = user;
    c->rows++;
    c->off_pad += s[RG_X] != 0.0;
    c->last_x = s[RG_X];
    return 0;
}

static const char *const integrators[] = {"euler", "rk4"};

static void pad_holds_the_papers_rocket_whose_thrust_is_below_weight(void **state)
{
    (void)state;
    for (int i = 0; i < 2; i++) {
        rg_params p;
        rg_task task;
        rg_model *m = pad_model(2513.74, integrators[i], 0, &p, &task);
        assert_true(22000.0 < p.mass * p.gravity);
        rg_sim_opts o;
        rg_sim_opts_from_model(m, &task, &o);
        assert_int_equal(o.ground, 1);
        for (int n = 1; n <= 4; n++) {
            pad_check c = {0, 0, 0};
            rg_sim_result r = fly(&p, &o, situation(m, n), pad_row, &c);
            if (c.off_pad || r.final_state[RG_X] != 0.0 || r.max_altitude != 0.0)
                fail_msg("%s, situation %d: %ld rows left the pad (final X %g)", integrators[i], n, c.off_pad,
                         r.final_state[RG_X]);
            assert_int_equal(c.rows, 151);
            assert_int_equal(r.failure, RG_FAILURE_NONE);
            // Held on the pad: no horizontal motion either.
            assert_true(r.final_state[RG_Y] == 0.0 && r.final_state[RG_Z] == 0.0);
            assert_true(r.final_state[RG_VX] == 0.0 && r.final_state[RG_VY] == 0.0 && r.final_state[RG_VZ] == 0.0);
        }
        rg_model_free(m);
    }
}

static void pad_releases(const char *integrator)
{
    rg_params p;
    rg_task task;
    rg_model *m = pad_model(1000.0, integrator, 0, &p, &task);
    assert_true(22000.0 > p.mass * p.gravity);
    rg_sim_opts o;
    rg_sim_opts_from_model(m, &task, &o);
    pad_check c = {0, 0, 0};
    rg_sim_result r = fly(&p, &o, situation(m, 2), pad_row, &c);
    double bound = 0.5 * (22000.0 / 1000.0 - 9.81) * 15.0 * 15.0;
    if (r.failure != RG_FAILURE_NONE || !(r.final_state[RG_X] > 0.9 * bound))
        fail_msg("%s: thrust > weight on the pad: final X %g (vertical bound %g), event %s, %ld of %ld rows "
                 "off the pad",
                 integrator, r.final_state[RG_X], bound, rg_failure_name(r.failure), c.off_pad, c.rows);
    // Once up, the pad changes nothing: the flight is the one without a pad.
    rg_sim_opts free_o = o;
    free_o.ground = 0;
    rg_sim_result rf = fly(&p, &free_o, situation(m, 2), NULL, NULL);
    assert_true(fabs(r.final_state[RG_X] - rf.final_state[RG_X]) < 1e-9 * rf.final_state[RG_X]);
    rg_model_free(m);
}

static void pad_releases_a_rocket_whose_thrust_exceeds_weight_rk4(void **state)
{
    (void)state;
    pad_releases("rk4");
}

static void pad_releases_a_rocket_whose_thrust_exceeds_weight_euler(void **state)
{
    (void)state;
    pad_releases("euler");
}

static void pad_reports_a_crash_when_the_rocket_falls_back(void **state)
{
    (void)state;
    for (int i = 0; i < 2; i++) {
        rg_params p;
        rg_task task;
        rg_model *m = pad_model(2513.74, integrators[i], 5.0, &p, &task); // tossed up at 5 m/s, thrust below weight
        rg_sim_opts o;
        rg_sim_opts_from_model(m, &task, &o);
        pad_check c = {0, 0, 0};
        rg_sim_result r = fly(&p, &o, situation(m, 2), pad_row, &c);
        // 5 m/s against 1.058 m/s^2 of net deceleration: back down near t = 9.45 s.
        if (r.failure != RG_FAILURE_CRASH || fabs(r.end_time - 9.5) > 0.25)
            fail_msg("%s: event %s at %g s, expected crash near 9.45 s", integrators[i], rg_failure_name(r.failure),
                     r.end_time);
        assert_true(r.max_altitude > 11.0 && r.max_altitude < 12.5); // v^2 / 2a = 11.8 m
        assert_int_equal(c.rows, r.steps + 1);
        assert_true(c.last_x <= 0.0);
        rg_model_free(m);
    }
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(rk4_vertical_flight_matches_half_a_t_squared),
    cmocka_unit_test(euler_vertical_flight_matches_its_closed_form),
    cmocka_unit_test(situation_2_keeps_y_z_and_every_angle_exactly_zero),
    cmocka_unit_test(situation_3_moves_only_in_y_and_yaw),
    cmocka_unit_test(situation_4_moves_only_in_z_and_pitch),
    cmocka_unit_test(lateral_thrusters_give_the_papers_moments),
    cmocka_unit_test(thrust_magnitude_is_preserved_for_random_orientations),
    cmocka_unit_test(rotation_is_the_zyx_product_and_orthonormal),
    cmocka_unit_test(tilt_is_the_angle_between_the_axis_and_the_vertical),
    cmocka_unit_test(rk4_conserves_rotational_energy_without_torque),
    cmocka_unit_test(rk4_conserves_angular_momentum_without_torque),
    cmocka_unit_test(torque_changes_angular_momentum_at_the_applied_rate),
    cmocka_unit_test(rk4_converges_at_order_4),
    cmocka_unit_test(euler_converges_at_order_1),
    cmocka_unit_test(pad_holds_the_papers_rocket_whose_thrust_is_below_weight),
    cmocka_unit_test(pad_releases_a_rocket_whose_thrust_exceeds_weight_rk4),
    cmocka_unit_test(pad_releases_a_rocket_whose_thrust_exceeds_weight_euler),
    cmocka_unit_test(pad_reports_a_crash_when_the_rocket_falls_back),
};

RG_TEST_MAIN(tests)
