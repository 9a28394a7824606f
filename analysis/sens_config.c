/* The sensitivity study's config section and its objective (section II.G). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rocketgym/error.h"
#include "sens_internal.h"

static const char *const names[RG_SENS_NPARAM] = {"m", "h", "F_mld", "F_lat"};

const char *rg_sens_param_name(int id) { return id >= 0 && id < RG_SENS_NPARAM ? names[id] : NULL; }

static double norm3(const double *v) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

/* The smallest value a distribution can take. */
static double param_min(const rg_param *p)
{
    switch (p->kind) {
    case RG_PNORMAL: return p->b > 0 ? -INFINITY : p->a;
    case RG_PCHOICE: {
        double m = p->choices[0];
        for (int i = 1; i < p->n; i++)
            m = fmin(m, p->choices[i]);
        return m;
    }
    default: return p->a; // fixed, uniform, triangular
    }
}

/* Resolves an engine name at obj[key] (path names it in messages). */
static int engine_ref(const rg_jctx *ctx, const rg_model *m, const cJSON *v, const char *path, int *out)
{
    if (!cJSON_IsString(v))
        return rg_jfail(ctx, RG_ECONFIG, path, "expected an engine name");
    int e = rg_model_engine_index(m, v->valuestring);
    if (e < 0)
        return rg_jfail(ctx, RG_ECONFIG, path, "no engine named '%s'", v->valuestring);
    *out = e;
    return RG_OK;
}

static int parse_parameters(const rg_jctx *ctx, const cJSON *sec, rg_sens *s)
{
    char path[256];
    const cJSON *params = cJSON_GetObjectItemCaseSensitive(sec, "parameters");
    if (!params)
        return rg_jfail(ctx, RG_ECONFIG, "sensitivity.parameters", "missing required key");
    if (!cJSON_IsObject(params))
        return rg_jfail(ctx, RG_ECONFIG, "sensitivity.parameters",
                        "expected an object of distributions named m, h, F_mld, F_lat");
    for (const cJSON *c = params->child; c; c = c->next) {
        int id = -1;
        rg_jpath(path, sizeof path, "sensitivity.parameters", c->string);
        if (strcmp(c->string, "note") == 0) {
            if (!cJSON_IsString(c))
                return rg_jfail(ctx, RG_ECONFIG, path, "expected a string");
            continue;
        }
        for (int i = 0; i < RG_SENS_NPARAM; i++)
            if (strcmp(c->string, names[i]) == 0)
                id = i;
        if (id < 0)
            return rg_jfail(ctx, RG_ECONFIG, path, "unknown parameter (expected m, h, F_mld or F_lat)");
        if (!cJSON_IsObject(c))
            return rg_jfail(ctx, RG_ECONFIG, path,
                            "expected a distribution {\"triangular\"|\"uniform\"|\"normal\"|\"choice\": [...]}; "
                            "to fix the value, set it in the model and leave the parameter out");
        int positive = id == RG_SENS_M || id == RG_SENS_H;
        rg_param p;
        int rc = rg_param_parse_value(ctx, c, path, positive, &p);
        if (rc)
            return rc;
        s->dist[id] = p;
        s->varied[id] = 1;
        if (!positive && param_min(&p) < 0)
            return rg_jfail(ctx, RG_ECONFIG, path, "a force magnitude must not be negative over its range");
        if (id == RG_SENS_FLAT && !s->lateral)
            return rg_jfail(ctx, RG_ECONFIG, path, "varies the lateral force, but there are no lateral engines");
    }
    for (int i = 0; i < RG_SENS_NPARAM; i++)
        if (s->varied[i])
            s->ids[s->k++] = i;
    if (s->k == 0)
        return rg_jfail(ctx, RG_ECONFIG, "sensitivity.parameters", "declare at least one of m, h, F_mld, F_lat");
    return RG_OK;
}

static int parse_engines(const rg_jctx *ctx, const cJSON *sec, rg_sens *s)
{
    char path[256];
    const rg_model *m = s->model;
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(sec, "main_engine");
    int rc;
    if (v) {
        if ((rc = engine_ref(ctx, m, v, "sensitivity.main_engine", &s->main_engine)))
            return rc;
    } else if ((s->main_engine = rg_model_engine_index(m, "M1D")) < 0) {
        return rg_jfail(ctx, RG_ECONFIG, "sensitivity.main_engine",
                        "missing, and there is no engine named M1D to default to");
    }
    double mag = norm3(s->base.force[s->main_engine]);
    if (!(mag > 0))
        return rg_jfail(ctx, RG_ECONFIG, "sensitivity.main_engine", "the main engine's nominal force is zero");
    for (int a = 0; a < 3; a++)
        s->main_dir[a] = s->base.force[s->main_engine][a] / mag;
    v = cJSON_GetObjectItemCaseSensitive(sec, "lateral_engines");
    if (v) {
        if (!cJSON_IsArray(v))
            return rg_jfail(ctx, RG_ECONFIG, "sensitivity.lateral_engines", "expected an array of engine names");
        int i = 0;
        for (const cJSON *c = v->child; c; c = c->next, i++) {
            int e = -1;
            rg_jpath_index(path, sizeof path, "sensitivity.lateral_engines", i);
            if ((rc = engine_ref(ctx, m, c, path, &e)))
                return rc;
            if (e == s->main_engine)
                return rg_jfail(ctx, RG_ECONFIG, path, "the main engine cannot also be lateral");
            if ((s->lateral >> e) & 1u)
                return rg_jfail(ctx, RG_ECONFIG, path, "engine listed twice");
            s->lateral |= 1u << e;
        }
    } else {
        for (int e = 0; e < s->base.n_engines; e++)
            if (e != s->main_engine)
                s->lateral |= 1u << e;
    }
    int first = -1;
    for (int e = 0; e < s->base.n_engines; e++) {
        if (!((s->lateral >> e) & 1u))
            continue;
        double lm = norm3(s->base.force[e]);
        if (!(lm > 0)) {
            rg_jpath(path, sizeof path, "sensitivity", "lateral_engines");
            return rg_jfail(ctx, RG_ECONFIG, path, "lateral engine %s has zero nominal force",
                            rg_model_engine_name(m, e));
        }
        for (int a = 0; a < 3; a++)
            s->lat_dir[e][a] = s->base.force[e][a] / lm;
        if (first < 0)
            first = e;
    }
    s->nominal[RG_SENS_M] = s->base.mass;
    s->nominal[RG_SENS_H] = s->base.height;
    s->nominal[RG_SENS_FMLD] = mag;
    s->nominal[RG_SENS_FLAT] = first >= 0 ? norm3(s->base.force[first]) : 0.0;
    return RG_OK;
}

static int parse_section(const rg_jctx *ctx, const cJSON *root, rg_sens *s)
{
    static const char *const keys[] = {"note", "parameters", "main_engine", "lateral_engines",
                                       "bins", "bootstrap",  NULL};
    const cJSON *sec = cJSON_GetObjectItemCaseSensitive(root, "sensitivity");
    int64_t v;
    int rc;
    if (!sec)
        return rg_jfail(ctx, RG_ECONFIG, "sensitivity",
                        "missing: the sensitivity tool needs a \"sensitivity\" section (see builtin:sensitivity)");
    if ((rc = rg_jobject(ctx, sec, "sensitivity")) || (rc = rg_jkeys(ctx, sec, "sensitivity", keys)))
        return rc;
    const cJSON *note = cJSON_GetObjectItemCaseSensitive(sec, "note");
    if (note && !cJSON_IsString(note))
        return rg_jfail(ctx, RG_ECONFIG, "sensitivity.note", "expected a string");
    if ((rc = parse_engines(ctx, sec, s)) || (rc = parse_parameters(ctx, sec, s)))
        return rc;
    if ((rc = rg_jint(ctx, sec, "bins", "sensitivity", 0, 20, 1, 10000, &v)))
        return rc;
    s->bins = (int)v;
    if ((rc = rg_jint(ctx, sec, "bootstrap", "sensitivity", 0, 200, 0, 100000, &v)))
        return rc;
    s->bootstrap = (int)v;
    for (int i = 0; i < RG_SENS_NPARAM; i++)
        if (!s->varied[i]) {
            memset(&s->dist[i], 0, sizeof s->dist[i]);
            s->dist[i].kind = RG_PFIXED;
            s->dist[i].a = s->nominal[i];
        }
    return RG_OK;
}

int rg_sens_create(const rg_model *m, rg_sens **out, char *err, size_t errlen)
{
    rg_jctx ctx = {m ? rg_model_label(m) : "<config>", err, errlen};
    cJSON *root = NULL;
    if (!m || !out)
        return rg_jfail(&ctx, RG_EINVAL, NULL, "no model given");
    *out = NULL;
    const char *src = rg_model_source(m);
    int rc = rg_jparse(&ctx, src, strlen(src), &root);
    if (rc)
        return rc;
    rg_sens *s = calloc(1, sizeof *s);
    if (!s) {
        cJSON_Delete(root);
        return rg_jfail(&ctx, RG_ENOMEM, NULL, "out of memory");
    }
    s->model = m;
    rg_task task;
    rg_model_nominal(m, &s->base, &task);
    rg_sim_opts_from_model(m, &task, &s->opts);
    rc = parse_section(&ctx, root, s);
    cJSON_Delete(root);
    if (rc) {
        rg_sens_free(s);
        return rc;
    }
    *out = s;
    return RG_OK;
}

void rg_sens_free(rg_sens *s)
{
    if (!s)
        return;
    for (int i = 0; i < RG_SENS_NPARAM; i++)
        rg_param_free(&s->dist[i]);
    free(s);
}

int rg_sens_count(const rg_sens *s) { return s->k; }
int rg_sens_id(const rg_sens *s, int i) { return i >= 0 && i < s->k ? s->ids[i] : -1; }

void rg_sens_nominal(const rg_sens *s, double v[RG_SENS_NPARAM]) { memcpy(v, s->nominal, sizeof s->nominal); }
