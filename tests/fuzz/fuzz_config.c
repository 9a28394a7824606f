/* Fuzzes the config parser (rg_model_parse): JSON syntax, UTF-8, duplicate keys, every section,
 * and the distributions (uniform, triangular, normal, choice). A config that loads is also used:
 * nominal and sampled parameters, the spaces, and a few steps of an environment. */
#include <math.h>

#include "fuzz_common.h"
#include "rocketgym/rocketgym.h"

static void use_model(const rg_model *m, size_t size)
{
    rg_params p;
    rg_rng rng;
    char err[RG_ERRLEN];
    rg_task task;
    rg_model_nominal(m, &p, &task);
    rg_rng_seed(&rng, (uint64_t)size);
    for (int k = 0; k < 4; k++)
        rg_model_sample(m, &rng, &p, &task);
    for (int i = 0; i < rg_model_engine_count(m); i++)
        if (!rg_model_engine_name(m, i) || rg_model_engine_index(m, rg_model_engine_name(m, i)) != i)
            abort();
    rg_action_space space;
    if (rg_model_action_space(m, &space) != 0 || space.kind != RG_ACTION_DISCRETE)
        abort();
    int n = rg_obs_size(m), actions = space.count;
    if (n < 1 || n > 64 || actions < 1)
        abort();
    for (int i = 0; i < n; i++) {
        double lo, hi;
        rg_obs_bounds(m, i, &lo, &hi);
    }
    rg_env *env;
    if (rg_env_create(m, &env, err, sizeof err) != 0)
        return;
    float obs[64];
    rg_info info;
    if (rg_env_reset(env, 1, obs, &info) == 0) {
        for (int k = 0; k < 8; k++) {
            float r;
            uint8_t te = 0, tr = 0;
            int32_t a = k % actions;
            if (rg_env_step(env, &a, obs, &r, &te, &tr, &info) != 0)
                break;
            // Observations and rewards stay finite whatever the state does.
            for (int i = 0; i < n; i++)
                if (!isfinite(obs[i]))
                    abort();
            if (!isfinite(r))
                abort();
            if (te || tr)
                break;
        }
    }
    rg_env_free(env);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = rg_fuzz_copy(data, size);
    char err[RG_ERRLEN];
    rg_model *m = NULL;
    err[0] = '\0';
    if (rg_model_parse(text, size, "fuzz.json", &m, err, sizeof err) == 0) {
        if (!m)
            abort();
        use_model(m, size);
        rg_model_free(m);
    } else {
        if (m)
            abort();
        rg_fuzz_check_error(err, "fuzz.json");
    }
    free(text);
    return 0;
}
