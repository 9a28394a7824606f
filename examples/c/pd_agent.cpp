// The PD baseline flying one take-off, and the paper's linearization, from C++ through the public
// C API (the agents and analysis libraries on top of the environment). Prints the episode and the
// largest eigenvalue real part; exits non-zero on any API error. Usage: pd_agent [seed].
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "rocketgym/rocketgym.h"

int main(int argc, char **argv)
{
    const uint64_t seed = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 1;
    char err[RG_ERRLEN] = "";
    rg_model *model = nullptr;
    rg_env *env = nullptr;
    rg_policy *pd = nullptr;
    int status = 1;
    if (rg_model_load("builtin:takeoff", &model, err, sizeof err) != RG_OK ||
        rg_env_create(model, &env, err, sizeof err) != RG_OK ||
        rg_policy_baseline(model, "pd", &pd, err, sizeof err) != RG_OK) {
        std::fprintf(stderr, "pd_agent: %s\n", err);
    } else {
        std::vector<float> obs(static_cast<size_t>(rg_obs_size(model)));
        rg_info info{};
        uint8_t terminated = 0, truncated = 0;
        int rc = rg_env_reset(env, seed, obs.data(), &info);
        while (rc == RG_OK && !terminated && !truncated) {
            int32_t action = 0; // the pd baseline acts in a discrete space
            rc = rg_policy_act(pd, obs.data(), seed, info.steps, &action);
            if (rc == RG_OK)
                rc = rg_env_step(env, &action, obs.data(), nullptr, &terminated, &truncated, &info);
        }
        rg_params nominal;
        rg_linear lin;
        const int main_engine = rg_model_engine_index(model, "M1D"); // situation 2: the main engine alone
        if (rc == RG_OK && main_engine < 0) {
            rc = RG_EINVAL;
            std::snprintf(err, sizeof err, "no engine named M1D");
        }
        if (rc == RG_OK) {
            const uint32_t mask = 1u << main_engine;
            rg_model_nominal(model, &nominal, NULL);
            rc = rg_linearize(&nominal, mask, RG_JAC_ANALYTIC, &lin);
        }
        if (rc != RG_OK) {
            std::fprintf(stderr, "pd_agent: %s %s\n", rg_strerror(rc), err);
        } else {
            std::printf("rocketgym %s: pd episode of %d steps, %s, return %.2f m of a bound %.2f m\n",
                        rg_version(), info.steps, truncated ? "truncated" : rg_failure_name(info.failure),
                        info.episode_return, info.bound);
            std::printf("situation 2 linearized: largest real part %.3g 1/s (%s)\n", lin.max_real,
                        lin.stable ? "stable" : "unstable");
            status = 0;
        }
    }
    rg_policy_free(pd);
    rg_env_free(env);
    rg_model_free(model);
    return status;
}
