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
    const cJSON *sec = cJSON_GetObjectItemCaseSensitive(root, "sensors");
    if (!sec)
        return RG_OK;
    if ((rc = rg_jobject(ctx, sec, "sensors")) || (rc = rg_jkeys(ctx, sec, "sensors", keys)))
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
    s->on = 1;
    return RG_OK;
}

/* o's sensed elements with their noise drawn and the bias added (up_y, up_z kept in [-1, 1]).
 * The normals come in Box-Muller pairs, r (cos t, sin t) with rg_sincos (a log and a sine per two
 * draws, the sine without libm): the noisy elements take them in element order. */
static void measure(const rg_sensors *s, rg_lane *L, float *o)
{
    double pair[2] = {0.0, 0.0};
    int left = 0;
    for (int j = 0; j < 18; j++) {
        if (!RG_SENSED(j))
            continue;
        double v = (double)o[j];
        if (s->sigma[j] > 0) {
            if (!left) {
                double u1 = 1.0 - rg_rng_uniform(&L->rng), u2 = rg_rng_uniform(&L->rng); // u1 in (0, 1]
                double r = sqrt(-2.0 * log(u1)), sn, cs;
                rg_sincos(6.283185307179586 * u2, &sn, &cs);
                pair[0] = r * cs;
                pair[1] = r * sn;
                left = 2;
            }
            v += s->sigma[j] * pair[2 - left--];
        }
        if (j >= 15)
            v += L->gyro_bias[j - 15];
        if (j == 13 || j == 14)
            v = v < -1.0 ? -1.0 : v > 1.0 ? 1.0 : v;
        o[j] = (float)v;
    }
}

void rg_sensors_start(const rg_sensors *s, rg_lane *L, float *o, int n)
{
    for (int k = 0; k < 3; k++)
        L->gyro_bias[k] = s->gyro_bias > 0 ? s->gyro_bias * rg_rng_normal(&L->rng) : 0.0;
    measure(s, L, o);
    for (int h = 0; h <= RG_MAX_LATENCY; h++)
        memcpy(L->sensed[h], o, (size_t)n * sizeof *o);
    L->sensed_head = 0;
}

void rg_sensors_step(const rg_sensors *s, rg_lane *L, float *o, int n)
{
    const int slots = RG_MAX_LATENCY + 1;
    measure(s, L, o);
    L->sensed_head = (L->sensed_head + 1) % slots;
    memcpy(L->sensed[L->sensed_head], o, (size_t)n * sizeof *o);
    const float *old = L->sensed[(L->sensed_head + slots - s->latency) % slots];
    for (int j = 0; j < 18; j++)
        o[j] = RG_SENSED(j) ? old[j] : o[j];
}
