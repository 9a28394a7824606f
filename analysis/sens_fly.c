/* The study's flights (section II.G): a rocket per parameter set, one at a time or side by side. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rocketgym/error.h"
#include "sens_internal.h"

/* Flights per rg_simulate_batch call: their parameters stay small (about 1 kB each). */
#define FLIGHTS 64

void rg_sens_params(const rg_sens *s, const double v[RG_SENS_NPARAM], rg_params *q)
{
    int me = s->main_engine;
    *q = s->base;
    q->mass = v[RG_SENS_M];
    q->height = v[RG_SENS_H];
    q->position[me][0] = -0.5 * v[RG_SENS_H];
    for (int a = 0; a < 3; a++)
        q->force[me][a] = s->main_dir[a] * v[RG_SENS_FMLD];
    for (int e = 0; e < q->n_engines; e++) {
        if (!((s->lateral >> e) & 1u))
            continue;
        q->position[e][0] = 0.5 * v[RG_SENS_H];
        for (int a = 0; a < 3; a++)
            q->force[e][a] = s->lat_dir[e][a] * v[RG_SENS_FLAT];
    }
    q->always_on = s->lateral | (1u << me);
}

/* A flight whose state stopped being finite has no height (NaN), whatever it reached before. */
static double height_of(int rc, const rg_sim_result *r)
{
    return rc != RG_OK || r->failure == RG_FAILURE_NONFINITE ? NAN : r->max_altitude;
}

double rg_sens_max_height(const rg_sens *s, const double v[RG_SENS_NPARAM])
{
    rg_params q;
    rg_sim_result r;
    rg_sens_params(s, v, &q);
    int rc = rg_simulate(&q, &s->opts, NULL, NULL, NULL, &r);
    return height_of(rc, &r);
}

double rg_sens_objective(const rg_sens *s, const double *x)
{
    double v[RG_SENS_NPARAM];
    memcpy(v, s->nominal, sizeof v);
    for (int i = 0; i < s->k; i++)
        v[s->ids[i]] = x[i];
    return rg_sens_max_height(s, v);
}

int rg_sens_max_heights(const rg_sens *s, int64_t n, const double (*v)[RG_SENS_NPARAM], double *y)
{
    rg_params *q = malloc(FLIGHTS * sizeof *q);
    rg_sim_result *r = malloc(FLIGHTS * sizeof *r);
    int rc = q && r ? RG_OK : RG_ENOMEM;
    for (int64_t i0 = 0; !rc && i0 < n; i0 += FLIGHTS) {
        int64_t m = n - i0 < FLIGHTS ? n - i0 : FLIGHTS;
        for (int64_t i = 0; i < m; i++)
            rg_sens_params(s, v[i0 + i], &q[i]);
        int frc = rg_simulate_batch(q, m, &s->opts, r);
        if (frc == RG_ENOMEM)
            rc = frc;
        for (int64_t i = 0; !rc && i < m; i++)
            y[i0 + i] = height_of(frc, &r[i]);
    }
    free(q);
    free(r);
    return rc;
}

int rg_sens_objective_batch(void *user, int64_t n, const double *x, double *y)
{
    const rg_sens *s = user;
    double v[RG_SALTELLI_GROUP][RG_SENS_NPARAM];
    if (n > RG_SALTELLI_GROUP)
        return RG_EINVAL;
    for (int64_t i = 0; i < n; i++) {
        memcpy(v[i], s->nominal, sizeof v[i]);
        for (int j = 0; j < s->k; j++)
            v[i][s->ids[j]] = x[i * s->k + j];
    }
    return rg_sens_max_heights(s, n, (const double(*)[RG_SENS_NPARAM])v, y);
}
