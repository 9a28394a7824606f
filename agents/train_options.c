/* Training options as data: defaults, checks, parsing, checkpoint writing and reading, help. */
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rocketgym/error.h"
#include "rocketgym/vec.h"
#include "train_options.h"

const rg_option rg_common_options[] = {
    {"episodes", RG_OPT_I64, offsetof(rg_train_conf, episodes), 1, (double)RG_TRAIN_MAX_EPISODES, 0, NULL, 50000, NULL,
     RG_OPT_SAVED, "the budget: episodes of every kind"},
    {"eval_every", RG_OPT_I64, offsetof(rg_train_conf, eval_every), 0, (double)RG_TRAIN_MAX_EPISODES, 0, NULL, 5000,
     NULL, RG_OPT_SAVED, "episodes between evaluation + checkpoint (0: only at the end)"},
    {"eval_episodes", RG_OPT_INT, offsetof(rg_train_conf, eval_episodes), 1, RG_TRAIN_MAX_EVAL_EPISODES, 0, NULL, 100,
     NULL, RG_OPT_SAVED, "episodes of each evaluation"},
    {"threads", RG_OPT_INT, offsetof(rg_train_conf, threads), 1, RG_MAX_THREADS, 0, NULL, 1, NULL, 0,
     "threads (results do not depend on it)"},
};
const size_t rg_n_common_options = sizeof rg_common_options / sizeof rg_common_options[0];

static int is_array(const rg_option *opt) { return opt->type == RG_OPT_INTS || opt->type == RG_OPT_REALS; }

static int is_integer(const rg_option *opt) { return opt->type != RG_OPT_REAL && opt->type != RG_OPT_REALS; }

/* Values the option holds: dims for arrays, else 1. */
static int count_of(const rg_option *opt, const rg_train_conf *o) { return is_array(opt) ? o->dims : 1; }

static double get(const rg_option *opt, const rg_train_conf *o, int k)
{
    const char *p = (const char *)o + opt->off;
    switch (opt->type) {
    case RG_OPT_I64: return (double)*(const int64_t *)(const void *)p;
    case RG_OPT_REAL: return *(const double *)(const void *)p;
    case RG_OPT_INTS: return ((const int *)(const void *)p)[k];
    case RG_OPT_REALS: return ((const double *)(const void *)p)[k];
    default: return *(const int *)(const void *)p;
    }
}

/* Stores v, which check_value has accepted (so the conversion is exact). */
static void put(const rg_option *opt, rg_train_conf *o, int k, double v)
{
    char *p = (char *)o + opt->off;
    switch (opt->type) {
    case RG_OPT_I64: *(int64_t *)(void *)p = (int64_t)v; break;
    case RG_OPT_REAL: *(double *)(void *)p = v; break;
    case RG_OPT_INTS: ((int *)(void *)p)[k] = (int)v; break;
    case RG_OPT_REALS: ((double *)(void *)p)[k] = v; break;
    default: *(int *)(void *)p = (int)v; break;
    }
}

static const char *path_of(char *buf, size_t len, const char *prefix, const rg_option *opt, int k)
{
    char name[64];
    if (is_array(opt))
        snprintf(name, sizeof name, "%s[%d]", opt->name, k);
    else
        snprintf(name, sizeof name, "%s", opt->name);
    if (prefix && *prefix)
        snprintf(buf, len, "%s.%s", prefix, name);
    else
        snprintf(buf, len, "%s", name);
    return buf;
}

static int choice_count(const rg_option *opt)
{
    int n = 0;
    while (opt->choices[n])
        n++;
    return n;
}

/* Checks value v of opt: integral for integer types, at most the hi_name option of list (when o
 * is not NULL), and within [lo, hi]. */
static int check_value(const rg_option *opt, const rg_option *list, size_t n, const rg_train_conf *o, double v,
                       const rg_jctx *ctx, const char *path)
{
    double lo = opt->lo, hi = opt->type == RG_OPT_CHOICE ? choice_count(opt) - 1 : opt->hi;
    if (is_integer(opt) && v != floor(v))
        return rg_jfail(ctx, RG_EINVAL, path, "must be a whole number, got %.17g", v);
    if (opt->type == RG_OPT_CHOICE && !(v >= lo && v <= hi))
        return rg_jfail(ctx, RG_EINVAL, path, "must name one of the choices, got %.17g", v);
    const rg_option *bound = o && opt->hi_name ? rg_option_find(list, n, opt->hi_name) : NULL;
    if (bound && (v > get(bound, o, 0) || v < lo))
        return rg_jfail(ctx, RG_EINVAL, path, "must be %.17g to %s (%.17g), got %.17g", lo, bound->name,
                        get(bound, o, 0), v);
    if (opt->open_lo ? !(v > lo && v <= hi) : !(v >= lo && v <= hi))
        return rg_jfail(ctx, RG_EINVAL, path, "must be %s%.17g to %.17g, got %.17g", opt->open_lo ? "over " : "", lo,
                        hi, v);
    return RG_OK;
}

/* 1 when v can be stored in opt's field exactly (so the full check can run on the stored value). */
static int representable(const rg_option *opt, double v)
{
    switch (opt->type) {
    case RG_OPT_INT:
    case RG_OPT_INTS: return v == floor(v) && v >= INT_MIN && v <= INT_MAX;
    case RG_OPT_I64: return v == floor(v) && fabs(v) <= 9007199254740992.0;
    case RG_OPT_CHOICE: return v >= 0 && v < choice_count(opt) && v == floor(v);
    default: return isfinite(v);
    }
}

void rg_options_defaults(const rg_option *list, size_t n, rg_train_conf *o)
{
    for (size_t i = 0; i < n; i++)
        for (int k = 0; k < (is_array(&list[i]) ? RG_TRAIN_MAX_DIMS : 1); k++)
            put(&list[i], o, k, list[i].def);
}

int rg_options_check(const rg_option *list, size_t n, const rg_train_conf *o, const rg_jctx *ctx, const char *prefix)
{
    char path[96];
    for (size_t i = 0; i < n; i++)
        for (int k = 0; k < count_of(&list[i], o); k++) {
            int rc = check_value(&list[i], list, n, o, get(&list[i], o, k), ctx,
                                 path_of(path, sizeof path, prefix, &list[i], k));
            if (rc)
                return rc;
        }
    return RG_OK;
}

const rg_option *rg_option_find(const rg_option *list, size_t n, const char *name)
{
    for (size_t i = 0; i < n; i++)
        if (strcmp(list[i].name, name) == 0)
            return &list[i];
    return NULL;
}

/* Parses text as opt's value: the whole text, starting with a digit, '-' or '.' (no blanks, no
 * '+', no hexadecimal, inf or nan). */
static int parse_number(const rg_option *opt, const char *text, const rg_jctx *ctx, const char *path, double *out)
{
    char *end = NULL;
    const char *first = "0123456789-.";
    if (opt->type == RG_OPT_CHOICE) {
        for (int c = 0; opt->choices[c]; c++)
            if (strcmp(text, opt->choices[c]) == 0) {
                *out = c;
                return RG_OK;
            }
        char names[128] = "";
        for (int c = 0; opt->choices[c]; c++)
            snprintf(names + strlen(names), sizeof names - strlen(names), "%s%s", c ? ", " : "", opt->choices[c]);
        return rg_jfail(ctx, RG_EINVAL, path, "'%s' is not one of %s", text, names);
    }
    errno = 0;
    if (!*text || !strchr(first, *text) || (text[0] == '-' && !isdigit((unsigned char)text[1]) && text[1] != '.') ||
        strpbrk(text, "xXpPnN"))
        return rg_jfail(ctx, RG_EINVAL, path, "'%s' is not a number", text);
    if (is_integer(opt)) {
        long long v = strtoll(text, &end, 10);
        if (*end || errno || text[0] == '.')
            return rg_jfail(ctx, RG_EINVAL, path, "'%s' is not a whole number", text);
        *out = (double)v;
        if ((long long)*out != v) // beyond 2^53: no option's range reaches there
            return rg_jfail(ctx, RG_EINVAL, path, "'%s' is out of range", text);
        return RG_OK;
    }
    double v = strtod(text, &end);
    if (*end || errno || !isfinite(v))
        return rg_jfail(ctx, RG_EINVAL, path, "'%s' is not a finite number", text);
    *out = v;
    return RG_OK;
}

int rg_option_parse(const rg_option *opt, rg_train_conf *o, const char *text, const rg_jctx *ctx, const char *prefix)
{
    char path[96];
    snprintf(path, sizeof path, "%s%s%s", prefix && *prefix ? prefix : "", prefix && *prefix ? "." : "", opt->name);
    double v;
    int rc = parse_number(opt, text, ctx, path, &v);
    if (!rc)
        rc = check_value(opt, NULL, 0, NULL, v, ctx, path);
    for (int k = 0; !rc && k < count_of(opt, o); k++)
        put(opt, o, k, v);
    return rc;
}

int rg_options_save(const rg_option *list, size_t n, const rg_train_conf *o, cJSON *obj)
{
    for (size_t i = 0; i < n; i++) {
        const rg_option *opt = &list[i];
        cJSON *v;
        if (!(opt->flags & RG_OPT_SAVED))
            continue;
        if (opt->type == RG_OPT_CHOICE)
            v = cJSON_CreateString(opt->choices[(int)get(opt, o, 0)]);
        else if (is_array(opt)) {
            v = cJSON_CreateArray();
            for (int k = 0; v && k < o->dims; k++)
                cJSON_AddItemToArray(v, rg_jnum(get(opt, o, k)));
        } else
            v = rg_jnum(get(opt, o, 0));
        if (!v || !cJSON_AddItemToObject(obj, opt->name, v)) {
            cJSON_Delete(v);
            return RG_ENOMEM;
        }
    }
    return RG_OK;
}

/* Reads one JSON value of opt (a number, or a choice's name) into *out. */
static int load_value(const rg_option *opt, const cJSON *v, const rg_jctx *ctx, const char *path, double *out)
{
    if (opt->type == RG_OPT_CHOICE) {
        if (!cJSON_IsString(v))
            return rg_jfail(ctx, RG_ECONFIG, path, "expected a string");
        int rc = parse_number(opt, v->valuestring, ctx, path, out);
        return rc ? RG_ECONFIG : RG_OK;
    }
    if (!cJSON_IsNumber(v) || !isfinite(v->valuedouble))
        return rg_jfail(ctx, RG_ECONFIG, path, "expected a finite number");
    *out = v->valuedouble;
    // Stored when it fits the field; the range (and options bounding it) is checked afterwards.
    if (representable(opt, *out))
        return RG_OK;
    if (!check_value(opt, NULL, 0, NULL, *out, ctx, path))
        rg_jfail(ctx, RG_ECONFIG, path, "out of range, got %.17g", *out);
    return RG_ECONFIG;
}

int rg_options_load(const rg_option *list, size_t n, rg_train_conf *o, const cJSON *obj, const rg_jctx *ctx,
                    const char *prefix)
{
    char path[96];
    for (size_t i = 0; i < n; i++) {
        const rg_option *opt = &list[i];
        if (!(opt->flags & RG_OPT_SAVED))
            continue;
        const cJSON *v = cJSON_GetObjectItemCaseSensitive(obj, opt->name);
        snprintf(path, sizeof path, "%s.%s", prefix, opt->name);
        if (!v)
            return rg_jfail(ctx, RG_ECONFIG, path, "missing");
        if (is_array(opt)) {
            if (!cJSON_IsArray(v) || cJSON_GetArraySize(v) != o->dims)
                return rg_jfail(ctx, RG_ECONFIG, path, "expected an array of dims (%d) numbers", o->dims);
            int k = 0;
            for (const cJSON *e = v->child; e; e = e->next, k++) {
                double x;
                int rc = load_value(opt, e, ctx, path_of(path, sizeof path, prefix, opt, k), &x);
                if (rc)
                    return rc;
                put(opt, o, k, x);
            }
            continue;
        }
        double x;
        int rc = load_value(opt, v, ctx, path, &x);
        if (rc)
            return rc;
        put(opt, o, 0, x);
    }
    return RG_OK;
}

static void append(char *buf, size_t len, size_t *at, const char *fmt, ...) RG_PRINTF(4, 5);

static void append(char *buf, size_t len, size_t *at, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(*at < len ? buf + *at : NULL, *at < len ? len - *at : 0, fmt, ap);
    va_end(ap);
    if (n > 0)
        *at += (size_t)n;
}

void rg_options_help(const rg_option *list, size_t n, char *buf, size_t len, size_t *at)
{
    for (size_t i = 0; i < n; i++) {
        const rg_option *opt = &list[i];
        if (!(opt->flags & RG_OPT_SET))
            continue;
        append(buf, len, at, "      %-15s %s", opt->name, opt->help);
        if (opt->type == RG_OPT_CHOICE) {
            for (int c = 0; opt->choices[c]; c++)
                append(buf, len, at, "%s%s", c ? "|" : " (", opt->choices[c]);
            append(buf, len, at, "; default %s)\n", opt->choices[(int)opt->def]);
            continue;
        }
        append(buf, len, at, " (%s%g to ", opt->open_lo ? "over " : "", opt->lo);
        if (opt->hi_name)
            append(buf, len, at, "%s", opt->hi_name);
        else
            append(buf, len, at, "%g", opt->hi);
        append(buf, len, at, "; default %g%s)\n", opt->def, is_array(opt) ? " for every element" : "");
    }
}
