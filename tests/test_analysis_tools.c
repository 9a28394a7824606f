/* The linearize and sensitivity command lines: outputs, determinism, and bad input. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include <cjson/cJSON.h>

#include "testutil.h"

#define BIN RG_BIN_DIR "/"
#define DATA RG_SOURCE_DIR "/tests/data/analysis/"

/* A fresh temporary directory for one test, removed by cleanup(). */
static char tmp[1024];

static void make_tmp(void) { tu_tmpdir(tmp, sizeof tmp, "analysis"); }

static void cleanup(void) { assert_int_equal(tu_remove_tree(tmp), 0); }

/* Runs a shell command line; returns its exit status. */
static int run(const char *fmt, ...) RG_PRINTF(1, 2);
static int run(const char *fmt, ...)
{
    char cmd[2048];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(cmd, sizeof cmd, fmt, ap);
    va_end(ap);
    int st = system(cmd);
    assert_true(WIFEXITED(st));
    return WEXITSTATUS(st);
}

/* Reads dir/name (NUL-terminated) or returns NULL; the caller frees it. */
static char *slurp(const char *dir, const char *name, size_t *len)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return tu_read_file(path, len);
}

static int starts_with(const char *s, const char *prefix) { return strncmp(s, prefix, strlen(prefix)) == 0; }

static int exists(const char *dir, const char *name)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return tu_exists(path);
}

static void sensitivity_tool_threads_byte_identical(void **state)
{
    (void)state;
    make_tmp();
    assert_int_equal(run(BIN "sensitivity --samples 300 --seed 5 --threads 1 --out %s/t1 > /dev/null", tmp), 0);
    assert_int_equal(run(BIN "sensitivity --samples 300 --seed 5 --threads 2 --out %s/t2 > /dev/null", tmp), 0);
    const char *files[3] = {"samples.csv", "summary.json", "histograms.csv"};
    char d1[1100], d2[1100];
    snprintf(d1, sizeof d1, "%s/t1", tmp);
    snprintf(d2, sizeof d2, "%s/t2", tmp);
    for (int i = 0; i < 3; i++) {
        size_t n1, n2;
        char *a = slurp(d1, files[i], &n1), *b = slurp(d2, files[i], &n2);
        assert_non_null(a);
        assert_non_null(b);
        assert_int_equal(n1, n2);
        assert_memory_equal(a, b, n1);
        if (i == 0) { // header and 300 x 6 flights
            assert_true(starts_with(a, "sample,matrix,m,h,F_mld,F_lat,max_height\n0,A,"));
            int64_t lines = 0;
            for (char *c = a; *c; c++)
                lines += *c == '\n';
            assert_int_equal(lines, 1 + 300 * 6);
        }
        if (i == 1) {
            cJSON *j = cJSON_Parse(a);
            assert_non_null(j);
            cJSON *m = cJSON_GetObjectItem(cJSON_GetObjectItem(j, "parameters"), "m");
            assert_non_null(m);
            assert_non_null(cJSON_GetObjectItem(m, "S1_ci"));
            assert_non_null(cJSON_GetObjectItem(m, "ST"));
            assert_non_null(cJSON_GetObjectItem(m, "spearman"));
            assert_non_null(cJSON_GetObjectItem(cJSON_GetObjectItem(j, "best"), "max_height"));
            cJSON_Delete(j);
        }
        free(a);
        free(b);
    }
    cleanup();
}

/* Runs sensitivity with args, expecting status 2, a message containing want, and no DIR. */
static void expect_bad_input(const char *args, const char *want)
{
    make_tmp();
    assert_int_equal(run(BIN "sensitivity %s --out %s/out > %s/stdout 2> %s/stderr", args, tmp, tmp, tmp), 2);
    char *err = slurp(tmp, "stderr", NULL);
    assert_non_null(err);
    if (!strstr(err, want))
        fail_msg("stderr '%s' lacks '%s'", err, want);
    free(err);
    assert_false(exists(tmp, "out"));
    cleanup();
}

static void sensitivity_tool_unknown_parameter_exit_2_no_output(void **state)
{
    (void)state;
    expect_bad_input("--config " DATA "unknown_parameter.json",
                     "sensitivity: " DATA "unknown_parameter.json: sensitivity.parameters.F_side: unknown parameter");
}

static void sensitivity_tool_rows_missing_column_exit_2_no_output(void **state)
{
    (void)state;
    expect_bad_input("--rows " DATA "rows_missing_column.csv",
                     DATA "rows_missing_column.csv: line 1: missing column 'F_lat'");
}

static void sensitivity_tool_rows_not_number_exit_2_no_output(void **state)
{
    (void)state;
    expect_bad_input("--rows " DATA "rows_not_number.csv",
                     DATA "rows_not_number.csv: line 3: column h: 'tall' is not a finite number");
    expect_bad_input("--samples 0", "--samples: 0 is out of range");
}

static void sensitivity_tool_rows_writes_max_height(void **state)
{
    (void)state;
    make_tmp();
    assert_int_equal(run(BIN "sensitivity --rows " DATA "paper_table.csv --out %s/out > /dev/null", tmp), 0);
    char dir[1100];
    snprintf(dir, sizeof dir, "%s/out", tmp);
    char *csv = slurp(dir, "rows.csv", NULL);
    assert_non_null(csv);
    assert_true(
        starts_with(csv, "m,h,F_mld,F_lat,max_height\n1976,4.1702,19123,1333.3,0\n419.5747,3.2673,21515,1381.1,330."));
    free(csv);
    assert_false(exists(dir, "samples.csv"));
    cleanup();
}

/* A row whose flight's state overflows (20 orders of magnitude of thrust on 1e-300 kg) has no
 * height: nan, not the 0 of a rocket that stayed on the pad. */
static void sensitivity_tool_rows_record_a_nonfinite_flight_as_nan(void **state)
{
    (void)state;
    make_tmp();
    char rows[1200];
    snprintf(rows, sizeof rows, "%s/rows.in.csv", tmp);
    static const char text[] = "m,h,F_mld,F_lat\n1e-300,4,1e300,1200\n1000,4,20000,1200\n";
    tu_write_file(rows, text, strlen(text));
    assert_int_equal(run(BIN "sensitivity --rows %s --threads 1 --out %s/out > /dev/null", rows, tmp), 0);
    char dir[1100];
    snprintf(dir, sizeof dir, "%s/out", tmp);
    char *csv = slurp(dir, "rows.csv", NULL);
    assert_non_null(csv);
    if (!starts_with(csv, "m,h,F_mld,F_lat,max_height\n1e-300,4,1e+300,1200,nan\n1000,4,20000,1200,81.0"))
        fail_msg("rows.csv:\n%s", csv);
    free(csv);
    cleanup();
}

static double num(const cJSON *a, int i) { return cJSON_GetArrayItem(a, i)->valuedouble; }

static void linearize_tool_json_matches_paper(void **state)
{
    (void)state;
    make_tmp();
    assert_int_equal(run(BIN "linearize --json > %s/lin.json", tmp), 0);
    char *text = slurp(tmp, "lin.json", NULL);
    cJSON *j = cJSON_Parse(text);
    assert_non_null(j);
    cJSON *states = cJSON_GetObjectItem(j, "states"), *inputs = cJSON_GetObjectItem(j, "inputs");
    assert_int_equal(cJSON_GetArraySize(states), 12);
    assert_string_equal(cJSON_GetArrayItem(states, 3)->valuestring, "vx");
    assert_int_equal(cJSON_GetArraySize(inputs), 3);
    assert_string_equal(cJSON_GetArrayItem(inputs, 0)->valuestring, "M1D");
    cJSON *A = cJSON_GetObjectItem(j, "A"), *B = cJSON_GetObjectItem(j, "B");
    assert_int_equal(cJSON_GetArraySize(A), 12);
    assert_true(fabs(num(cJSON_GetArrayItem(A, 4), 6) - 8.7519) < 5e-5);
    assert_true(fabs(num(cJSON_GetArrayItem(B, 3), 0) - 3.978e-4) < 5e-8);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(j, "C")), 3);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetArrayItem(cJSON_GetObjectItem(j, "D"), 0)), 3);
    cJSON *eig = cJSON_GetObjectItem(j, "eigenvalues");
    assert_int_equal(cJSON_GetArraySize(eig), 12);
    assert_true(fabs(num(cJSON_GetArrayItem(eig, 11), 0) - 0.1481) < 5e-5);
    assert_true(cJSON_IsFalse(cJSON_GetObjectItem(j, "stable")));
    assert_true(cJSON_IsFalse(cJSON_GetObjectItem(j, "equilibrium")));
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(j, "residual")), 12);
    cJSON_Delete(j);
    free(text);
    // The text report says the point is not an equilibrium.
    assert_int_equal(run(BIN "linearize --situation 3 > %s/lin.txt", tmp), 0);
    text = slurp(tmp, "lin.txt", NULL);
    assert_non_null(strstr(text, "NOT an equilibrium"));
    assert_non_null(strstr(text, "eig(A)"));
    free(text);
    assert_int_equal(run(BIN "linearize --situation 5 2> /dev/null"), 2);
    assert_int_equal(run(BIN "linearize --out x.csv 2> /dev/null"), 2);
    cleanup();
}

static void linearize_tool_compare_writes_csv(void **state)
{
    (void)state;
    make_tmp();
    assert_int_equal(run(BIN "linearize --compare --out %s/cmp.csv --input-scale 1.2 > /dev/null", tmp), 0);
    char *csv = slurp(tmp, "cmp.csv", NULL);
    assert_non_null(csv);
    assert_true(starts_with(csv, "t,x_nonlinear,x_linear,y_nonlinear,y_linear,z_nonlinear,z_linear\n0,0,0,0,0,0,0\n"));
    int64_t lines = 0;
    for (char *c = csv; *c; c++)
        lines += *c == '\n';
    assert_int_equal(lines, 1 + 151); // 0..15 s at 0.1 s
    free(csv);
    assert_int_equal(run(BIN "linearize --compare --out %s/cmp.csv.gz > /dev/null", tmp), 0);
    assert_int_equal(run("gzip -t %s/cmp.csv.gz", tmp), 0);
    assert_int_equal(run(BIN "linearize --compare 2> /dev/null"), 2);
    cleanup();
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(sensitivity_tool_threads_byte_identical),
    cmocka_unit_test(sensitivity_tool_unknown_parameter_exit_2_no_output),
    cmocka_unit_test(sensitivity_tool_rows_missing_column_exit_2_no_output),
    cmocka_unit_test(sensitivity_tool_rows_not_number_exit_2_no_output),
    cmocka_unit_test(sensitivity_tool_rows_writes_max_height),
    cmocka_unit_test(sensitivity_tool_rows_record_a_nonfinite_flight_as_nan),
    cmocka_unit_test(linearize_tool_json_matches_paper),
    cmocka_unit_test(linearize_tool_compare_writes_csv),
};

RG_TEST_MAIN(tests)
