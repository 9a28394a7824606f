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

/* Loads spec into *m and makes its environment; fails the test with the loader's message. */
static rg_env *env_of(const char *spec, rg_model **m)
{
    char err[RG_ERRLEN];
    rg_env *e = NULL;
    if (rg_model_load(spec, m, err, sizeof err) || rg_env_create(*m, &e, err, sizeof err))
        fail_msg("%s: %s", spec, err);
    return e;
}

static void every_rungs_continuous_form_is_a_box_on_the_same_rocket_with_its_own_id(void **state)
{
    (void)state;
    int forms = 0;
    for (int i = 0; rg_ladder_rung(i); i++) {
        const rg_rung *r = rg_ladder_rung(i);
        assert_true((r->continuous == NULL) == (r->continuous_id == NULL));
        if (!r->continuous)
            continue;
        forms++;
        rg_model *md = NULL, *mc = NULL;
        rg_env *ed = env_of(r->config, &md), *ec = env_of(r->continuous, &mc);
        rg_action_space sd, sc;
        assert_int_equal(rg_model_action_space(md, &sd), 0);
        assert_int_equal(rg_model_action_space(mc, &sc), 0);
        assert_int_equal(sd.kind, RG_ACTION_DISCRETE);
        assert_int_equal(sc.kind, RG_ACTION_BOX);
        // The same controls: a box dimension for each bit of the mask (and the throttle's level).
        assert_int_equal(sc.dims, sd.dims);
        assert_memory_equal(sc.engine, sd.engine, sizeof sd.engine);
        assert_int_equal(rg_model_engine_count(mc), rg_model_engine_count(md));
        for (int k = 0; k < rg_model_engine_count(md); k++)
            assert_string_equal(rg_model_engine_name(mc, k), rg_model_engine_name(md, k));
        assert_int_equal(rg_obs_size(mc), rg_obs_size(md));
        for (int k = 0; k < rg_obs_size(md); k++)
            assert_string_equal(rg_obs_name(mc, k), rg_obs_name(md, k));
        // The same rocket and start on the same seed.
        for (uint64_t seed = 1; seed <= 20; seed++) {
            float od[64], oc[64];
            double xd[RG_NSTATE], xc[RG_NSTATE];
            rg_params pd, pc;
            assert_true(rg_obs_size(md) <= 64);
            assert_int_equal(rg_env_reset(ed, seed, od, NULL), 0);
            assert_int_equal(rg_env_reset(ec, seed, oc, NULL), 0);
            assert_memory_equal(oc, od, sizeof od[0] * (size_t)rg_obs_size(md));
            assert_int_equal(rg_env_state(ed, xd, &pd), 0);
            assert_int_equal(rg_env_state(ec, xc, &pc), 0);
            assert_memory_equal(xc, xd, sizeof xd);
            assert_true(pc.mass == pd.mass && pc.inertia_t == pd.inertia_t && pc.gravity == pd.gravity);
            assert_memory_equal(pc.force, pd.force, sizeof pd.force);
            assert_true(pc.wind_speed == pd.wind_speed && pc.density == pd.density);
        }
        rg_env_free(ed);
        rg_env_free(ec);
        rg_model_free(md);
        rg_model_free(mc);
        // Its config and id are no other form's, its id no rung's.
        for (int k = 0; rg_ladder_rung(k); k++) {
            const rg_rung *o = rg_ladder_rung(k);
            assert_string_not_equal(r->continuous_id, o->gym_id);
            if (k != i && o->continuous) {
                assert_string_not_equal(r->continuous, o->continuous);
                assert_string_not_equal(r->continuous_id, o->continuous_id);
            }
        }
    }
    assert_true(forms >= 1);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(version_matches_header),
    cmocka_unit_test(every_builtin_config_loads),
    cmocka_unit_test(every_ladder_rung_is_a_distinct_builtin_config_that_loads),
    cmocka_unit_test(every_rungs_continuous_form_is_a_box_on_the_same_rocket_with_its_own_id),
};

RG_TEST_MAIN(tests)
