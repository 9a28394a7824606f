/* The library links and reports its version. */
#include "rocketgym/rocketgym.h"
#include "runner.h"

static void version_matches_header(void **state)
{
    (void)state;
    assert_string_equal(rg_version(), RG_VERSION_STRING);
    assert_int_equal(rg_version_number(), RG_VERSION_MAJOR * 10000 + RG_VERSION_MINOR * 100 + RG_VERSION_PATCH);
}

static void every_builtin_config_loads(void **state)
{
    (void)state;
    int count = 0;
    for (int i = 0; rg_builtin_name(i); i++, count++) {
        char spec[64], err[RG_ERRLEN];
        rg_model *m = NULL;
        snprintf(spec, sizeof spec, "builtin:%s", rg_builtin_name(i));
        int rc = rg_model_load(spec, &m, err, sizeof err);
        if (rc)
            fail_msg("%s", err);
        rg_model_free(m);
    }
    assert_true(count >= 3);
}

static void every_ladder_rung_is_a_distinct_builtin_config_that_loads(void **state)
{
    (void)state;
    int count = 0;
    for (const rg_rung *r; (r = rg_ladder_rung(count)); count++) {
        char spec[64], err[RG_ERRLEN];
        rg_model *m = NULL;
        snprintf(spec, sizeof spec, "builtin:%s", r->name);
        assert_string_equal(r->config, spec);
        assert_non_null(rg_builtin_config(r->name));
        if (rg_model_load(r->config, &m, err, sizeof err))
            fail_msg("%s", err);
        rg_model_free(m);
        assert_true(r->gym_id[0] && r->summary[0]);
        for (int k = 0; k < count; k++) {
            assert_string_not_equal(rg_ladder_rung(k)->name, r->name);
            assert_string_not_equal(rg_ladder_rung(k)->gym_id, r->gym_id);
        }
    }
    assert_string_equal(rg_ladder_rung(0)->name, "takeoff"); // the default task is the first rung
    assert_null(rg_ladder_rung(-1));
    assert_true(count >= 2);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(version_matches_header),
    cmocka_unit_test(every_builtin_config_loads),
    cmocka_unit_test(every_ladder_rung_is_a_distinct_builtin_config_that_loads),
};

RG_TEST_MAIN(tests)
