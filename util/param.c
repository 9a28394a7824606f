#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "param.h"
#include "rocketgym/error.h"

/* How many standard deviations a normal draw can reach: rg_rng_normal's Box-Muller gives at most
 * sqrt(-2 ln 2^-53) = 8.57. */
#define RG_NORMAL_REACH 9.0

int rg_param_parse_value(const rg_jctx *ctx, const cJSON *v, const char *path, int positive, rg_param *p)
{
    static const char *const keys[] = {"uniform", "triangular", "normal", "choice", "note", NULL};
    char sub[256];
    double x[3];
    int rc;
    memset(p, 0, sizeof *p);
    if (cJSON_IsNumber(v)) {
        if (!isfinite(v->valuedouble))
            return rg_jfail(ctx, RG_ECONFIG, path, "number out of range (not finite)");
        if (positive && !(v->valuedouble > 0))
            return rg_jfail(ctx, RG_ECONFIG, path, "must be positive, got %g", v->valuedouble);
        p->kind = RG_PFIXED;
        p->a = v->valuedouble;
        return RG_OK;
    }
    if (!cJSON_IsObject(v))
        return rg_jfail(
            ctx, RG_ECONFIG, path,
            "expected a number or a distribution {\"uniform\"|\"triangular\"|\"normal\"|\"choice\": [...]}");
    if ((rc = rg_jkeys(ctx, v, path, keys)))
        return rc;
    const cJSON *note = cJSON_GetObjectItemCaseSensitive(v, "note");
    if (note && !cJSON_IsString(note))
        return rg_jfail(ctx, RG_ECONFIG, rg_jpath(sub, sizeof sub, path, "note"), "expected a string");
    int kinds = 0;
    for (int k = 0; k < 4; k++)
        kinds += cJSON_GetObjectItemCaseSensitive(v, keys[k]) != NULL;
    if (kinds != 1)
        return rg_jfail(ctx, RG_ECONFIG, path,
                        "a distribution needs exactly one of \"uniform\", \"triangular\", \"normal\", \"choice\"");
    const cJSON *d;
    if ((d = cJSON_GetObjectItemCaseSensitive(v, "uniform"))) {
        rg_jpath(sub, sizeof sub, path, "uniform");
        if ((rc = rg_jnumbers(ctx, d, sub, 2, x)))
            return rc;
        if (x[0] > x[1])
            return rg_jfail(ctx, RG_ECONFIG, sub, "lo > hi (%g > %g)", x[0], x[1]);
        if (positive && !(x[0] > 0))
            return rg_jfail(ctx, RG_ECONFIG, sub, "must be positive over its range, lo is %g", x[0]);
        p->kind = RG_PUNIFORM;
        p->a = x[0];
        p->b = x[1];
    } else if ((d = cJSON_GetObjectItemCaseSensitive(v, "triangular"))) {
        rg_jpath(sub, sizeof sub, path, "triangular");
        if ((rc = rg_jnumbers(ctx, d, sub, 3, x)))
            return rc;
        if (x[0] > x[2])
            return rg_jfail(ctx, RG_ECONFIG, sub, "lo > hi (%g > %g)", x[0], x[2]);
        if (x[0] > x[1])
            return rg_jfail(ctx, RG_ECONFIG, sub, "lo > mode (%g > %g)", x[0], x[1]);
        if (x[1] > x[2])
            return rg_jfail(ctx, RG_ECONFIG, sub, "mode > hi (%g > %g)", x[1], x[2]);
        if (positive && !(x[0] > 0))
            return rg_jfail(ctx, RG_ECONFIG, sub, "must be positive over its range, lo is %g", x[0]);
        p->kind = RG_PTRIANGULAR;
        p->a = x[0];
        p->b = x[1];
        p->c = x[2];
    } else if ((d = cJSON_GetObjectItemCaseSensitive(v, "normal"))) {
        rg_jpath(sub, sizeof sub, path, "normal");
        if ((rc = rg_jnumbers(ctx, d, sub, 2, x)))
            return rc;
        if (x[1] < 0)
            return rg_jfail(ctx, RG_ECONFIG, sub, "std must not be negative, got %g", x[1]);
        if (!isfinite(fabs(x[0]) + RG_NORMAL_REACH * x[1]))
            return rg_jfail(ctx, RG_ECONFIG, sub,
                            "mean %g and std %g can draw values beyond the largest double (|mean| + %g std "
                            "must be finite)",
                            x[0], x[1], RG_NORMAL_REACH);
        if (positive && x[1] > 0)
            return rg_jfail(ctx, RG_ECONFIG, sub,
                            "must be positive, which a normal distribution cannot ensure; use triangular or uniform");
        if (positive && !(x[0] > 0))
            return rg_jfail(ctx, RG_ECONFIG, sub, "must be positive, mean is %g", x[0]);
        p->kind = RG_PNORMAL;
        p->a = x[0];
        p->b = x[1];
    } else {
        d = cJSON_GetObjectItemCaseSensitive(v, "choice");
        rg_jpath(sub, sizeof sub, path, "choice");
        if (!cJSON_IsArray(d))
            return rg_jfail(ctx, RG_ECONFIG, sub, "expected an array of numbers");
        int n = cJSON_GetArraySize(d);
        if (n == 0)
            return rg_jfail(ctx, RG_ECONFIG, sub, "empty choice");
        if (n > RG_MAX_CHOICES)
            return rg_jfail(ctx, RG_ELIMIT, sub, "%d choices, over the limit of %d", n, RG_MAX_CHOICES);
        double *vals = malloc((size_t)n * sizeof *vals);
        if (!vals)
            return rg_jfail(ctx, RG_ENOMEM, sub, "out of memory");
        if ((rc = rg_jnumbers(ctx, d, sub, n, vals))) {
            free(vals);
            return rc;
        }
        for (int i = 0; positive && i < n; i++)
            if (!(vals[i] > 0)) {
                char el[256]; // not sub: snprintf from a buffer into itself is undefined
                free(vals);
                return rg_jfail(ctx, RG_ECONFIG, rg_jpath_index(el, sizeof el, sub, i), "must be positive");
            }
        p->kind = RG_PCHOICE;
        p->n = n;
        p->choices = vals;
    }
    return RG_OK;
}

int rg_param_parse(const rg_jctx *ctx, const cJSON *obj, const char *key, const char *path, int required, double def,
                   int positive, rg_param *p)
{
    char sub[256];
    int rc;
    const cJSON *v = rg_jmember(ctx, obj, key, path, required, sub, sizeof sub, &rc);
    if (v)
        return rg_param_parse_value(ctx, v, sub, positive, p);
    if (!rc) {
        memset(p, 0, sizeof *p);
        p->kind = RG_PFIXED;
        p->a = def;
    }
    return rc;
}

/* Distribution arithmetic never overflows a finite range: the usual expressions are computed
 * first (so every result they give finitely stays bit-identical), and only when one overflows
 * is the value recomputed on the halved range, then doubled and clamped into [lo, hi]. Halving
 * is exact for every double not subnormal, and each half-range fits a double. */
static double clamp(double x, double lo, double hi) { return fmin(fmax(x, lo), hi); }

double rg_param_nominal(const rg_param *p)
{
    switch (p->kind) {
    case RG_PUNIFORM: {
        double mid = 0.5 * (p->a + p->b);
        return isfinite(mid) ? mid : 0.5 * p->a + 0.5 * p->b;
    }
    case RG_PTRIANGULAR: return p->b;
    case RG_PCHOICE: return p->choices[0];
    default: return p->a; // fixed, normal mean
    }
}

/* Inverse CDF of triangular(lo, mode, hi) at u, computed as products of square roots so that
 * no intermediate overflows once the range is halved. */
static double triangular_halved(double lo, double mode, double hi, double u)
{
    double l = 0.5 * lo, m = 0.5 * mode, h = 0.5 * hi, w = h - l;
    double x = u * w < m - l ? l + sqrt(u * w) * sqrt(m - l) : h - sqrt((1.0 - u) * w) * sqrt(h - m);
    return clamp(2.0 * x, lo, hi);
}

double rg_param_sample(const rg_param *p, rg_rng *rng)
{
    switch (p->kind) {
    case RG_PUNIFORM: {
        double u = rg_rng_uniform(rng), x = p->a + (p->b - p->a) * u;
        if (isfinite(x))
            return x;
        return clamp(2.0 * (0.5 * p->a + (0.5 * p->b - 0.5 * p->a) * u), p->a, p->b);
    }
    case RG_PTRIANGULAR: {
        double lo = p->a, mode = p->b, hi = p->c, u = rg_rng_uniform(rng);
        double w = hi - lo, x;
        if (!(w > 0))
            return lo;
        if (u * w < mode - lo)
            x = lo + sqrt(u * w * (mode - lo));
        else
            x = hi - sqrt((1.0 - u) * w * (hi - mode));
        return isfinite(x) ? x : triangular_halved(lo, mode, hi, u);
    }
    // Finite by the parser's check: |mean| + RG_NORMAL_REACH std is finite, and |z| < 8.6.
    case RG_PNORMAL: return p->a + p->b * rg_rng_normal(rng);
    case RG_PCHOICE: return p->choices[rg_rng_below(rng, (uint64_t)p->n)];
    default: return p->a;
    }
}

void rg_param_free(rg_param *p)
{
    free(p->choices);
    p->choices = NULL;
}
