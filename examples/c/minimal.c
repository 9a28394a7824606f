/* One episode of the take-off task under random actions, in ten lines of C (docs/c-library.md). */
#include "rocketgym/rocketgym.h"
#include <stdio.h>
int main(void)
{
    rg_model *m;
    rg_env *e;
    rg_rng g;
    float obs[64], r;
    uint8_t te = 0, tr = 0;
    rg_info info;
    if (rg_model_load("builtin:takeoff", &m, NULL, 0) || rg_obs_size(m) > 64)
        return 1;
    if (rg_env_create(m, &e, NULL, 0) || rg_env_reset(e, 1, obs, NULL))
        return 1;
    rg_rng_seed(&g, 7);
    rg_action_space space; // builtin:takeoff's is discrete: an action is an int32_t in [0, count)
    rg_model_action_space(m, &space);
    while (!te && !tr) {
        int32_t action = (int32_t)rg_rng_below(&g, (uint64_t)space.count);
        if (rg_env_step(e, &action, obs, &r, &te, &tr, &info))
            return 1;
    }
    printf("%d steps, %s, return %.2f m\n", info.steps, tr ? "truncated" : rg_failure_name(info.failure),
           info.episode_return);
    rg_env_free(e);
    rg_model_free(m);
    return 0;
}
