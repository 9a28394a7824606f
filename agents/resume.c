/* Resuming a run from its last checkpoint: DIR/policy.json's trainer state and DIR/progress.csv. */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "jsonutil.h"
#include "policy_io.h"
#include "rocketgym/error.h"
#include "trainer_internal.h"

static int u64_field(const rg_jctx *ctx, const cJSON *v, const char *path, uint64_t *out)
{
    char *end;
    if (!cJSON_IsString(v))
        return rg_jfail(ctx, RG_ECONFIG, path, "expected a decimal string");
    errno = 0;
    unsigned long long x = strtoull(v->valuestring, &end, 10);
    if (!*v->valuestring || *end || errno)
        return rg_jfail(ctx, RG_ECONFIG, path, "expected a decimal string");
    *out = (uint64_t)x;
    return RG_OK;
}

static int read_opts(const rg_jctx *ctx, const cJSON *o, rg_train_opts *opts)
{
    static const struct {
        const char *name;
        int type;
        size_t off;
    } f[] = {{"agent", 0, offsetof(rg_train_opts, agent)},         {"episodes", 1, offsetof(rg_train_opts, episodes)},
             {"eval_every", 1, offsetof(rg_train_opts, eval_every)},
             {"eval_episodes", 0, offsetof(rg_train_opts, eval_episodes)},
             {"directions", 0, offsetof(rg_train_opts, directions)}, {"top", 0, offsetof(rg_train_opts, top)},
             {"step_size", 2, offsetof(rg_train_opts, step_size)}, {"noise", 2, offsetof(rg_train_opts, noise)},
             {"method", 0, offsetof(rg_train_opts, method)},       {"envs", 0, offsetof(rg_train_opts, envs)},
             {"alpha", 2, offsetof(rg_train_opts, alpha)},         {"alpha_end", 2, offsetof(rg_train_opts, alpha_end)},
             {"epsilon", 2, offsetof(rg_train_opts, epsilon)},     {"epsilon_end", 2, offsetof(rg_train_opts, epsilon_end)},
             {"decay_fraction", 2, offsetof(rg_train_opts, decay_fraction)},
             {"gamma", 2, offsetof(rg_train_opts, gamma)},         {"dims", 0, offsetof(rg_train_opts, dims)}};
    int rc;
    memset(opts, 0, sizeof *opts);
    for (size_t k = 0; k < sizeof f / sizeof f[0]; k++) {
        double v;
        if ((rc = rg_jnumber(ctx, o, f[k].name, "trainer.opts", 1, 0, &v)))
            return rc;
        char *p = (char *)opts + f[k].off;
        if (f[k].type == 0)
            *(int *)(void *)p = (int)v;
        else if (f[k].type == 1)
            *(int64_t *)(void *)p = (int64_t)v;
        else
            *(double *)(void *)p = v;
    }
    // Checkpoints no longer record the thread count (results do not depend on it); older ones did.
    double threads;
    if ((rc = rg_jnumber(ctx, o, "threads", "trainer.opts", 0, 1, &threads)))
        return rc;
    opts->threads = (int)threads;
    if (opts->dims < 0 || opts->dims > RG_TRAIN_MAX_DIMS)
        return rg_jfail(ctx, RG_ECONFIG, "trainer.opts.dims", "out of range");
    if ((rc = u64_field(ctx, cJSON_GetObjectItemCaseSensitive(o, "seed"), "trainer.opts.seed", &opts->seed)))
        return rc;
    double tmp[RG_TRAIN_MAX_DIMS];
    if ((rc = rg_jnumbers_at(ctx, o, "elem", "trainer.opts", opts->dims, tmp)))
        return rc;
    for (int k = 0; k < opts->dims; k++)
        opts->elem[k] = (int)tmp[k];
    if ((rc = rg_jnumbers_at(ctx, o, "bins", "trainer.opts", opts->dims, tmp)))
        return rc;
    for (int k = 0; k < opts->dims; k++)
        opts->bins[k] = (int)tmp[k];
    if ((rc = rg_jnumbers_at(ctx, o, "low", "trainer.opts", opts->dims, opts->low)) ||
        (rc = rg_jnumbers_at(ctx, o, "high", "trainer.opts", opts->dims, opts->high)))
        return rc;
    return RG_OK;
}

/* Reads the first `rows` rows of progress.csv: their text verbatim, their numbers for progress. */
static int read_rows(rg_trainer *t, const char *path, size_t rows, char *err, size_t errlen)
{
    rg_jctx ctx = {path, err, errlen};
    FILE *f = fopen(path, "r");
    if (!f)
        return rg_jfail(&ctx, RG_EIO, NULL, "cannot open: %s", strerror(errno));
    char line[512];
    size_t lineno = 1;
    int rc = RG_OK;
    if (!fgets(line, sizeof line, f) || strncmp(line, "episode,return,", 15) != 0)
        rc = rg_jfail(&ctx, RG_EPARSE, NULL, "line 1: not a progress.csv header");
    for (size_t i = 0; !rc && i < rows; i++) {
        lineno++;
        char phase[16];
        int64_t ep;
        double ret, alt, bound, extra;
        int success;
        if (!fgets(line, sizeof line, f) || !strchr(line, '\n') ||
            sscanf(line, "%" SCNd64 ",%lf,%lf,%d,%lf,%lf,%15s", &ep, &ret, &alt, &success, &bound, &extra, phase) != 7) {
            rc = rg_jfail(&ctx, RG_EPARSE, NULL, "line %zu: missing or malformed row (the checkpoint has %zu rows)",
                          lineno, rows);
            break;
        }
        if (t->nrows == t->caprows) {
            size_t cap = t->caprows ? 2 * t->caprows : 4096;
            rg_row *r = realloc(t->rows, cap * sizeof *r);
            if (!r) {
                rc = RG_ENOMEM;
                break;
            }
            t->rows = r;
            t->caprows = cap;
        }
        rg_row *r = &t->rows[t->nrows++];
        *r = (rg_row){ep, ret, alt, bound, extra, (int8_t)success, (int8_t)(strcmp(phase, "eval") == 0)};
        rc = rg_trainer_add_csv(t, line, strlen(line));
    }
    fclose(f);
    return rc;
}

static int read_evals(rg_trainer *t, const rg_jctx *ctx, const cJSON *st)
{
    const cJSON *ev = cJSON_GetObjectItemCaseSensitive(st, "evaluations");
    if (!cJSON_IsArray(ev))
        return rg_jfail(ctx, RG_ECONFIG, "trainer.evaluations", "expected an array");
    int n = cJSON_GetArraySize(ev);
    t->evals = calloc((size_t)n + 1, sizeof *t->evals);
    if (!t->evals)
        return RG_ENOMEM;
    int i = 0;
    for (const cJSON *e = ev->child; e; e = e->next, i++) {
        double v[3];
        int rc = rg_jnumbers(ctx, e, "trainer.evaluations", 3, v);
        if (rc)
            return rc;
        t->evals[i] = (rg_eval_point){(int64_t)v[0], v[1], v[2]};
    }
    t->nevals = (size_t)n;
    return RG_OK;
}

int rg_trainer_resume(const char *dir, int threads, rg_trainer **out, char *err, size_t errlen)
{
    char path[4096], rows_path[4096];
    cJSON *root = NULL;
    rg_policy *pol = NULL;
    int rc;
    *out = NULL;
    snprintf(path, sizeof path, "%s/policy.json", dir);
    snprintf(rows_path, sizeof rows_path, "%s/progress.csv", dir);
    rg_jctx ctx = {path, err, errlen};
    if ((rc = rg_policy_read_json(path, &root, err, errlen)))
        return rc;
    // The model of the embedded config, under the label the run had (summary.json names it).
    rg_model *model = NULL;
    const cJSON *st0 = cJSON_IsObject(root) ? cJSON_GetObjectItemCaseSensitive(root, "trainer") : NULL;
    const cJSON *label = cJSON_IsObject(st0) ? cJSON_GetObjectItemCaseSensitive(st0, "config_label") : NULL;
    const cJSON *config = cJSON_IsObject(root) ? cJSON_GetObjectItemCaseSensitive(root, "config") : NULL;
    if (cJSON_IsString(label) && cJSON_IsObject(config)) {
        char *text = cJSON_PrintUnformatted(config), sub[RG_ERRLEN];
        rc = text ? rg_model_parse(text, strlen(text), label->valuestring, &model, sub, sizeof sub) : RG_ENOMEM;
        free(text);
        if (rc) {
            cJSON_Delete(root);
            return rg_jfail(&ctx, rc, "config", "embedded config: %s", sub);
        }
    }
    if ((rc = rg_policy_from_json(&ctx, root, model, &pol))) {
        rg_model_free(model);
        cJSON_Delete(root);
        return rc;
    }
    rg_trainer *t = calloc(1, sizeof *t);
    if (!t) {
        rg_model_free(model);
        rc = rg_jfail(&ctx, RG_ENOMEM, NULL, "out of memory");
        goto fail;
    }
    t->owned = model ? model : pol->owned;
    pol->owned = NULL;
    t->m = t->owned;
    t->pol = pol;
    pol = NULL;
    const cJSON *st = cJSON_GetObjectItemCaseSensitive(root, "trainer");
    if (!cJSON_IsObject(st)) {
        rc = rg_jfail(&ctx, RG_ECONFIG, "trainer", "no trainer state: not a train run's checkpoint");
        goto fail;
    }
    const cJSON *o = cJSON_GetObjectItemCaseSensitive(st, "opts");
    if (!cJSON_IsObject(o)) {
        rc = rg_jfail(&ctx, RG_ECONFIG, "trainer.opts", "missing");
        goto fail;
    }
    if ((rc = read_opts(&ctx, o, &t->o)))
        goto fail;
    if ((t->o.agent == RG_AGENT_LINEAR) != (t->pol->kind == RG_POL_LINEAR)) {
        rc = rg_jfail(&ctx, RG_EMISMATCH, "trainer.opts.agent", "does not match the policy kind");
        goto fail;
    }
    if (threads > 0)
        t->o.threads = threads;
    const cJSON *rng = cJSON_GetObjectItemCaseSensitive(st, "rng");
    if (!cJSON_IsArray(rng) || cJSON_GetArraySize(rng) != 4) {
        rc = rg_jfail(&ctx, RG_ECONFIG, "trainer.rng", "expected 4 state words");
        goto fail;
    }
    for (int k = 0; k < 4; k++)
        if ((rc = u64_field(&ctx, cJSON_GetArrayItem(rng, k), "trainer.rng", &t->rng.s[k])))
            goto fail;
    double used, iteration, next_eval, rows, steps;
    int done;
    if ((rc = rg_jnumber(&ctx, st, "used", "trainer", 1, 0, &used)) ||
        (rc = rg_jnumber(&ctx, st, "iteration", "trainer", 1, 0, &iteration)) ||
        (rc = rg_jnumber(&ctx, st, "steps", "trainer", 1, 0, &steps)) ||
        (rc = rg_jnumber(&ctx, st, "next_eval", "trainer", 1, 0, &next_eval)) ||
        (rc = rg_jnumber(&ctx, st, "rows", "trainer", 1, 0, &rows)) ||
        (rc = rg_jbool(&ctx, st, "done", "trainer", 0, &done)))
        goto fail;
    t->iteration = (int64_t)iteration;
    t->steps = (int64_t)steps;
    t->next_eval = next_eval < 0 ? INT64_MAX : (int64_t)next_eval;
    t->done = done;
    if ((rc = t->o.agent == RG_AGENT_LINEAR ? rg_ars_setup(t) : rg_tabular_setup(t))) {
        rc = rg_jfail(&ctx, rc, NULL, "cannot set up the trainer: %s", rg_strerror(rc));
        goto fail;
    }
    if (t->o.agent == RG_AGENT_LINEAR) {
        const cJSON *n = cJSON_GetObjectItemCaseSensitive(st, "normalizer");
        if ((rc = rg_jnumber(&ctx, n, "count", "trainer.normalizer", 1, 0, &t->norm_n)) ||
            (rc = rg_jnumbers_at(&ctx, n, "sum", "trainer.normalizer", t->pol->d, t->norm_s1)) ||
            (rc = rg_jnumbers_at(&ctx, n, "sum_sq", "trainer.normalizer", t->pol->d, t->norm_s2)))
            goto fail;
    }
    if ((rc = read_rows(t, rows_path, (size_t)rows, err, errlen)) || (rc = read_evals(t, &ctx, st)))
        goto fail;
    t->used = (int64_t)used;
    // count_baselines lives in trainer.c; recount here the same way.
    for (int k = 0; k < RG_N_BASELINES; k++) {
        rg_policy *b;
        if (rg_policy_baseline(t->m, rg_baseline_names[k], &b, NULL, 0) == RG_OK)
            t->n_baselines++;
        rg_policy_free(b);
    }
    cJSON_Delete(root);
    *out = t;
    return RG_OK;
fail:
    cJSON_Delete(root);
    rg_policy_free(pol);
    rg_trainer_free(t);
    return rc;
}
