/* The config parser: every error names the file and the key in one line; defaults; the paper's
 * numbers; distributions' nominal values and sampled moments. */
#include <math.h>
#include <stdlib.h>
#include <sys/stat.h>

#include "data/config_error_cases.h"
#include "rocketgym/rocketgym.h"
#include "testutil.h"

/* ---- helpers ---- */

/* Materializes case c in dir; writes the path to give into path. */
static void case_path(const config_error_case *c, const char *dir, char *path, size_t len)
{
    char *text;
    size_t n;
    int kind = config_error_text(c, &text, &n);
    if (kind == CONFIG_BAD_CASE)
        fail_msg("case %s: OLD does not occur exactly once in the base config", c->name);
    if (kind == CONFIG_DIR) {
        snprintf(path, len, "%s/%s.d", dir, c->name);
        assert_int_equal(mkdir(path, 0777), 0);
    } else if (kind == CONFIG_MISSING) {
        snprintf(path, len, "%s/%s-missing.json", dir, c->name);
    } else {
        snprintf(path, len, "%s/%s.json", dir, c->name);
        tu_write_file(path, text, n);
    }
    free(text);
}

/* Checks one error message: one line, "LABEL: " + expected at the start. Returns 1 when good. */
static int message_ok(const char *err, const char *label, const char *expected)
{
    size_t n = strlen(label);
    return strchr(err, '\n') == NULL && strncmp(err, label, n) == 0 && strncmp(err + n, ": ", 2) == 0 &&
           strncmp(err + n + 2, expected, strlen(expected)) == 0;
}

static rg_model *parse_ok(const char *json)
{
    char err[RG_ERRLEN];
    rg_model *m = NULL;
    if (rg_model_parse(json, strlen(json), "test.json", &m, err, sizeof err))
        fail_msg("%s", err);
    return m;
}

/* ---- config errors ---- */

static void config_error_table_base_is_valid(void **state)
{
    (void)state;
    rg_model *m = parse_ok(config_error_base);
    assert_int_equal(rg_model_engine_count(m), 3);
    rg_model_free(m);
    for (int i = 0; i < CONFIG_ERROR_CASE_COUNT; i++) {
        char *text;
        size_t n;
        if (config_error_text(&config_error_cases[i], &text, &n) == CONFIG_BAD_CASE)
            fail_msg("case %s: OLD does not occur exactly once in the base config", config_error_cases[i].name);
        free(text);
        for (int j = 0; j < i; j++)
            if (strcmp(config_error_cases[i].name, config_error_cases[j].name) == 0)
                fail_msg("two cases named %s", config_error_cases[i].name);
    }
}

static void config_errors_name_the_file_and_the_key(void **state)
{
    (void)state;
    char dir[1024];
    int bad = 0;
    tu_tmpdir(dir, sizeof dir, "config");
    for (int i = 0; i < CONFIG_ERROR_CASE_COUNT; i++) {
        const config_error_case *c = &config_error_cases[i];
        char path[1200], err[RG_ERRLEN];
        rg_model *m = NULL;
        case_path(c, dir, path, sizeof path);
        err[0] = '\0';
        int rc = rg_model_load(path, &m, err, sizeof err);
        if (rc >= 0 || m != NULL || !message_ok(err, path, c->expected)) {
            print_error("case %s: rc %d, model %s, message\n  %s\nexpected\n  %s: %s\n", c->name, rc,
                        m ? "set" : "NULL", err, path, c->expected);
            bad++;
        }
        rg_model_free(m);
    }
    tu_remove_tree(dir);
    if (bad)
        fail_msg("%d of %d config error cases gave the wrong message", bad, CONFIG_ERROR_CASE_COUNT);
}

static void config_errors_from_text_use_the_given_name(void **state)
{
    (void)state;
    int bad = 0, checked = 0;
    for (int i = 0; i < CONFIG_ERROR_CASE_COUNT; i++) {
        const config_error_case *c = &config_error_cases[i];
        char *text, err[RG_ERRLEN];
        size_t n;
        if (config_error_text(c, &text, &n) != CONFIG_TEXT)
            continue;
        rg_model *m = NULL;
        err[0] = '\0';
        int rc = rg_model_parse(text, n, "inline config", &m, err, sizeof err);
        free(text);
        checked++;
        if (rc >= 0 || m || !message_ok(err, "inline config", c->expected)) {
            print_error("case %s: rc %d, message\n  %s\nexpected\n  inline config: %s\n", c->name, rc, err,
                        c->expected);
            rg_model_free(m);
            bad++;
        }
    }
    assert_true(checked > 50);
    if (bad)
        fail_msg("%d config error cases gave the wrong message", bad);
}

static int case_code(const char *name)
{
    for (int i = 0; i < CONFIG_ERROR_CASE_COUNT; i++) {
        if (strcmp(config_error_cases[i].name, name) != 0)
            continue;
        char *text, err[RG_ERRLEN];
        size_t n;
        assert_int_equal(config_error_text(&config_error_cases[i], &text, &n), CONFIG_TEXT);
        rg_model *m = NULL;
        int rc = rg_model_parse(text, n, "x", &m, err, sizeof err);
        free(text);
        rg_model_free(m);
        return rc;
    }
    fail_msg("no case %s", name);
    return 0;
}

static void config_error_codes_tell_syntax_value_and_limit_apart(void **state)
{
    (void)state;
    assert_int_equal(case_code("malformed_missing_comma"), RG_EPARSE);
    assert_int_equal(case_code("truncated_file"), RG_EPARSE);
    assert_int_equal(case_code("empty_file"), RG_EPARSE);
    assert_int_equal(case_code("non_utf8_byte"), RG_EPARSE);
    assert_int_equal(case_code("duplicate_key_in_rocket"), RG_EPARSE);
    assert_int_equal(case_code("mass_zero"), RG_ECONFIG);
    assert_int_equal(case_code("unknown_rocket_key"), RG_ECONFIG);
    assert_int_equal(case_code("duplicate_engine_name"), RG_ECONFIG);
    assert_int_equal(case_code("seventeen_engines"), RG_ELIMIT);
    char err[RG_ERRLEN];
    rg_model *m = NULL;
    assert_int_equal(rg_model_load("/nonexistent/config.json", &m, err, sizeof err), RG_EIO);
    assert_int_equal(rg_model_load("builtin:nonesuch", &m, err, sizeof err), RG_EIO);
    assert_true(strncmp(err, "builtin:nonesuch: ", 18) == 0);
    assert_null(m);
    // A NULL error buffer is allowed.
    assert_int_equal(rg_model_parse("{", 1, NULL, &m, NULL, 0), RG_EPARSE);
}

static void truncated_config_is_reported_as_truncated(void **state)
{
    (void)state;
    // The base config cut after a complete token, inside a number, and inside a string: each is a
    // prefix of valid JSON, so the message should say the file ended early.
    static const char *const cut_after[] = {"{\n", "\"height\": 10.", "\"gravity\": 9.81,", "\"ground\": false\n",
                                            "\"description\": \"paper"};
    int bad = 0;
    for (size_t i = 0; i < sizeof cut_after / sizeof cut_after[0]; i++) {
        const char *at = strstr(config_error_base, cut_after[i]);
        assert_non_null(at);
        size_t n = (size_t)(at - config_error_base) + strlen(cut_after[i]);
        char err[RG_ERRLEN];
        rg_model *m = NULL;
        int rc = rg_model_parse(config_error_base, n, "cut.json", &m, err, sizeof err);
        assert_int_equal(rc, RG_EPARSE);
        if (!strstr(err, "unexpected end of file")) {
            print_error("cut after '%s': %s\n", cut_after[i], err);
            bad++;
        }
    }
    if (bad)
        fail_msg("%d truncated configs not reported as truncated", bad);
}

static void sixteen_engines_are_accepted(void **state)
{
    (void)state;
    config_error_case c = {"sixteen", RG_SIXTEEN_ENGINES, ""};
    char *text;
    size_t n;
    assert_int_equal(config_error_text(&c, &text, &n), CONFIG_TEXT);
    rg_model *m = parse_ok(text);
    free(text);
    assert_int_equal(rg_model_engine_count(m), RG_MAX_ENGINES);
    assert_int_equal(rg_model_engine_index(m, "E1"), 0);
    assert_int_equal(rg_model_engine_index(m, "T2"), 15);
    rg_model_free(m);
}

static void config_over_the_size_limit_is_refused(void **state)
{
    (void)state;
    char dir[1024], path[1200], err[RG_ERRLEN];
    tu_tmpdir(dir, sizeof dir, "config");
    snprintf(path, sizeof path, "%s/big.json", dir);
    // A valid config padded with white space past the limit.
    size_t base = strlen(config_error_base), n = RG_MAX_CONFIG_BYTES + 1;
    char *text = malloc(n);
    memcpy(text, config_error_base, base);
    memset(text + base, ' ', n - base);
    tu_write_file(path, text, n);
    rg_model *m = NULL;
    assert_int_equal(rg_model_load(path, &m, err, sizeof err), RG_ELIMIT);
    assert_null(m);
    assert_true(message_ok(err, path, "file is 1048577 bytes, over the limit"));
    assert_int_equal(rg_model_parse(text, n, "big", &m, err, sizeof err), RG_ELIMIT);
    // At the limit it loads.
    tu_write_file(path, text, n - 1);
    if (rg_model_load(path, &m, err, sizeof err))
        fail_msg("%s", err);
    rg_model_free(m);
    free(text);
    tu_remove_tree(dir);
}

/* ---- values and defaults ---- */

static void paper_config_has_the_papers_numbers(void **state)
{
    (void)state;
    char err[RG_ERRLEN];
    rg_model *m = NULL;
    if (rg_model_load("builtin:paper", &m, err, sizeof err))
        fail_msg("%s", err);
    rg_params p;
    rg_task task;
    rg_model_nominal(m, &p, &task);
    assert_true(p.mass == 2513.74 && p.height == 10.0 && p.gravity == 9.81);
    assert_true(p.inertia_t == 171000.0 && p.inertia_a == 451000.61);
    assert_int_equal(p.n_engines, 3);
    assert_string_equal(rg_model_engine_name(m, 0), "M1D");
    assert_string_equal(rg_model_engine_name(m, 1), "T1");
    assert_string_equal(rg_model_engine_name(m, 2), "T2");
    assert_true(p.force[0][0] == 22000 && p.force[1][1] == 1500 && p.force[2][2] == 1500);
    assert_true(p.position[0][0] == -5 && p.position[1][0] == 5 && p.position[2][0] == 5);
    assert_int_equal(rg_model_always_on_mask(m), 1u);
    assert_int_equal(rg_model_engine_always_on(m, 0), 1);
    assert_int_equal(rg_model_engine_always_on(m, 1), 0);
    assert_int_equal(rg_model_engine_always_on(m, 3), -1);
    assert_true(rg_model_dt(m) == 0.1 && task.duration == 15.0);
    assert_int_equal(rg_model_integrator(m), RG_EULER);
    assert_int_equal(rg_model_substeps(m), 1);
    assert_int_equal(rg_model_ground(m), 0);
    assert_int_equal(rg_model_is_random(m), 0);
    for (int j = 0; j < RG_NSTATE; j++)
        assert_true(p.initial[j] == 0.0);
    assert_string_equal(rg_model_label(m), "builtin:paper");
    assert_string_equal(rg_model_source(m), rg_builtin_config("paper"));
    // Thrust below weight, as the notes say.
    assert_true(rg_vertical_bound(&p, 4.0) == 0.0);
    rg_model_free(m);
}

static void omitted_keys_take_their_defaults(void **state)
{
    (void)state;
    rg_model *m = parse_ok("{\"rocket\": {\"mass\": 100, \"inertia_transverse\": 2, \"inertia_axial\": 3},"
                           " \"gravity\": 1.62,"
                           " \"engines\": [{\"name\": \"A\", \"force\": [500, 0, 0], \"position\": [0, 0, 0]}],"
                           " \"sim\": {\"dt\": 0.05, \"duration\": 2}}");
    rg_params p;
    rg_task task;
    rg_model_nominal(m, &p, &task);
    assert_true(p.height == 10.0);
    assert_int_equal(rg_model_integrator(m), RG_RK4);
    assert_int_equal(rg_model_substeps(m), 1);
    assert_int_equal(rg_model_ground(m), 0);
    assert_int_equal(rg_model_always_on_mask(m), 0u);
    assert_int_equal(rg_model_engine_has_budget(m, 0), 0);
    assert_true(isinf(p.budget[0]) && p.budget[0] > 0);
    assert_true(task.tilt_limit == 1.4);
    for (int j = 0; j < RG_NSTATE; j++)
        assert_true(p.initial[j] == 0.0);
    double pen = -1, cost = -1;
    assert_int_equal(rg_model_failure(m, &pen, &cost), RG_ON_FAILURE_FORFEIT);
    assert_true(pen == 0 && cost == 0);
    rg_model_free(m);
}

/* ---- distributions ---- */

static const char random_config[] =
    "{\"rocket\": {\"mass\": {\"triangular\": [400, 1000, 2000]}, \"height\": {\"uniform\": [8, 12]},"
    "             \"inertia_transverse\": 171000.0, \"inertia_axial\": 451000.61},"
    " \"gravity\": {\"choice\": [9.81, 3.71, 1.62]},"
    " \"engines\": [{\"name\": \"M1D\", \"force\": [{\"triangular\": [19000, 21000, 23000]}, 0, 0],"
    "               \"position\": [-5, 0, 0], \"always_on\": true}],"
    " \"initial_state\": {\"psi\": {\"uniform\": [-0.1, 0.3]}, \"x\": {\"normal\": [2, 0.5]}},"
    " \"sim\": {\"dt\": 0.1, \"duration\": {\"uniform\": [8, 11]}}}";

static void nominal_values_are_mode_mean_and_first_choice(void **state)
{
    (void)state;
    rg_model *m = parse_ok(random_config);
    rg_params p;
    rg_task task;
    assert_int_equal(rg_model_is_random(m), 1);
    rg_model_nominal(m, &p, &task);
    assert_true(p.mass == 1000.0);         // triangular: mode
    assert_true(p.force[0][0] == 21000.0); // triangular: mode
    assert_true(p.height == 10.0);         // uniform: mean
    assert_true(fabs(p.initial[RG_PSI] - 0.1) < 1e-15);
    assert_true(task.duration == 9.5);
    assert_true(p.gravity == 9.81);      // choice: first
    assert_true(p.initial[RG_X] == 2.0); // normal: mean
    rg_model_free(m);
    // The take-off configs' nominal rocket, as the simulate tool flies it.
    char err[RG_ERRLEN];
    if (rg_model_load("builtin:takeoff", &m, err, sizeof err))
        fail_msg("%s", err);
    rg_model_nominal(m, &p, &task);
    assert_true(p.mass == 1000.0 && p.gravity == 9.81 && p.force[0][0] == 21000.0 && p.force[3][1] == -1250.0);
    assert_true(p.initial[RG_PSI] == 0.0 && p.initial[RG_DTHETA] == 0.0 && task.duration == 9.5);
    rg_model_free(m);
}

#define NSAMPLES 200000

typedef struct moments {
    double mean, var, lo, hi;
} moments;

/* One flight's draw: its parameters and its task. */
typedef struct flight {
    rg_params p;
    rg_task t;
} flight;

/* Samples the model NSAMPLES times and returns the moments of the double at offset in flight. */
static moments sample_moments(const rg_model *m, size_t offset, double below, double *frac_below)
{
    rg_rng rng;
    rg_rng_seed(&rng, 2024);
    double sum = 0, sum2 = 0, lo = INFINITY, hi = -INFINITY;
    long nb = 0;
    for (int i = 0; i < NSAMPLES; i++) {
        flight f;
        rg_model_sample(m, &rng, &f.p, &f.t);
        double x = *(const double *)((const char *)&f + offset);
        sum += x;
        sum2 += x * x;
        lo = fmin(lo, x);
        hi = fmax(hi, x);
        nb += x < below;
    }
    moments r;
    r.mean = sum / NSAMPLES;
    r.var = sum2 / NSAMPLES - r.mean * r.mean;
    r.lo = lo;
    r.hi = hi;
    if (frac_below)
        *frac_below = (double)nb / NSAMPLES;
    return r;
}

/* |got - want| within 5 standard errors. */
static void assert_close(const char *what, double got, double want, double sigma)
{
    double tol = 5 * sigma / sqrt((double)NSAMPLES);
    if (!(fabs(got - want) <= tol))
        fail_msg("%s: %.6g, expected %.6g +- %.3g", what, got, want, tol);
}

static void triangular_samples_have_mean_a_plus_b_plus_c_over_3(void **state)
{
    (void)state;
    rg_model *m = parse_ok(random_config);
    double a = 400, b = 1000, c = 2000, below;
    double var = (a * a + b * b + c * c - a * b - a * c - b * c) / 18;
    moments r = sample_moments(m, offsetof(rg_params, mass), b, &below);
    assert_close("triangular mean", r.mean, (a + b + c) / 3, sqrt(var));
    if (fabs(r.var / var - 1) > 0.03)
        fail_msg("triangular variance %.6g, expected %.6g", r.var, var);
    double p = (b - a) / (c - a); // mass below the mode
    assert_close("triangular fraction below the mode", below, p, sqrt(p * (1 - p)));
    assert_true(r.lo >= a && r.hi <= c && r.lo < a + 20 && r.hi > c - 40);
    // A second triangular (the engine force) and its own mean.
    r = sample_moments(m, offsetof(rg_params, force), 21000, &below);
    assert_close("force mean", r.mean, 21000, 2000 / sqrt(6));
    assert_close("force fraction below the mode", below, 0.5, 0.5);
    rg_model_free(m);
}

static void uniform_samples_have_the_midpoint_mean_and_width_variance(void **state)
{
    (void)state;
    rg_model *m = parse_ok(random_config);
    double below;
    moments r = sample_moments(m, offsetof(flight, p.initial) + RG_PSI * sizeof(double), 0.0, &below);
    double w = 0.4;
    assert_close("uniform mean", r.mean, 0.1, w / sqrt(12));
    if (fabs(r.var / (w * w / 12) - 1) > 0.03)
        fail_msg("uniform variance %.6g, expected %.6g", r.var, w * w / 12);
    assert_close("uniform fraction below 0", below, 0.25, sqrt(0.25 * 0.75));
    assert_true(r.lo >= -0.1 && r.hi <= 0.3);
    r = sample_moments(m, offsetof(flight, t.duration), 9.5, &below);
    assert_close("duration mean", r.mean, 9.5, 3 / sqrt(12));
    assert_true(r.lo >= 8 && r.hi <= 11);
    r = sample_moments(m, offsetof(flight, p.height), 9.0, &below);
    assert_close("height mean", r.mean, 10.0, 4 / sqrt(12));
    assert_close("height fraction below 9", below, 0.25, sqrt(0.25 * 0.75));
    rg_model_free(m);
}

static void choice_samples_are_equally_frequent(void **state)
{
    (void)state;
    rg_model *m = parse_ok(random_config);
    static const double values[3] = {9.81, 3.71, 1.62};
    long count[3] = {0, 0, 0};
    rg_rng rng;
    rg_rng_seed(&rng, 77);
    for (int i = 0; i < NSAMPLES; i++) {
        rg_params p;
        rg_model_sample(m, &rng, &p, NULL);
        int k = 0;
        while (k < 3 && p.gravity != values[k])
            k++;
        if (k == 3)
            fail_msg("sampled gravity %.17g is not one of the choices", p.gravity);
        count[k]++;
    }
    for (int k = 0; k < 3; k++)
        assert_close("choice frequency", (double)count[k] / NSAMPLES, 1.0 / 3, sqrt(2.0 / 9));
    rg_model_free(m);
}

static void normal_samples_have_the_given_mean_and_std(void **state)
{
    (void)state;
    rg_model *m = parse_ok(random_config);
    double below;
    moments r = sample_moments(m, offsetof(flight, p.initial) + RG_X * sizeof(double), 2.0 - 0.5, &below);
    assert_close("normal mean", r.mean, 2.0, 0.5);
    if (fabs(sqrt(r.var) / 0.5 - 1) > 0.02)
        fail_msg("normal std %.6g, expected 0.5", sqrt(r.var));
    assert_close("normal fraction below mean - std", below, 0.158655, sqrt(0.158655 * (1 - 0.158655)));
    rg_model_free(m);
}

static void sampling_is_reproducible_and_fixed_values_stay_fixed(void **state)
{
    (void)state;
    rg_model *m = parse_ok(random_config);
    rg_rng r1, r2;
    rg_rng_seed(&r1, 5);
    rg_rng_seed(&r2, 5);
    for (int i = 0; i < 100; i++) {
        rg_params a, b;
        rg_task ta, tb;
        rg_model_sample(m, &r1, &a, &ta);
        rg_model_sample(m, &r2, &b, &tb);
        assert_memory_equal(&a, &b, sizeof a);
        assert_memory_equal(&ta, &tb, sizeof ta);
        assert_true(a.inertia_t == 171000.0 && a.force[0][1] == 0.0 && a.position[0][0] == -5.0);
    }
    rg_model_free(m);
    // A config without distributions samples to its nominal values.
    char err[RG_ERRLEN];
    if (rg_model_load("builtin:paper", &m, err, sizeof err))
        fail_msg("%s", err);
    rg_params nom, smp;
    rg_task tnom, tsmp;
    rg_model_nominal(m, &nom, &tnom);
    rg_rng_seed(&r1, 1);
    rg_model_sample(m, &r1, &smp, &tsmp);
    assert_memory_equal(&nom, &smp, sizeof nom);
    assert_memory_equal(&tnom, &tsmp, sizeof tnom);
    rg_model_free(m);
}

/* ---- overflow-safe distributions and strict numbers ---- */

/* builtin:paper with "gravity": 9.81 replaced by value (a number or a distribution). */
static char *paper_with_gravity(const char *value)
{
    char spec[256], *text;
    size_t n;
    snprintf(spec, sizeof spec, "\"gravity\": 9.81=>\"gravity\": %s", value);
    config_error_case c = {"gravity", spec, ""};
    if (config_error_text(&c, &text, &n) != CONFIG_TEXT)
        fail_msg("no gravity in the base config");
    return text;
}

/* A sample takes each fixed value as it is and draws only for the distributions: the base config
 * with gravity uniform over [9, 10] draws one uniform for gravity, and every other byte of the
 * parameters and the task is the nominal one. */
static void a_sample_draws_only_for_the_distributions(void **state)
{
    (void)state;
    char *text = paper_with_gravity("{\"uniform\": [9, 10]}");
    rg_model *m = parse_ok(text);
    free(text);
    rg_params nom, smp;
    rg_task tnom, tsmp;
    rg_model_nominal(m, &nom, &tnom);
    rg_rng rng, ref;
    rg_rng_seed(&rng, 9);
    rg_rng_seed(&ref, 9);
    for (int i = 0; i < 50; i++) {
        rg_model_sample(m, &rng, &smp, &tsmp);
        double u = rg_rng_uniform(&ref);
        assert_true(smp.gravity == 9.0 + (10.0 - 9.0) * u);
        assert_memory_equal(&rng, &ref, sizeof rng); // one draw, no more
        nom.gravity = smp.gravity;
        assert_memory_equal(&nom, &smp, sizeof nom);
        assert_memory_equal(&tnom, &tsmp, sizeof tnom);
    }
    rg_model_free(m);
}

/* Huge but finite ranges: the uniform's midpoint (once 0.5 * (a + b) = inf) and every sample of
 * a triangular whose width overflows (once -inf every time) are finite and within the range,
 * while ordinary ranges still sample bit-identically to the textbook expressions. */
static void distributions_over_huge_finite_ranges_give_finite_values(void **state)
{
    (void)state;
    char *text = paper_with_gravity("{\"uniform\": [1e308, 1.7e308]}");
    rg_model *m = parse_ok(text);
    free(text);
    rg_params p;
    rg_model_nominal(m, &p, NULL);
    assert_true(p.gravity == 1.35e308);
    rg_rng rng;
    rg_rng_seed(&rng, 5);
    for (int i = 0; i < 10000; i++) {
        rg_model_sample(m, &rng, &p, NULL);
        if (!(p.gravity >= 1e308 && p.gravity <= 1.7e308))
            fail_msg("uniform [1e308, 1.7e308] sampled %.17g", p.gravity);
    }
    rg_model_free(m);
    static const char *const wide[] = {
        "{\"triangular\": [-1e308, 0, 1e308]}", "{\"triangular\": [-1.7e308, 1e308, 1.7e308]}",
        "{\"triangular\": [1e200, 1e300, 1.7e308]}", "{\"uniform\": [-1.7e308, 1.7e308]}"};
    for (size_t k = 0; k < sizeof wide / sizeof wide[0]; k++) {
        text = paper_with_gravity(wide[k]);
        m = parse_ok(text);
        free(text);
        rg_model_nominal(m, &p, NULL);
        assert_true(isfinite(p.gravity));
        double lo = INFINITY, hi = -INFINITY;
        for (int i = 0; i < 10000; i++) {
            rg_model_sample(m, &rng, &p, NULL);
            if (!isfinite(p.gravity))
                fail_msg("%s sampled %.17g", wide[k], p.gravity);
            lo = fmin(lo, p.gravity);
            hi = fmax(hi, p.gravity);
        }
        if (!(lo < hi))
            fail_msg("%s: every sample is %.17g", wide[k], lo);
        rg_model_free(m);
    }
    // An ordinary range: the values of a + (b - a) u and of the triangular inverse CDF, exactly.
    text = paper_with_gravity("{\"triangular\": [1, 2, 5]}");
    m = parse_ok(text);
    free(text);
    rg_rng ref; // gravity is the config's one distribution: one uniform per sample
    rg_rng_seed(&rng, 11);
    rg_rng_seed(&ref, 11);
    for (int i = 0; i < 1000; i++) {
        rg_model_sample(m, &rng, &p, NULL);
        double u = rg_rng_uniform(&ref), w = 4.0;
        double want = u * w < 1.0 ? 1.0 + sqrt(u * w * 1.0) : 5.0 - sqrt((1.0 - u) * w * 3.0);
        if (memcmp(&p.gravity, &want, sizeof want) != 0)
            fail_msg("triangular(1, 2, 5) sample %d: %.17g, the inverse CDF gives %.17g", i, p.gravity, want);
    }
    rg_model_free(m);
}

/* A normal whose reach (|mean| + 9 std: Box-Muller stays within 8.6 std) overflows is refused. */
static void normal_that_can_draw_past_the_largest_double_is_refused(void **state)
{
    (void)state;
    static const char *const bad[] = {"{\"normal\": [0, 1e308]}", "{\"normal\": [1.7e308, 1e307]}",
                                      "{\"normal\": [-1e308, 1e307]}"};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        char *text = paper_with_gravity(bad[k]), err[RG_ERRLEN];
        rg_model *m = NULL;
        int rc = rg_model_parse(text, strlen(text), "n.json", &m, err, sizeof err);
        free(text);
        assert_int_equal(rc, RG_ECONFIG);
        if (!strstr(err, "n.json: gravity.normal: mean") || !strstr(err, "can draw values beyond the largest double"))
            fail_msg("%s: %s", bad[k], err);
    }
    char *text = paper_with_gravity("{\"normal\": [0, 1e306]}");
    rg_model *m = parse_ok(text);
    free(text);
    rg_model_free(m);
}

/* Config numbers are JSON numbers (RFC 8259): cJSON alone would read these with strtod. */
static void config_numbers_must_be_json_numbers(void **state)
{
    (void)state;
    static const char *const bad[] = {"0123", "5.",  "1.e5", "-01",  "00",    ".5", "+1",
                                      "1e",   "1e+", "-",    "0x10", "1.5.2", "--1"};
    static const char *const good[] = {
        "0", "-0", "9.81", "1e5", "1E+5", "1.5e-3", "-0.0", "10", "1.7976931348623157e308"};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        char *text = paper_with_gravity(bad[k]), err[RG_ERRLEN];
        rg_model *m = NULL;
        int rc = rg_model_parse(text, strlen(text), "n.json", &m, err, sizeof err);
        free(text);
        if (rc != RG_EPARSE)
            fail_msg("gravity %s: accepted (%d: %s)", bad[k], rc, rc ? err : "");
        if (strncmp(err, "n.json: line 4 column ", 22) != 0)
            fail_msg("gravity %s: %s", bad[k], err);
    }
    for (size_t k = 0; k < sizeof good / sizeof good[0]; k++) {
        char *text = paper_with_gravity(good[k]);
        rg_model_free(parse_ok(text));
        free(text);
    }
    // Inside strings, anything goes.
    config_error_case c = {"d", "\"paper rocket\"=>\"0123 and 5. and 1.e5\"", ""};
    char *text;
    size_t n;
    assert_int_equal(config_error_text(&c, &text, &n), CONFIG_TEXT);
    rg_model_free(parse_ok(text));
    free(text);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(distributions_over_huge_finite_ranges_give_finite_values),
    cmocka_unit_test(normal_that_can_draw_past_the_largest_double_is_refused),
    cmocka_unit_test(config_numbers_must_be_json_numbers),
    cmocka_unit_test(config_error_table_base_is_valid),
    cmocka_unit_test(config_errors_name_the_file_and_the_key),
    cmocka_unit_test(config_errors_from_text_use_the_given_name),
    cmocka_unit_test(config_error_codes_tell_syntax_value_and_limit_apart),
    cmocka_unit_test(truncated_config_is_reported_as_truncated),
    cmocka_unit_test(sixteen_engines_are_accepted),
    cmocka_unit_test(config_over_the_size_limit_is_refused),
    cmocka_unit_test(paper_config_has_the_papers_numbers),
    cmocka_unit_test(omitted_keys_take_their_defaults),
    cmocka_unit_test(nominal_values_are_mode_mean_and_first_choice),
    cmocka_unit_test(triangular_samples_have_mean_a_plus_b_plus_c_over_3),
    cmocka_unit_test(uniform_samples_have_the_midpoint_mean_and_width_variance),
    cmocka_unit_test(choice_samples_are_equally_frequent),
    cmocka_unit_test(normal_samples_have_the_given_mean_and_std),
    cmocka_unit_test(sampling_is_reproducible_and_fixed_values_stay_fixed),
    cmocka_unit_test(a_sample_draws_only_for_the_distributions),
};

RG_TEST_MAIN(tests)
