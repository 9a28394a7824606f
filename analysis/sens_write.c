/* The sensitivity study's output files: samples.csv, summary.json, histograms.csv. */
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "bufout.h"
#include "rocketgym/error.h"
#include "sens_internal.h"

static const char *block_name(const rg_sens *s, int blk, char *buf, size_t len)
{
    if (blk < 2)
        return blk ? "B" : "A";
    snprintf(buf, len, "AB_%s", rg_sens_param_name(s->ids[blk - 2]));
    return buf;
}

static int write_samples(const rg_sens *s, const rg_sens_result *r, const char *path, char *err, size_t errlen)
{
    rg_bufout *b;
    int rc = rg_bopen(path, &b, err, errlen);
    if (rc)
        return rc;
    int k = r->k;
    rg_bprintf(b, "sample,matrix");
    for (int i = 0; i < k; i++)
        rg_bprintf(b, ",%s", rg_sens_param_name(s->ids[i]));
    rg_bprintf(b, ",max_height\n");
    for (int64_t j = 0; j < r->n && !b->rc; j++) {
        for (int blk = 0; blk < k + 2; blk++) {
            char name[32];
            size_t f = (size_t)j * (size_t)(k + 2) + (size_t)blk;
            rg_bprintf(b, "%" PRId64 ",%s", j, block_name(s, blk, name, sizeof name));
            for (int i = 0; i < k; i++)
                rg_bprintf(b, ",%.10g", r->x[f * (size_t)k + (size_t)i]);
            rg_bprintf(b, ",%.10g\n", isnan(r->y[f]) ? fabs(r->y[f]) : r->y[f]); // "nan", never "-nan"
        }
    }
    return rg_bcommit(b, err, errlen);
}

static cJSON *distribution(const rg_param *p)
{
    cJSON *o = cJSON_CreateObject();
    double v[3] = {p->a, p->b, p->c};
    switch (p->kind) {
    case RG_PUNIFORM: cJSON_AddItemToObject(o, "uniform", cJSON_CreateDoubleArray(v, 2)); break;
    case RG_PTRIANGULAR: cJSON_AddItemToObject(o, "triangular", cJSON_CreateDoubleArray(v, 3)); break;
    case RG_PNORMAL: cJSON_AddItemToObject(o, "normal", cJSON_CreateDoubleArray(v, 2)); break;
    case RG_PCHOICE: cJSON_AddItemToObject(o, "choice", cJSON_CreateDoubleArray(p->choices, p->n)); break;
    default: cJSON_AddNumberToObject(o, "fixed", p->a); break;
    }
    return o;
}

static cJSON *pair(double a, double b)
{
    double v[2] = {a, b};
    return cJSON_CreateDoubleArray(v, 2);
}

static char *summary_text(const rg_sens *s, const rg_sens_result *r)
{
    char buf[64], name[32];
    int k = r->k;
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "config", rg_model_label(s->model));
    snprintf(buf, sizeof buf, "%llu", (unsigned long long)r->seed);
    cJSON_AddItemToObject(root, "seed", cJSON_CreateRaw(buf));
    cJSON_AddNumberToObject(root, "samples", (double)r->n);
    cJSON_AddNumberToObject(root, "flights", (double)r->n * (k + 2));
    cJSON_AddStringToObject(root, "objective",
                            "max_height: the largest altitude X (m) over the flight, main and lateral engines firing");
    cJSON_AddNumberToObject(root, "duration", s->opts.duration);
    cJSON_AddStringToObject(root, "estimators",
                            "S1: Saltelli et al. (2010); ST: Jansen (1999); V over the A and B blocks; "
                            "95% bootstrap percentile intervals; mean, std, spearman over the 2n draws of A and B");
    cJSON_AddNumberToObject(root, "bootstrap", s->bootstrap);
    cJSON_AddNumberToObject(root, "confidence", 0.95);

    cJSON *best = cJSON_AddObjectToObject(root, "best");
    int64_t j = r->best / (k + 2);
    int blk = (int)(r->best % (k + 2));
    cJSON_AddNumberToObject(best, "sample", (double)j);
    cJSON_AddStringToObject(best, "matrix", block_name(s, blk, name, sizeof name));
    double v[RG_SENS_NPARAM];
    rg_sens_nominal(s, v);
    for (int i = 0; i < k; i++)
        v[s->ids[i]] = r->x[(size_t)r->best * (size_t)k + (size_t)i];
    for (int id = 0; id < RG_SENS_NPARAM; id++)
        cJSON_AddNumberToObject(best, rg_sens_param_name(id), v[id]);
    cJSON_AddNumberToObject(best, "max_height", r->y[r->best]);

    cJSON *obj = cJSON_AddObjectToObject(root, "max_height");
    cJSON_AddNumberToObject(obj, "mean", r->y_mean);
    cJSON_AddNumberToObject(obj, "std", r->y_std);
    cJSON_AddNumberToObject(obj, "min", r->y_min);
    cJSON_AddNumberToObject(obj, "max", r->y_max);

    cJSON *params = cJSON_AddObjectToObject(root, "parameters");
    for (int i = 0; i < k; i++) {
        cJSON *p = cJSON_AddObjectToObject(params, rg_sens_param_name(s->ids[i]));
        const rg_sobol_index *x = &r->index[i];
        cJSON_AddItemToObject(p, "distribution", distribution(&s->dist[s->ids[i]]));
        cJSON_AddNumberToObject(p, "mean", r->mean[i]);
        cJSON_AddNumberToObject(p, "std", r->std[i]);
        cJSON_AddNumberToObject(p, "spearman", r->spearman[i]);
        cJSON_AddNumberToObject(p, "S1", x->S1);
        cJSON_AddItemToObject(p, "S1_ci", pair(x->S1_lo, x->S1_hi));
        cJSON_AddNumberToObject(p, "ST", x->ST);
        cJSON_AddItemToObject(p, "ST_ci", pair(x->ST_lo, x->ST_hi));
    }
    char *text = cJSON_Print(root);
    cJSON_Delete(root);
    return text;
}

/* The support of a distribution, or 0 when it is unbounded (normal). */
static int support(const rg_param *p, double *lo, double *hi)
{
    switch (p->kind) {
    case RG_PUNIFORM: *lo = p->a, *hi = p->b; return 1;
    case RG_PTRIANGULAR: *lo = p->a, *hi = p->c; return 1;
    case RG_PCHOICE:
        *lo = *hi = p->choices[0];
        for (int i = 1; i < p->n; i++) {
            *lo = fmin(*lo, p->choices[i]);
            *hi = fmax(*hi, p->choices[i]);
        }
        return 1;
    case RG_PFIXED: *lo = *hi = p->a; return 1;
    default: return 0;
    }
}

/* One variable's histogram over the A and B draws: column col of x (stride k), or y when x is NULL. */
static void histogram(rg_bufout *b, const rg_sens_result *r, const char *name, const double *x, int col,
                      const rg_param *dist, int bins, int64_t *count)
{
    int k = r->k;
    size_t w = (size_t)k + 2;
    double lo = INFINITY, hi = -INFINITY;
    if (!dist || !support(dist, &lo, &hi)) {
        for (int64_t j = 0; j < r->n; j++)
            for (size_t blk = 0; blk < 2; blk++) {
                size_t f = (size_t)j * w + blk;
                double v = x ? x[f * (size_t)k + (size_t)col] : r->y[f];
                if (!isnan(v)) {
                    lo = fmin(lo, v);
                    hi = fmax(hi, v);
                }
            }
    }
    if (!(lo <= hi))
        lo = hi = 0;
    memset(count, 0, (size_t)bins * sizeof *count);
    for (int64_t j = 0; j < r->n; j++)
        for (size_t blk = 0; blk < 2; blk++) {
            size_t f = (size_t)j * w + blk;
            double v = x ? x[f * (size_t)k + (size_t)col] : r->y[f];
            if (isnan(v))
                continue;
            int64_t bin = hi > lo ? (int64_t)floor((v - lo) / (hi - lo) * bins) : 0;
            bin = bin < 0 ? 0 : bin >= bins ? bins - 1 : bin;
            count[bin]++;
        }
    for (int i = 0; i < bins; i++) {
        double a = lo + (hi - lo) * i / bins, z = i + 1 == bins ? hi : lo + (hi - lo) * (i + 1) / bins;
        rg_bprintf(b, "%s,%d,%.10g,%.10g,%" PRId64 "\n", name, i, a, z, count[i]);
    }
}

static int write_histograms(const rg_sens *s, const rg_sens_result *r, const char *path, char *err, size_t errlen)
{
    int64_t *count = malloc((size_t)s->bins * sizeof *count);
    if (!count) {
        if (err && errlen)
            snprintf(err, errlen, "%s: out of memory", path);
        return RG_ENOMEM;
    }
    rg_bufout *b;
    int rc = rg_bopen(path, &b, err, errlen);
    if (rc) {
        free(count);
        return rc;
    }
    rg_bprintf(b, "variable,bin,lo,hi,count\n");
    for (int i = 0; i < r->k; i++)
        histogram(b, r, rg_sens_param_name(s->ids[i]), r->x, i, &s->dist[s->ids[i]], s->bins, count);
    histogram(b, r, "max_height", NULL, 0, NULL, s->bins, count);
    free(count);
    return rg_bcommit(b, err, errlen);
}

/* What rg_sens_write makes in its directory, in the order it writes them. */
static const char *const sens_files[] = {"/samples.csv", "/histograms.csv", "/summary.json"};
#define SENS_FILES ((int)(sizeof sens_files / sizeof sens_files[0]))

static int check_out(const char *dir, char *err, size_t errlen)
{
    int rc = rg_path_check(dir, NULL, err, errlen);
    for (int i = 0; i < SENS_FILES && !rc; i++)
        rc = rg_path_check(dir, sens_files[i], err, errlen);
    return rc;
}

/* Writes file i of sens_files into path (dir joined with its name). */
static int write_one(const rg_sens *s, const rg_sens_result *r, int i, const char *path, char *err, size_t errlen)
{
    if (i == 0)
        return write_samples(s, r, path, err, errlen);
    if (i == 1)
        return write_histograms(s, r, path, err, errlen);
    char *summary = summary_text(s, r);
    if (!summary) {
        if (err && errlen)
            snprintf(err, errlen, "%s: out of memory", path);
        return RG_ENOMEM;
    }
    // The summary ends with a newline, like every other text file.
    rg_bufout *b;
    int rc = rg_bopen(path, &b, err, errlen);
    if (!rc) {
        rg_bprintf(b, "%s\n", summary);
        rc = rg_bcommit(b, err, errlen);
    }
    cJSON_free(summary);
    return rc;
}

int rg_sens_write(const rg_sens *s, const rg_sens_result *r, const char *dir, char *err, size_t errlen)
{
    char path[4096];
    int rc;
    if (dir && *dir && !r)
        return check_out(dir, err, errlen);
    if (!s || !r || !dir || !*dir || r->k != s->k || !r->x || !r->y) {
        if (err && errlen)
            snprintf(err, errlen, "%s: nothing to write", dir ? dir : "<output>");
        return RG_EINVAL;
    }
    if ((rc = check_out(dir, err, errlen)) || (rc = rg_mkdirs(dir, err, errlen)))
        return rc;
    for (int i = 0; i < SENS_FILES; i++) {
        snprintf(path, sizeof path, "%s%s", dir, sens_files[i]); // fits: check_out
        if ((rc = write_one(s, r, i, path, err, errlen))) {
            // All three or none: the files this call already wrote go too.
            for (int j = 0; j < i; j++) {
                snprintf(path, sizeof path, "%s%s", dir, sens_files[j]);
                unlink(path);
            }
            return rc;
        }
    }
    return RG_OK;
}
