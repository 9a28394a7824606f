/* A random agent on the default take-off task, through the public C API.
 * Build against an installed prefix P (docs/c-library.md):
 *   cc random_agent.c $(PKG_CONFIG_PATH=P/lib/pkgconfig pkg-config --cflags --libs rocketgym)
 * or with CMake from examples/c/CMakeLists.txt (find_package(rocketgym)). Prints the mean return
 * and the fraction of the bound (the vertical-flight altitude 1/2 (F/m - g) T^2) it reaches;
 * exits non-zero on any API error. Usage: random_agent [episodes] [seed]. */
#include <stdio.h>
#include <stdlib.h>

#include "rocketgym/rocketgym.h"

#define TRY(call)                                                        \
    do {                                                                 \
        int rc_ = (call);                                                \
        if (rc_ != RG_OK) {                                              \
            fprintf(stderr, "%s failed: %s\n", #call, rg_strerror(rc_)); \
            goto done;                                                   \
        }                                                                \
    } while (0)

int main(int argc, char **argv)
{
    int episodes = argc > 1 ? atoi(argv[1]) : 20;
    uint64_t seed = argc > 2 ? strtoull(argv[2], NULL, 10) : 1;
    int status = 1;
    char err[RG_ERRLEN];
    rg_model *model = NULL;
    rg_env *env = NULL;
    float *obs = NULL;
    if (episodes < 1) {
        fprintf(stderr, "usage: random_agent [episodes >= 1] [seed]\n");
        return 2;
    }
    if (rg_model_load("builtin:takeoff", &model, err, sizeof err) != RG_OK) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    if (rg_env_create(model, &env, err, sizeof err) != RG_OK) {
        fprintf(stderr, "%s\n", err);
        goto done;
    }
    obs = malloc(sizeof(float) * (size_t)rg_obs_size(model));
    if (!obs)
        goto done;
    rg_action_space space; // builtin:takeoff's is discrete: an action is an int32_t in [0, count)
    TRY(rg_model_action_space(model, &space));
    rg_rng rng; // the agent's own PRNG, separate from the environment's
    rg_rng_seed(&rng, seed ^ 0x5eedu);
    double sum_return = 0, sum_bound = 0;
    int successes = 0;
    TRY(rg_env_reset(env, seed, obs, NULL));
    for (int ep = 0; ep < episodes; ep++) {
        if (ep > 0)
            TRY(rg_env_reset_next(env, obs, NULL));
        uint8_t terminated = 0, truncated = 0;
        rg_info info;
        while (!terminated && !truncated) {
            int32_t action = (int32_t)rg_rng_below(&rng, (uint64_t)space.count); // a discrete space
            float reward;
            TRY(rg_env_step(env, &action, obs, &reward, &terminated, &truncated, &info));
        }
        printf("episode %2d: %-9s after %3d steps, return %8.2f m, bound %8.2f m\n", ep,
               truncated ? "truncated" : rg_failure_name(info.failure), info.steps, info.episode_return, info.bound);
        sum_return += info.episode_return;
        sum_bound += info.bound;
        successes += truncated;
    }
    printf("mean return %.2f m, mean return / mean bound %.3f, success rate %.2f\n", sum_return / episodes,
           sum_bound > 0 ? sum_return / sum_bound : 0.0, (double)successes / episodes);
    status = 0;
done:
    free(obs);
    rg_env_free(env);
    rg_model_free(model);
    return status;
}
