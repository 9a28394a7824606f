/* CPU seconds of the sensitivity study's parts on one thread: the flights of the Saltelli design
 * alone, and the whole study (rg_sens_run: the flights and the statistics), for builtin:sensitivity.
 * Built by bench/sensitivity.sh against a build's static libraries, this tree's or an older one's
 * (which has no rg_saltelli_evaluate_batch: the design then flies one rocket at a time, as it did).
 * Usage: sens_flights SAMPLES ROUNDS   prints one line per round: flights_s study_s (CPU seconds) */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "rocketgym/analysis.h"
#include "rocketgym/error.h"
#include "sens_internal.h"

static double cpu(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void draw(void *user, rg_rng *rng, double *x)
{
    const rg_sens *s = user;
    for (int i = 0; i < s->k; i++)
        x[i] = rg_param_sample(&s->dist[s->ids[i]], rng);
}

#ifndef RG_SALTELLI_GROUP
static double objective(void *user, const double *x) { return rg_sens_objective(user, x); }
#endif

int main(int argc, char **argv)
{
    char err[RG_ERRLEN];
    rg_model *m = NULL;
    rg_sens *s = NULL;
    int64_t n = argc > 1 ? atol(argv[1]) : 20000, rounds = argc > 2 ? atol(argv[2]) : 1;
    if (n < 1 || rg_model_load("builtin:sensitivity", &m, err, sizeof err) || rg_sens_create(m, &s, err, sizeof err)) {
        fprintf(stderr, "sens_flights: %s\n", n < 1 ? "SAMPLES must be positive" : err);
        return 2;
    }
    size_t flights = (size_t)n * (size_t)(s->k + 2);
    double *x = malloc(flights * (size_t)s->k * sizeof *x), *y = malloc(flights * sizeof *y);
    for (int64_t r = 0; r < rounds && x && y; r++) {
        double t0 = cpu();
#ifdef RG_SALTELLI_GROUP
        int rc = rg_saltelli_evaluate_batch(s->k, 0, n, 1, 1, draw, rg_sens_objective_batch, s, NULL, NULL, x, y);
#else
        int rc = rg_saltelli_evaluate(s->k, 0, n, 1, 1, draw, objective, s, x, y);
#endif
        double t1 = cpu();
        rg_sens_result res;
        rc = rc ? rc : rg_sens_run(s, n, 1, NULL, &res);
        double t2 = cpu();
        if (rc) {
            fprintf(stderr, "sens_flights: %s\n", rg_strerror(rc));
            return 1;
        }
        rg_sens_result_free(&res);
        printf("%.4f %.4f\n", t1 - t0, t2 - t1);
    }
    free(x);
    free(y);
    rg_sens_free(s);
    rg_model_free(m);
    return 0;
}
