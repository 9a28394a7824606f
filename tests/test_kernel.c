/* The batch kernel computes what the scalar equations compute, bit for bit, whichever of its
 * paths runs (small angles without the argument reduction, or in full); splitting a step over
 * threads changes nothing. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "batch.h"
#include "rhs.h"
#include "rocketgym/env.h"
#include "rocketgym/error.h"
#include "rocketgym/model.h"
#include "rocketgym/physics.h"
#include "rocketgym/rng.h"
#include "rocketgym/vec.h"
#include "testutil.h"

/* takeoff.json with a roll of up to 0.9 rad: about one lane in seven starts beyond the kernel's
 * small-angle bound, so most blocks take the full path and some the small one. */
static const char mixed_roll[] =
    "{\"rocket\": {\"mass\": {\"triangular\": [400, 1000, 2000]}, \"height\": 10.0, \"inertia_transverse\": 171000.0,"
    " \"inertia_axial\": 451000.61},"
    " \"gravity\": {\"choice\": [9.81, 3.71, 1.62]},"
    " \"engines\": ["
    "  {\"name\": \"M1D\", \"force\": [{\"triangular\": [19000, 21000, 23000]}, 0, 0], \"position\": [-5, 0, 0], "
    "\"always_on\": true},"
    "  {\"name\": \"T1\", \"force\": [0, 1250, 0], \"position\": [5, 0, 0], \"budget\": 2.0},"
    "  {\"name\": \"T2\", \"force\": [0, 0, 1250], \"position\": [5, 0, 0]},"
    "  {\"name\": \"T3\", \"force\": [0, -1250, 0], \"position\": [5, 0, 0]},"
    "  {\"name\": \"T4\", \"force\": [0, 0, -1250], \"position\": [5, 0, 0]}],"
    " \"initial_state\": {\"psi\": {\"uniform\": [-0.1, 0.1]}, \"theta\": {\"uniform\": [-0.1, 0.1]},"
    "  \"phi\": {\"uniform\": [-0.9, 0.9]}, \"dphi\": {\"uniform\": [-0.3, 0.3]}},"
    " \"sim\": {\"dt\": 0.1, \"duration\": {\"uniform\": [8, 11]}, \"integrator\": \"rk4\", \"substeps\": 2},"
    " \"ground\": true, \"task\": {\"tilt_limit\": 0.6, \"failure\": \"forfeit\"}}";

/* Config k of NCONFIGS: the NDOUBLE configs takeoff, takeoff-hard, paper and mixed_roll, then
 * the same four in single precision. */
enum { NDOUBLE = 4, NCONFIGS = 2 * NDOUBLE };
static rg_model *load(int k)
{
    static const char *const names[] = {"takeoff", "takeoff-hard", "paper"};
    if (k % NDOUBLE < 3 && k < NDOUBLE) {
        char spec[64];
        snprintf(spec, sizeof spec, "builtin:%s", names[k]);
        return tu_load_model(spec);
    }
    const char *text = k % NDOUBLE < 3 ? rg_builtin_config(names[k % NDOUBLE]) : mixed_roll;
    if (k >= NDOUBLE)
        return tu_model_with_precision(text, "single");
    rg_model *m = NULL;
    char err[RG_ERRLEN];
    TU_CHECK(rg_model_parse(text, strlen(text), "mixed_roll", &m, err, sizeof err) == RG_OK, "%s", err);
    return m;
}

static int32_t action_of(int i, int t, int count)
{
    uint64_t z = (uint64_t)i * UINT64_C(0x9e3779b97f4a7c15) + (uint64_t)t * UINT64_C(0xbf58476d1ce4e5b9) + 7u;
    z ^= z >> 31;
    z *= UINT64_C(0xd6e8feb96aa8d6eb);
    z ^= z >> 29;
    return (int32_t)(z % (uint64_t)count);
}

/* One environment the scalar way: the public wrench and integrator, rhs.h's pad. */
typedef struct ref {
    rg_params p;
    double s[RG_NSTATE], left[RG_MAX_ENGINES];
    int lifted;
} ref;

static void ref_step(const rg_model *m, ref *e, int32_t action)
{
    double dt = rg_model_dt(m), h = dt / rg_model_substeps(m);
    uint32_t mask = e->p.always_on;
    for (int k = 0; k < tu_discrete_space(m).dims; k++) {
        int eng = tu_discrete_space(m).engine[k];
        if (!((action >> k) & 1))
            continue;
        if (rg_model_engine_has_budget(m, eng)) {
            if (!(e->left[eng] > 0))
                continue; // exhausted
            e->left[eng] = e->left[eng] > dt ? e->left[eng] - dt : 0.0;
        }
        mask |= 1u << eng;
    }
    double F[3], M[3];
    rg_wrench(&e->p, mask, F, M);
    for (int k = 0; k < rg_model_substeps(m); k++) {
        double prev[RG_NSTATE];
        memcpy(prev, e->s, sizeof prev);
        rg_integrate(&e->p, rg_model_integrator(m), F, M, h, e->s);
        if (rg_model_ground(m))
            rg_pad_apply(e->s, prev, &e->lifted);
    }
}

static void kernel_matches_rg_integrate_and_the_pad_bit_for_bit_at_small_and_large_angles(void **state)
{
    (void)state;
    const int n = 37, T = 60;
    for (int c = 0; c < NDOUBLE; c++) { // the double configs: rg_integrate is double
        rg_model *m = load(c);
        rg_vec *v = NULL;
        char err[RG_ERRLEN];
        assert_int_equal(rg_vec_create(m, n, 1, &v, err, sizeof err), RG_OK);
        assert_int_equal(rg_vec_set_autoreset(v, RG_AUTORESET_DISABLED), RG_OK);
        float *obs = malloc((size_t)n * (size_t)rg_obs_size(m) * sizeof *obs);
        float rew[37];
        uint8_t te[37], tr[37], done[37] = {0};
        int32_t act[37];
        ref *r = malloc((size_t)n * sizeof *r);
        assert_int_equal(rg_vec_reset(v, 77, obs), RG_OK);
        int large = 0, compared = 0;
        for (int i = 0; i < n; i++) {
            double st[RG_NSTATE];
            assert_int_equal(rg_vec_state(v, i, st, &r[i].p), RG_OK);
            memcpy(r[i].s, r[i].p.initial, sizeof r[i].s);
            assert_memory_equal(st, r[i].s, sizeof st);
            memcpy(r[i].left, r[i].p.budget, sizeof r[i].left);
            r[i].lifted = !rg_model_ground(m) || r[i].s[RG_X] > 0;
            large += fabs(r[i].s[RG_PHI]) >= RG_SINCOS_SMALL;
        }
        for (int t = 0; t < T; t++) {
            for (int i = 0; i < n; i++)
                act[i] = action_of(i, t, tu_action_count(m));
            assert_int_equal(rg_vec_step(v, act, obs, rew, te, tr), RG_OK);
            for (int i = 0; i < n; i++) {
                if (done[i])
                    continue;
                double x0 = r[i].s[RG_X], st[RG_NSTATE];
                ref_step(m, &r[i], act[i]);
                assert_int_equal(rg_vec_state(v, i, st, NULL), RG_OK);
                TU_CHECK(memcmp(st, r[i].s, sizeof st) == 0,
                         "config %d env %d step %d: the state differs from rg_integrate's", c, i, t);
                const float *o = obs + (size_t)i * (size_t)rg_obs_size(m);
                for (int j = 0; j < RG_NSTATE; j++)
                    TU_CHECK(o[j] == (float)r[i].s[j], "config %d env %d step %d: obs[%d]", c, i, t, j);
                if (!te[i] || rg_model_failure(m, NULL, NULL) != RG_ON_FAILURE_FORFEIT) {
                    float gain = (float)(r[i].s[RG_X] - x0);
                    TU_CHECK(te[i] || rew[i] == gain, "config %d env %d step %d: reward %.9g, gain %.9g", c, i, t,
                             rew[i], gain);
                }
                compared++;
                done[i] = te[i] || tr[i];
            }
        }
        TU_CHECK(compared > n * T / 4, "config %d: only %d steps compared", c, compared);
        if (c == 1 || c == 3)
            TU_CHECK(large > 0 && large < n, "config %d: %d of %d rolls beyond the small-angle bound", c, large, n);
        free(r);
        free(obs);
        rg_vec_free(v);
        rg_model_free(m);
    }
}

static void vec_is_bitwise_identical_at_1_to_4_threads_when_the_step_is_split(void **state)
{
    (void)state;
    // Enough environments that a step may use four threads (RG_VEC_GRAIN of work each).
    const int n = 4 * RG_VEC_GRAIN / 5 + 15, T = 40; // not a multiple of RG_LANES
    for (int c = 0; c < NCONFIGS; c++) {
        rg_model *m = load(c);
        size_t os = (size_t)rg_obs_size(m);
        float *ref_obs = malloc((size_t)n * os * sizeof(float)), *obs = malloc((size_t)n * os * sizeof(float));
        float *ref_rew = malloc((size_t)n * (size_t)T * sizeof(float)), *rew = malloc((size_t)n * sizeof(float));
        uint8_t *ref_te = malloc((size_t)n * (size_t)T), *te = malloc((size_t)n), *tr = malloc((size_t)n);
        int32_t *act = malloc((size_t)n * sizeof *act);
        double *ref_st = malloc((size_t)n * RG_NSTATE * sizeof(double));
        for (int threads = 1; threads <= 4; threads++) {
            rg_vec *v = NULL;
            char err[RG_ERRLEN];
            assert_int_equal(rg_vec_create(m, n, threads, &v, err, sizeof err), RG_OK);
            assert_int_equal(rg_vec_reset(v, 5, obs), RG_OK);
            for (int t = 0; t < T; t++) {
                for (int i = 0; i < n; i++)
                    act[i] = action_of(i, t, tu_action_count(m));
                assert_int_equal(rg_vec_step(v, act, obs, rew, te, tr), RG_OK);
                for (int i = 0; i < n; i++)
                    te[i] = (uint8_t)(te[i] | tr[i] << 1);
                if (threads == 1) {
                    memcpy(ref_rew + (size_t)t * (size_t)n, rew, (size_t)n * sizeof *rew);
                    memcpy(ref_te + (size_t)t * (size_t)n, te, (size_t)n);
                } else {
                    TU_CHECK(memcmp(ref_rew + (size_t)t * (size_t)n, rew, (size_t)n * sizeof *rew) == 0 &&
                                 memcmp(ref_te + (size_t)t * (size_t)n, te, (size_t)n) == 0,
                             "config %d, %d threads, step %d: rewards or flags differ", c, threads, t);
                }
            }
            for (int i = 0; i < n; i++) {
                double st[RG_NSTATE];
                assert_int_equal(rg_vec_state(v, i, st, NULL), RG_OK);
                if (threads == 1)
                    memcpy(ref_st + (size_t)i * RG_NSTATE, st, sizeof st);
                else
                    TU_CHECK(memcmp(ref_st + (size_t)i * RG_NSTATE, st, sizeof st) == 0,
                             "config %d, %d threads: env %d's state differs", c, threads, i);
            }
            if (threads == 1)
                memcpy(ref_obs, obs, (size_t)n * os * sizeof(float));
            else
                TU_CHECK(memcmp(ref_obs, obs, (size_t)n * os * sizeof(float)) == 0,
                         "config %d, %d threads: observations differ", c, threads);
            rg_vec_free(v);
        }
        free(ref_obs);
        free(obs);
        free(ref_rew);
        free(rew);
        free(ref_te);
        free(te);
        free(tr);
        free(act);
        free(ref_st);
        rg_model_free(m);
    }
}

/* The float sines and cosines: below RG_SINCOS_SMALL the polynomials alone are rg_sincos_f bit for
 * bit (what lets the single-precision kernel skip the reduction), and up to 2^13 pi/2 rg_sincos_f
 * is within 4e-7 of the double sin and cos of the same float argument. */
static void sincosf_small_path_is_exact_and_within_4e_7_of_double(void **state)
{
    (void)state;
    rg_rng r;
    rg_rng_seed(&r, 77);
    for (int k = 0; k < 200000; k++) {
        // Uniform over the small range, and over a range of magnitudes down to subnormals.
        float x = k % 2 ? (float)((2.0 * rg_rng_uniform(&r) - 1.0) * 0.7799)
                        : (float)(ldexp(rg_rng_uniform(&r), -(int)(k % 140)) * (k % 4 == 0 ? -0.78 : 0.78));
        if (!(fabsf(x) < (float)RG_SINCOS_SMALL))
            continue;
        float s1, c1, s2, c2;
        rg_sincos_poly_f(x, &s1, &c1);
        rg_sincos_f(x, &s2, &c2);
        TU_CHECK(memcmp(&s1, &s2, sizeof s1) == 0 && memcmp(&c1, &c2, sizeof c1) == 0,
                 "x = %a: the polynomials give %a %a, rg_sincos_f %a %a", (double)x, (double)s1, (double)c1, (double)s2,
                 (double)c2);
    }
    const float zeros[2] = {0.0f, -0.0f};
    for (int k = 0; k < 2; k++) { // both zeros through both paths: the same bits, sin 0 and cos 1
        float s1, c1, s2, c2;
        rg_sincos_poly_f(zeros[k], &s1, &c1);
        rg_sincos_f(zeros[k], &s2, &c2);
        assert_true(memcmp(&s1, &s2, sizeof s1) == 0 && memcmp(&c1, &c2, sizeof c1) == 0);
        assert_true(s2 == 0.0f && c2 == 1.0f);
    }
    double worst = 0;
    const double top = ldexp(1.0, 13) * 1.5707963267948966;
    for (int k = 0; k < 400000; k++) {
        float x = (float)((2.0 * rg_rng_uniform(&r) - 1.0) * (k % 2 ? top : 8.0));
        float s, c;
        rg_sincos_f(x, &s, &c);
        worst = fmax(worst, fmax(fabs((double)s - sin((double)x)), fabs((double)c - cos((double)x))));
    }
    TU_CHECK(worst <= 4e-7, "rg_sincos_f is %.3g off sin or cos", worst);
    float s, c;
    rg_sincos_f(NAN, &s, &c);
    assert_true(isnan(s) && isnan(c));
    print_message("rg_sincos_f: worst absolute error %.3g up to 2^13 pi/2\n", worst);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(kernel_matches_rg_integrate_and_the_pad_bit_for_bit_at_small_and_large_angles),
    cmocka_unit_test(vec_is_bitwise_identical_at_1_to_4_threads_when_the_step_is_split),
    cmocka_unit_test(sincosf_small_path_is_exact_and_within_4e_7_of_double),
};

RG_TEST_MAIN(tests)
