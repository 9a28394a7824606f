/* Nanoseconds per environment step of the batch kernel on one thread, the integration apart from
 * the rest, in double and in single precision, for takeoff: rg_batch_substep (the integration
 * alone) and rg_batch_step (the whole step: the actions' wrenches, the integration, the scoring,
 * the observation and the episode starts, autoreset on, random actions drawn before timing),
 * each timed over REPS steps of N environments, the best of 9 alternated rounds. The integration
 * alone starts every environment's episode again (untimed) every EPISODE steps, so its angles stay
 * those of the first seconds of a flight, as in training (long free flights drift to large angles,
 * where the sines and cosines take the longer path).
 * Built by bench/precision_split.sh against a build's static library and internal headers.
 * Usage: precision_split N REPS SINGLE_CONFIG   prints one line of figures */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "batch.h"
#include "rocketgym/model.h"
#include "rocketgym/rng.h"

enum { ROUNDS = 9, T = 256, EPISODE = 50 };

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv)
{
    if (argc != 4) {
        fprintf(stderr, "usage: precision_split N REPS SINGLE_CONFIG\n");
        return 2;
    }
    const int n = atoi(argv[1]), reps = atoi(argv[2]);
    const char *cfg[2] = {"builtin:takeoff", argv[3]};
    if (n < 1 || reps < 1)
        return 2;
    double integ[2] = {1e30, 1e30}, full[2] = {1e30, 1e30};
    rg_batch b[2];
    float *obs[2];
    int32_t *acts = malloc((size_t)n * T * sizeof *acts);
    float *rew = malloc((size_t)n * sizeof *rew);
    uint8_t *te = malloc((size_t)n), *tr = malloc((size_t)n);
    rg_rng g;
    rg_rng_seed(&g, 1);
    for (int c = 0; c < 2; c++) {
        rg_model *m;
        char err[256];
        if (rg_model_load(cfg[c], &m, err, sizeof err)) {
            fprintf(stderr, "%s\n", err);
            return 2;
        }
        if (c == 1 && rg_model_precision(m) != RG_PRECISION_SINGLE) {
            fprintf(stderr, "%s is not in single precision\n", cfg[c]);
            return 2;
        }
        obs[c] = malloc((size_t)n * (size_t)rg_obs_size(m) * sizeof(float));
        if (!acts || !rew || !te || !tr || !obs[c] || rg_batch_init(&b[c], m, n))
            return 1;
        for (int i = 0; i < n; i++)
            rg_batch_reset(&b[c], i, (uint64_t)i, obs[c] + (size_t)i * (size_t)rg_obs_size(m));
        rg_action_space space; // discrete: uniformly random actions of [0, count)
        rg_model_action_space(m, &space);
        for (int k = 0; k < n * T; k++)
            acts[k] = (int32_t)rg_rng_below(&g, (uint64_t)space.count);
    }
    for (int round = 0; round < ROUNDS; round++)
        for (int c = 0; c < 2; c++) {
            double spent = 0;
            for (int k0 = 0; k0 < reps; k0 += EPISODE) {
                for (int i = 0; i < n; i++)
                    rg_batch_reset(&b[c], i, (uint64_t)(i + k0), obs[c] + (size_t)i * (size_t)b[c].obs_size);
                rg_batch_step(&b[c], 0, n, acts, obs[c], rew, te, tr, RG_BATCH_AUTORESET); // the first wrenches
                double t0 = now();
                for (int k = k0; k < reps && k < k0 + EPISODE; k++)
                    rg_batch_substep(&b[c], 0, n);
                spent += now() - t0;
            }
            double t = spent / ((double)reps * n) * 1e9;
            integ[c] = t < integ[c] ? t : integ[c];
            double t0 = now();
            for (int k = 0; k < reps; k++)
                rg_batch_step(&b[c], 0, n, acts + (size_t)(k % T) * (size_t)n, obs[c], rew, te, tr, RG_BATCH_AUTORESET);
            t = (now() - t0) / ((double)reps * n) * 1e9;
            full[c] = t < full[c] ? t : full[c];
        }
    printf("%d envs, ns per environment step (best of %d): integration double %.2f single %.2f, whole step double "
           "%.2f single %.2f, the rest double %.2f single %.2f\n",
           n, ROUNDS, integ[0], integ[1], full[0], full[1], full[0] - integ[0], full[1] - integ[1]);
    return 0;
}
