/* The sensors section: its parsing and validation, and each episode's and step's observation. */
#include <math.h>
#include <string.h>

#include "model_internal.h"
#include "rhs.h"
#include "rocketgym/env.h"
#include "rocketgym/error.h"
#include "sensors.h"

const rg_sensors *rg_model_sensors(const rg_model *m) { return m->sens.on ? &m->sens : NULL; }

int rg_sensors_parse(const rg_jctx *ctx, const cJSON *root, const rg_model *m, rg_sensors *s)
{
    static const char *const keys[] = {"latency", "gyro_bias", "noise", "note", NULL};
    char at[256];
    int rc;
    long latency;
    memset(s, 0, sizeof *s);
    const cJSON *sec = rg_jsection(ctx, root, "sensors", keys, &rc);
    if (!sec)
        return rc;
    if ((rc = rg_jint(ctx, sec, "latency", "sensors", 0, 0, 0, RG_MAX_LATENCY, &latency)))
        return rc;
    s->latency = (int)latency;
    if ((rc = rg_jnumber(ctx, sec, "gyro_bias", "sensors", 0, 0, &s->gyro_bias)))
        return rc;
    if (!(s->gyro_bias >= 0))
        return rg_jfail(ctx, RG_ECONFIG, "sensors.gyro_bias", "must be a standard deviation >= 0 in rad/s, got %g",
                        s->gyro_bias);
    const cJSON *noise = cJSON_GetObjectItemCaseSensitive(sec, "noise");
    if (noise) {
        if ((rc = rg_jobject(ctx, noise, "sensors.noise")))
            return rc;
        for (const cJSON *c = noise->child; c; c = c->next) {
            rg_jpath(at, sizeof at, "sensors.noise", c->string);
            int j = 0;
            while (j < 18 && !(RG_SENSED(j) && strcmp(rg_obs_name(m, j), c->string) == 0))
                j++;
            if (j == 18)
                return rg_jfail(ctx, RG_ECONFIG, at,
                                "not a sensed observation element (x .. dphi, up_y, up_z, p, q, r)");
            if (!cJSON_IsNumber(c))
                return rg_jfail(ctx, RG_ECONFIG, at, "expected a number");
            if (!(c->valuedouble >= 0))
                return rg_jfail(ctx, RG_ECONFIG, at, "must be a standard deviation >= 0, got %g", c->valuedouble);
            s->sigma[j] = c->valuedouble;
        }
    }
    int n = 0; // the noisy elements, two to a pair
    for (int q = 0; q < RG_SENSED_N; q++)
        if (s->sigma[rg_sensed_element(q)] > 0) {
            s->pair[n / 2][n % 2] = q;
            s->pair_sigma[n / 2][n % 2] = s->sigma[rg_sensed_element(q)];
            n++;
        }
    if (n % 2) {
        s->pair[n / 2][1] = RG_SENSED_N;
        s->pair_sigma[n / 2][1] = 0.0;
    }
    s->n_pairs = (n + 1) / 2;
    s->on = 1;
    return RG_OK;
}

void rg_sensors_start(const rg_sensors *s, rg_batch *b, int i, float *o)
{
    rg_lane *L = &b->lanes[i];
    const size_t blk = (size_t)i / RG_LANES;
    const int l = (int)((size_t)i % RG_LANES);
    double *bias = b->bias + blk * 3 * RG_LANES, *ring = b->ring + blk * RG_SENSED_N * RG_MAX_LATENCY * RG_LANES;
    for (int k = 0; k < 3; k++)
        bias[k * RG_LANES + l] = s->gyro_bias > 0 ? s->gyro_bias * rg_rng_normal(&L->rng) : 0.0;
    rg_rng noise;
    rg_rng_seed(&noise, rg_rng_next(&L->rng));
    // What sense_block does for one lane, in the same operations; the whole ring the first report.
    double nz[RG_SENSED_N + 1], x[RG_SENSED_N];
    for (int q = 0; q <= RG_SENSED_N; q++)
        nz[q] = -0.0;
    for (int p = 0; p < s->n_pairs; p++) {
        double n0, n1;
        rg_noise_pair(noise.s, &n0, &n1);
        nz[s->pair[p][0]] = s->pair_sigma[p][0] * n0;
        nz[s->pair[p][1]] = s->pair_sigma[p][1] * n1;
    }
    for (int w = 0; w < 4; w++)
        memcpy(&RG_AT(b->noise, 4, w, i), &noise.s[w], sizeof noise.s[w]);
    for (int q = 0; q < RG_SENSED_N; q++)
        x[q] = (double)o[rg_sensed_element(q)] + nz[q];
    rg_sense_lane(x, bias, ring, l, 0);
    for (int q = 0; q < RG_SENSED_N; q++) {
        o[rg_sensed_element(q)] = (float)x[q];
        for (int m = 0; m < s->latency; m++)
            ring[(m * RG_SENSED_N + q) * RG_LANES + l] = (double)(float)x[q];
    }
}
