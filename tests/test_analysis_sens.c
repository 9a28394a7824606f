/* The sensitivity study (sections II.G, III.D): its config section, the paper's table, rows files. */
#include <inttypes.h>
#include <limits.h>
#include <math.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

#include "io.h"
#include "rocketgym/analysis.h"
#include "rocketgym/error.h"
#include "rocketgym/model.h"
#include "runner.h"
#include "sens_internal.h"
#include "sens_rows.h"
#include "testutil.h"

#define DATA RG_SOURCE_DIR "/tests/data/analysis/"

static rg_sens *study(rg_model **m)
{
    char err[RG_ERRLEN];
    rg_sens *s = NULL;
    if (rg_model_load("builtin:sensitivity", m, err, sizeof err))
        fail_msg("%s", err);
    if (rg_sens_create(*m, &s, err, sizeof err))
        fail_msg("%s", err);
    return s;
}

static void sensitivity_paper_table_rows(void **state)
{
    (void)state;
    // The paper's heights with their decimal points restored (see the notes); 0 where thrust < weight.
    const double paper[10] = {0, 331.7001, 59.780, 237.048, 147.6062, 0, 2.368, 49.3481, 0, 314.7051};
    char err[RG_ERRLEN];
    rg_model *m;
    rg_sens *s = study(&m);
    rg_sens_rows rows;
    if (rg_sens_rows_load(DATA "paper_table.csv", &rows, err, sizeof err))
        fail_msg("%s", err);
    assert_int_equal(rows.n, 10);
    assert_int_equal(rg_sens_rows_eval(s, &rows, 2), 0);
    for (int64_t i = 0; i < rows.n; i++) {
        const double *v = rows.v[i];
        double y = rows.y[i];
        if (v[RG_SENS_FMLD] < v[RG_SENS_M] * 9.81) {
            if (y != 0)
                fail_msg("row %" PRId64 ": thrust below weight, max height %g, expected 0", i + 1, y);
        } else if (paper[i] > 10 && fabs(y - paper[i]) > 0.01 * paper[i]) {
            fail_msg("row %" PRId64 ": max height %.4f m, the paper has %.4f m", i + 1, y, paper[i]);
        } else {
            assert_true(y > 0);
        }
    }
    rg_sens_rows_free(&rows);
    rg_sens_free(s);
    rg_model_free(m);
}

/* The builtin config with the text from replaced by to. */
static int load_edited(const char *from, const char *to, rg_model **m, rg_sens **s, char *err, size_t errlen)
{
    const char *src = rg_builtin_config("sensitivity");
    const char *at = strstr(src, from);
    assert_non_null(at);
    size_t n = strlen(src) + strlen(to);
    char *text = malloc(n + 1);
    assert_non_null(text);
    size_t pre = (size_t)(at - src);
    memcpy(text, src, pre);
    strcpy(text + pre, to);
    strcat(text, at + strlen(from));
    int rc = rg_model_parse(text, strlen(text), "edited.json", m, err, errlen);
    free(text);
    assert_int_equal(rc, 0);
    return rg_sens_create(*m, s, err, errlen);
}

static void sensitivity_config_rejects_unknown_parameter(void **state)
{
    (void)state;
    char err[RG_ERRLEN];
    rg_model *m = NULL;
    rg_sens *s = NULL;
    assert_int_equal(load_edited("\"F_lat\": {", "\"F_side\": {", &m, &s, err, sizeof err), RG_ECONFIG);
    assert_null(s);
    assert_string_equal(
        err, "edited.json: sensitivity.parameters.F_side: unknown parameter (expected m, h, F_mld or F_lat)");
    rg_model_free(m);
    // A parameter must be a distribution, and masses positive over their range.
    assert_int_equal(
        load_edited("\"h\": {\"triangular\": [3, 4, 5]", "\"h\": {\"uniform\": [-1, 5]", &m, &s, err, sizeof err),
        RG_ECONFIG);
    assert_non_null(strstr(err, "edited.json: sensitivity.parameters.h.uniform: must be positive"));
    rg_model_free(m);
    assert_int_equal(load_edited("\"lateral_engines\": [\"T1\", \"T2\"]", "\"lateral_engines\": [\"T1\", \"T9\"]", &m,
                                 &s, err, sizeof err),
                     RG_ECONFIG);
    assert_string_equal(err, "edited.json: sensitivity.lateral_engines[1]: no engine named 'T9'");
    rg_model_free(m);
    // The model's own config has no sensitivity section.
    assert_int_equal(rg_model_load("builtin:paper", &m, err, sizeof err), 0);
    assert_int_equal(rg_sens_create(m, &s, err, sizeof err), RG_ECONFIG);
    assert_non_null(strstr(err, "builtin:paper: sensitivity: missing"));
    rg_model_free(m);
}

static void sensitivity_rows_reject_missing_column(void **state)
{
    (void)state;
    char err[RG_ERRLEN];
    rg_sens_rows rows;
    assert_int_equal(rg_sens_rows_load(DATA "rows_missing_column.csv", &rows, err, sizeof err), RG_EPARSE);
    assert_string_equal(err, DATA "rows_missing_column.csv: line 1: missing column 'F_lat' "
                                  "(the header must name m,h,F_mld,F_lat)");
    assert_null(rows.v);
}

static void sensitivity_rows_reject_non_number(void **state)
{
    (void)state;
    char err[RG_ERRLEN];
    rg_sens_rows rows;
    assert_int_equal(rg_sens_rows_load(DATA "rows_not_number.csv", &rows, err, sizeof err), RG_EPARSE);
    assert_string_equal(err, DATA "rows_not_number.csv: line 3: column h: 'tall' is not a finite number");
    assert_null(rows.v);
    assert_int_equal(rg_sens_rows_load(DATA "no_such_file.csv", &rows, err, sizeof err), RG_EIO);
    assert_non_null(strstr(err, "no_such_file.csv: cannot open"));
}

/* rg_sens_run on threads threads. */
static int run_on(const rg_sens *s, int64_t n, uint64_t seed, int threads, rg_sens_result *out)
{
    rg_sens_opts o = RG_SENS_OPTS_INIT;
    o.threads = threads;
    return rg_sens_run(s, n, seed, &o, out);
}

static void sensitivity_run_same_for_any_thread_count(void **state)
{
    (void)state;
    rg_model *m;
    rg_sens *s = study(&m);
    rg_sens_result a, b;
    assert_int_equal(rg_sens_count(s), 4);
    assert_int_equal(rg_sens_run(s, 200, 99, NULL, &a), 0); // the defaults: one thread
    assert_int_equal(run_on(s, 200, 99, 2, &b), 0);
    assert_memory_equal(a.y, b.y, 200 * 6 * sizeof(double));
    assert_memory_equal(a.x, b.x, 200 * 6 * 4 * sizeof(double));
    assert_memory_equal(a.index, b.index, sizeof a.index);
    // The mass dominates: heavier rockets climb less.
    assert_true(a.spearman[RG_SENS_M] < -0.9);
    assert_true(a.index[RG_SENS_M].ST > 0.8);
    assert_true(a.y[a.best] >= a.y_max);
    rg_sens_result_free(&a);
    rg_sens_result_free(&b);
    // Options of a size this library does not know are refused.
    rg_sens_opts o = RG_SENS_OPTS_INIT;
    o.size = sizeof o - sizeof(void *);
    assert_int_equal(rg_sens_run(s, 10, 99, &o, &a), RG_EINVAL);
    rg_sens_free(s);
    rg_model_free(m);
}

/* Without a result, rg_sens_write only checks the paths it would write: it creates nothing, and
 * refuses a directory whose own path fits but whose files' would not. */
static void sensitivity_write_without_a_result_checks_the_paths_only(void **state)
{
    (void)state;
    char tmp[1024], dir[PATH_MAX + 64], err[RG_ERRLEN];
    tu_tmpdir(tmp, sizeof tmp, "sens");
    snprintf(dir, sizeof dir, "%s/out", tmp);
    assert_int_equal(rg_sens_write(NULL, NULL, dir, err, sizeof err), RG_OK);
    assert_false(tu_exists(dir));
    size_t len = strlen(tmp);
    memcpy(dir, tmp, len);
    while (len < PATH_MAX - 12) { // components of 200 bytes, up to 11 bytes short of the limit
        size_t n = PATH_MAX - 12 - len - 1 < 200 ? PATH_MAX - 12 - len - 1 : 200;
        dir[len++] = '/';
        memset(dir + len, 'd', n);
        len += n;
    }
    dir[len] = '\0';
    assert_int_equal(rg_path_check(dir, NULL, err, sizeof err), RG_OK); // the directory alone fits
    assert_int_equal(rg_sens_write(NULL, NULL, dir, err, sizeof err), RG_ELIMIT);
    assert_non_null(strstr(err, "path too long"));
    assert_int_equal(rg_sens_write(NULL, NULL, "", err, sizeof err), RG_EINVAL);
}

/* A sensitivity flight whose state stops being finite has no height: NaN, not 0. */
static void sensitivity_nonfinite_flight_is_not_a_height(void **state)
{
    (void)state;
    rg_model *m = tu_load_model("builtin:sensitivity");
    rg_sens *s;
    char err[RG_ERRLEN];
    assert_int_equal(rg_sens_create(m, &s, err, sizeof err), 0);
    double v[RG_SENS_NPARAM];
    rg_sens_nominal(s, v);
    assert_true(isfinite(rg_sens_max_height(s, v)));
    v[RG_SENS_M] = 1e-300; // then 20 kN give an acceleration that overflows
    v[RG_SENS_FMLD] = 1e300;
    assert_true(isnan(rg_sens_max_height(s, v)));
    rg_sens_free(s);
    rg_model_free(m);
}

/* builtin:sensitivity with the text `from` replaced by `to` (each must occur). */
static rg_sens *variant(rg_model **m, const char *const *edits)
{
    char err[RG_ERRLEN], *text = strdup(rg_builtin_config("sensitivity"));
    assert_non_null(text);
    for (const char *const *e = edits; e && e[0]; e += 2) {
        char *at = strstr(text, e[0]);
        if (!at)
            fail_msg("the builtin config has no '%s'", e[0]);
        size_t head = (size_t)(at - text), n = strlen(text) - head - strlen(e[0]);
        char *next = malloc(head + strlen(e[1]) + n + 1);
        assert_non_null(next);
        memcpy(next, text, head);
        strcpy(next + head, e[1]);
        strcat(next, at + strlen(e[0]));
        free(text);
        text = next;
    }
    rg_sens *s = NULL;
    if (rg_model_parse(text, strlen(text), "variant", m, err, sizeof err) || rg_sens_create(*m, &s, err, sizeof err))
        fail_msg("%s", err);
    free(text);
    return s;
}

static void draw_scalar(void *user, rg_rng *rng, double *x)
{
    const rg_sens *s = user;
    for (int i = 0; i < s->k; i++)
        x[i] = rg_param_sample(&s->dist[s->ids[i]], rng);
}

static double objective_scalar(void *user, const double *x) { return rg_sens_objective(user, x); }

static void sensitivity_batch_flights_equal_the_scalar_flights_bit_for_bit(void **state)
{
    (void)state;
    // Each variant reaches other endings: the builtin (on and off the pad), Euler with substeps,
    // no pad, int64_t flights that tip over and crash or lock the gimbal, overflowing flights.
    static const char *const builtin[] = {NULL};
    static const char *const euler[] = {"\"integrator\": \"rk4\", \"substeps\": 1",
                                        "\"integrator\": \"euler\", \"substeps\": 3", NULL};
    static const char *const no_pad[] = {"\"ground\": true", "\"ground\": false", NULL};
    static const char *const wild[] = {"\"duration\": 4,",
                                       "\"duration\": 30, \"substeps\": 2,",
                                       "\"substeps\": 1,",
                                       "",
                                       "\"triangular\": [1000, 1250, 1500]",
                                       "\"uniform\": [0, 200000]",
                                       "\"triangular\": [3, 4, 5]",
                                       "\"uniform\": [0.5, 20]",
                                       NULL};
    static const char *const overflow[] = {"\"triangular\": [400, 1400, 2400]",
                                           "\"choice\": [1e-300, 1e-30, 1000, 2]",
                                           "\"triangular\": [19000, 20500, 22000]",
                                           "\"choice\": [1e300, 20000, 0, 1e308]",
                                           "\"triangular\": [1000, 1250, 1500]",
                                           "\"choice\": [0, 1e300, 1500]",
                                           NULL};
    const char *const *variants[] = {builtin, euler, no_pad, wild, overflow};
    for (size_t v = 0; v < sizeof variants / sizeof variants[0]; v++) {
        rg_model *m;
        rg_sens *s = variant(&m, variants[v]);
        const int64_t n = 300;
        const int k = rg_sens_count(s);
        size_t flights = (size_t)n * (size_t)(k + 2);
        double *x = malloc(flights * (size_t)k * sizeof *x), *y = malloc(flights * sizeof *y);
        assert_non_null(x);
        assert_non_null(y);
        assert_int_equal(rg_saltelli_evaluate(k, 0, n, 5 + v, 1, draw_scalar, objective_scalar, s, x, y), 0);
        rg_sens_result r;
        assert_int_equal(run_on(s, n, 5 + v, 2, &r), 0);
        assert_memory_equal(r.x, x, flights * (size_t)k * sizeof *x);
        assert_memory_equal(r.y, y, flights * sizeof *y);
        int nan = 0;
        for (size_t f = 0; f < flights; f++)
            nan |= isnan(y[f]);
        if (v == 4)
            assert_true(nan); // the overflowing variant has flights without a height
        rg_sens_result_free(&r);
        free(x);
        free(y);
        rg_sens_free(s);
        rg_model_free(m);
    }
}

typedef struct seen {
    atomic_int inside; // 1 while a call runs
    int overlapped;    // a call began while another ran
    int64_t calls, last, total, finals;
    int backwards; // done went down
    int64_t boot_calls, boot_last, boot_finals;
} seen;

static void count_progress(void *user, const char *what, int64_t done, int64_t total, int final)
{
    seen *p = user;
    if (atomic_exchange(&p->inside, 1))
        p->overlapped = 1;
    if (strcmp(what, "samples") != 0) { // then the bootstrap replicates
        p->boot_calls++;
        p->boot_last = done;
        p->boot_finals += final;
    } else {
        p->calls++;
        p->backwards |= done < p->last;
        p->last = done;
        p->total = total;
        p->finals += final;
    }
    atomic_store(&p->inside, 0);
}

static void sensitivity_progress_counts_samples_then_replicates_each_ending_once(void **state)
{
    (void)state;
    rg_model *m;
    rg_sens *s = study(&m);
    for (int threads = 1; threads <= 3; threads++) {
        seen p = {0};
        rg_sens_result r, plain;
        rg_sens_opts o = RG_SENS_OPTS_INIT;
        o.threads = threads;
        o.progress = count_progress;
        o.user = &p;
        assert_int_equal(rg_sens_run(s, 1000, 3, &o, &r), 0);
        assert_int_equal(run_on(s, 1000, 3, threads, &plain), 0);
        assert_memory_equal(r.y, plain.y, 1000 * 6 * sizeof(double)); // progress changes nothing
        assert_false(p.overlapped);
        assert_false(p.backwards);
        assert_int_equal(p.total, 1000);
        assert_int_equal(p.last, 1000);
        assert_int_equal(p.finals, 1);
        assert_true(p.calls > 10);          // along the way, not only at the end
        assert_int_equal(p.boot_last, 200); // the config's bootstrap replicates
        assert_int_equal(p.boot_finals, 1);
        assert_true(p.boot_calls > 1);
        rg_sens_result_free(&r);
        rg_sens_result_free(&plain);
    }
    rg_sens_free(s);
    rg_model_free(m);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(sensitivity_nonfinite_flight_is_not_a_height),
    cmocka_unit_test(sensitivity_paper_table_rows),
    cmocka_unit_test(sensitivity_config_rejects_unknown_parameter),
    cmocka_unit_test(sensitivity_rows_reject_missing_column),
    cmocka_unit_test(sensitivity_rows_reject_non_number),
    cmocka_unit_test(sensitivity_run_same_for_any_thread_count),
    cmocka_unit_test(sensitivity_write_without_a_result_checks_the_paths_only),
    cmocka_unit_test(sensitivity_batch_flights_equal_the_scalar_flights_bit_for_bit),
    cmocka_unit_test(sensitivity_progress_counts_samples_then_replicates_each_ending_once),
};

RG_TEST_MAIN(tests)
