/* The sensitivity study (sections II.G, III.D): its config section, the paper's table, rows files. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "runner.h"
#include "testutil.h"
#include "rocketgym/analysis.h"
#include "rocketgym/error.h"
#include "rocketgym/model.h"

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
    for (long i = 0; i < rows.n; i++) {
        const double *v = rows.v[i];
        double y = rows.y[i];
        if (v[RG_SENS_FMLD] < v[RG_SENS_M] * 9.81) {
            if (y != 0)
                fail_msg("row %ld: thrust below weight, max height %g, expected 0", i + 1, y);
        } else if (paper[i] > 10 && fabs(y - paper[i]) > 0.01 * paper[i]) {
            fail_msg("row %ld: max height %.4f m, the paper has %.4f m", i + 1, y, paper[i]);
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
    assert_string_equal(err, "edited.json: sensitivity.parameters.F_side: unknown parameter (expected m, h, F_mld or F_lat)");
    rg_model_free(m);
    // A parameter must be a distribution, and masses positive over their range.
    assert_int_equal(load_edited("\"h\": {\"triangular\": [3, 4, 5]", "\"h\": {\"uniform\": [-1, 5]", &m, &s, err,
                                 sizeof err),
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

static void sensitivity_run_same_for_any_thread_count(void **state)
{
    (void)state;
    rg_model *m;
    rg_sens *s = study(&m);
    rg_sens_result a, b;
    assert_int_equal(rg_sens_count(s), 4);
    assert_int_equal(rg_sens_run(s, 200, 99, 1, &a), 0);
    assert_int_equal(rg_sens_run(s, 200, 99, 2, &b), 0);
    assert_memory_equal(a.y, b.y, 200 * 6 * sizeof(double));
    assert_memory_equal(a.x, b.x, 200 * 6 * 4 * sizeof(double));
    assert_memory_equal(a.index, b.index, sizeof a.index);
    // The mass dominates: heavier rockets climb less.
    assert_true(a.spearman[RG_SENS_M] < -0.9);
    assert_true(a.index[RG_SENS_M].ST > 0.8);
    assert_true(a.y[a.best] >= a.y_max);
    rg_sens_result_free(&a);
    rg_sens_result_free(&b);
    rg_sens_free(s);
    rg_model_free(m);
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

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(sensitivity_nonfinite_flight_is_not_a_height),
    cmocka_unit_test(sensitivity_paper_table_rows),
    cmocka_unit_test(sensitivity_config_rejects_unknown_parameter),
    cmocka_unit_test(sensitivity_rows_reject_missing_column),
    cmocka_unit_test(sensitivity_rows_reject_non_number),
    cmocka_unit_test(sensitivity_run_same_for_any_thread_count),
};

RG_TEST_MAIN(tests)
