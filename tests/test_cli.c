/* The one integer parser of every flag (apps/cli.c): decimal digits only, a '-' only for signed
 * values, no whitespace, no '+', no base prefix, the full range checked and never wrapped. */
#include <limits.h>
#include <stdint.h>
#include <string.h>

#include "cli.h"
#include "testutil.h"

static void cli_u64_takes_0_to_2_64_minus_1_and_nothing_else(void **state)
{
    (void)state;
    uint64_t v = 7;
    assert_int_equal(cli_u64("t", "--seed", "0", &v), 0);
    assert_true(v == 0);
    assert_int_equal(cli_u64("t", "--seed", "18446744073709551615", &v), 0);
    assert_true(v == UINT64_MAX);
    assert_int_equal(cli_u64("t", "--seed", "007", &v), 0);
    assert_true(v == 7);
    static const char *const bad[] = {
        "",   " -1", "-1", " 1", "1 ", "+1", "\t1", "0x10", "1e3", "18446744073709551616", "99999999999999999999999",
        "-0", "1.0", "１"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        v = 42;
        if (cli_u64("t", "--seed", bad[i], &v) != -1)
            fail_msg("cli_u64 accepted '%s' as %llu", bad[i], (unsigned long long)v);
        assert_true(v == 42); // untouched
    }
}

static void cli_long_checks_its_range_and_refuses_whitespace_and_plus(void **state)
{
    (void)state;
    long v = 0;
    assert_int_equal(cli_long("t", "--n", "-5", -10, 10, &v), 0);
    assert_int_equal(v, -5);
    assert_int_equal(cli_long("t", "--n", "9223372036854775807", LONG_MIN, LONG_MAX, &v), 0);
    assert_true(v == LONG_MAX);
    assert_int_equal(cli_long("t", "--n", "-9223372036854775808", LONG_MIN, LONG_MAX, &v), 0);
    assert_true(v == LONG_MIN);
    static const char *const bad[] = {"",
                                      " 5",
                                      "5 ",
                                      "+5",
                                      "--5",
                                      "-",
                                      "0x5",
                                      "5e0",
                                      "9223372036854775808",
                                      "-9223372036854775809",
                                      "18446744073709551621",
                                      " -1"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        v = 42;
        if (cli_long("t", "--n", bad[i], LONG_MIN, LONG_MAX, &v) != -1)
            fail_msg("cli_long accepted '%s' as %ld", bad[i], v);
        assert_int_equal(v, 42);
    }
    assert_int_equal(cli_long("t", "--n", "11", -10, 10, &v), -1);
    assert_int_equal(cli_long("t", "--n", "-11", -10, 10, &v), -1);
}

static void cli_double_refuses_leading_whitespace_and_non_finite(void **state)
{
    (void)state;
    double v = 0;
    assert_int_equal(cli_double("t", "--dt", "0.25", 0, 1, &v), 0);
    assert_true(v == 0.25);
    static const char *const bad[] = {"", " 0.1", "\n0.1", "0.1 ", "nan", "inf", "1e999", "0.1x"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
        if (cli_double("t", "--dt", bad[i], -1e300, 1e300, &v) != -1)
            fail_msg("cli_double accepted '%s'", bad[i]);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(cli_u64_takes_0_to_2_64_minus_1_and_nothing_else),
    cmocka_unit_test(cli_long_checks_its_range_and_refuses_whitespace_and_plus),
    cmocka_unit_test(cli_double_refuses_leading_whitespace_and_non_finite),
};

RG_TEST_MAIN(tests)
