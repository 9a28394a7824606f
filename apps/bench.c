/* bench: steps per second of one environment and of the vector API. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "video.h"
#include "rocketgym/rocketgym.h"

static const char *const TOOL = "bench";

static void usage(FILE *f)
{
    fprintf(f,
            "Usage: bench [--config FILE] [--envs N] [--threads T] [--steps S] [--seed S] [--json]\n"
            "       bench --render N [--frames F] [--config FILE] [--seed S] [--json]\n"
            "Measure environment steps per second: one environment through rg_env_step, then N\n"
            "environments through rg_vec_step on T threads (autoreset on), under uniformly random\n"
            "actions drawn before timing.\n\n"
            "  --config FILE   config JSON or builtin:NAME (default builtin:takeoff)\n"
            "  --envs N        environments in the vector (default 1024)\n"
            "  --threads T     worker threads of the vector, the caller included (default 1)\n"
            "  --steps S       environment steps to time, in total over the vector (default 20000000)\n"
            "  --seed S        reset seed (default 1)\n"
            "  --json          print {\"steps_per_second\", \"envs\", \"threads\", \"single_steps_per_second\", \"steps\"}\n"
            "                  (with --render: {\"frames_per_second\", \"size\", \"frames\"})\n"
            "  --render N      instead, time the renderer: N x N frames of stepped states, one thread\n"
            "  --frames F      frames to render with --render (default 2000)\n"
            "  --help, --version\n"
            "Exit status: 0 success, 1 internal failure, 2 bad input or usage.\n");
}

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
    static const struct option opts[] = {{"config", required_argument, 0, 'c'}, {"envs", required_argument, 0, 'n'},
                                         {"threads", required_argument, 0, 't'}, {"steps", required_argument, 0, 's'},
                                         {"seed", required_argument, 0, 'S'},    {"json", no_argument, 0, 'j'},
                                         {"help", no_argument, 0, 'h'},          {"version", no_argument, 0, 'V'},
                                         {"render", required_argument, 0, 'r'},  {"frames", required_argument, 0, 'f'},
                                         {0, 0, 0, 0}};
    const char *config = NULL;
    long envs = 1024, threads = 1, steps = 20000000, render = 0, frames = 2000;
    uint64_t seed = 1;
    int json = 0, c;
    opterr = 0;
    while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
        switch (c) {
        case 'c': config = optarg; break;
        case 'n':
            if (cli_long(TOOL, "--envs", optarg, 1, RG_MAX_VEC_ENVS, &envs))
                return cli_usage_error(TOOL);
            break;
        case 't':
            if (cli_long(TOOL, "--threads", optarg, 1, RG_MAX_THREADS, &threads))
                return cli_usage_error(TOOL);
            break;
        case 's':
            if (cli_long(TOOL, "--steps", optarg, 1, 100000000000L, &steps))
                return cli_usage_error(TOOL);
            break;
        case 'S':
            if (cli_u64(TOOL, "--seed", optarg, &seed))
                return cli_usage_error(TOOL);
            break;
        case 'j': json = 1; break;
        case 'r':
            if (cli_long(TOOL, "--render", optarg, RG_RENDER_MIN_SIZE, RG_RENDER_MAX_SIZE, &render))
                return cli_usage_error(TOOL);
            break;
        case 'f':
            if (cli_long(TOOL, "--frames", optarg, 1, 100000000L, &frames))
                return cli_usage_error(TOOL);
            break;
        case 'h': usage(stdout); return RG_EXIT_OK;
        case 'V': printf("bench (rocketgym) %s\n", rg_version()); return RG_EXIT_OK;
        default: return cli_bad_option(TOOL, argv);
        }
    }
    if (cli_no_operands(TOOL, argc, argv))
        return RG_EXIT_USAGE;
    rg_model *m = cli_model(TOOL, config, "takeoff");
    if (!m)
        return RG_EXIT_USAGE;
    if (render) {
        double fps = 0;
        int rc = video_bench(TOOL, m, (int)render, frames, seed, &fps);
        if (rc == RG_EXIT_OK && json)
            printf("{\"frames_per_second\": %.0f, \"size\": %ld, \"frames\": %ld}\n", fps, render, frames);
        else if (rc == RG_EXIT_OK)
            printf("renderer, %ldx%ld: %.4g frames/s\n", render, render, fps);
        rg_model_free(m);
        return rc;
    }
    int status = RG_EXIT_FAIL, n = (int)envs, no = rg_obs_size(m);
    char err[RG_ERRLEN];
    rg_env *env = NULL;
    rg_vec *v = NULL;
    enum { NA = 4096 };
    int32_t *table = malloc(NA * sizeof *table);
    float *obs = malloc((size_t)n * (size_t)no * sizeof *obs);
    float *rew = malloc((size_t)n * sizeof *rew);
    uint8_t *te = malloc((size_t)n), *tr = malloc((size_t)n);
    int32_t *act = malloc((size_t)n * sizeof *act);
    if (!table || !obs || !rew || !te || !tr || !act) {
        cli_error(TOOL, "out of memory");
        goto done;
    }
    rg_rng rng;
    rg_rng_seed(&rng, seed ^ 0xbe5c);
    for (int k = 0; k < NA; k++)
        table[k] = (int32_t)rg_rng_below(&rng, (uint64_t)rg_action_count(m));
    // One environment.
    if (rg_env_create(m, &env, err, sizeof err)) {
        cli_error(TOOL, "%s", err);
        goto done;
    }
    long single_steps = steps / 4 > 0 ? steps / 4 : 1;
    rg_env_reset(env, seed, obs, NULL);
    double t0 = now();
    for (long k = 0; k < single_steps; k++) {
        uint8_t a, b;
        rg_env_step(env, table[k & (NA - 1)], obs, rew, &a, &b, NULL);
        if (a || b)
            rg_env_reset_next(env, obs, NULL);
    }
    double single = (double)single_steps / fmax(now() - t0, 1e-9); // a clock tick, never 0
    // The vector API.
    if (rg_vec_create(m, n, (int)threads, &v, err, sizeof err)) {
        cli_error(TOOL, "%s", err);
        goto done;
    }
    rg_vec_reset(v, seed, obs);
    long iters = steps / n > 0 ? steps / n : 1;
    for (int i = 0; i < n; i++)
        act[i] = table[i & (NA - 1)];
    t0 = now();
    for (long k = 0; k < iters; k++) {
        act[k % n] = table[k & (NA - 1)];
        rg_vec_step(v, act, obs, rew, te, tr);
    }
    double vec = (double)iters * (double)n / fmax(now() - t0, 1e-9);
    if (json)
        // Rates are finite (a count over a time of at least 1 ns), so %.0f is a JSON integer.
        printf("{\"steps_per_second\": %.0f, \"envs\": %d, \"threads\": %d, \"single_steps_per_second\": %.0f, "
               "\"steps\": %ld}\n",
               vec, n, rg_vec_threads(v), single, iters * n);
    else
        printf("single environment: %.3g steps/s\nvector, %d envs, %d threads: %.3g steps/s (%.3g per thread)\n",
               single, n, rg_vec_threads(v), vec, vec / rg_vec_threads(v));
    status = RG_EXIT_OK;
done:
    rg_vec_free(v);
    rg_env_free(env);
    free(table);
    free(obs);
    free(rew);
    free(te);
    free(tr);
    free(act);
    rg_model_free(m);
    return status;
}
