/* Parameter sets from a CSV file (e.g. the paper's table, section III.D) and their max heights. */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bufout.h"
#include "jsonutil.h"
#include "parallel.h"
#include "rocketgym/analysis.h"
#include "rocketgym/error.h"
#include "rocketgym/model.h"
#include "sens_rows.h"

/* Largest rows file accepted, in bytes. */
#define MAX_ROWS_BYTES (256u << 20)
/* Most columns in a rows file. */
#define MAX_COLUMNS 256

static int failf(const char *path, char *err, size_t errlen, int code, int64_t line, const char *fmt, ...)
    RG_PRINTF(6, 7);

static int failf(const char *path, char *err, size_t errlen, int code, int64_t line, const char *fmt, ...)
{
    char prefix[RG_ERRLEN];
    if (line > 0)
        snprintf(prefix, sizeof prefix, "%s: line %" PRId64 ": ", path, line);
    else
        snprintf(prefix, sizeof prefix, "%s: ", path);
    va_list ap;
    va_start(ap, fmt);
    rg_vmsgf(err, errlen, code, prefix, fmt, ap);
    va_end(ap);
    return code;
}

/* Splits line (modified in place) at commas into at most MAX_COLUMNS trimmed fields. */
static int split(char *line, char **field)
{
    int n = 0;
    char *p = line;
    for (;;) {
        char *end = strchr(p, ',');
        if (end)
            *end = '\0';
        while (*p == ' ' || *p == '\t')
            p++;
        size_t len = strlen(p);
        while (len > 0 && (p[len - 1] == ' ' || p[len - 1] == '\t' || p[len - 1] == '\r'))
            p[--len] = '\0';
        if (n == MAX_COLUMNS)
            return -1;
        field[n++] = p;
        if (!end)
            return n;
        p = end + 1;
    }
}

static int blank(const char *s)
{
    for (; *s; s++)
        if (*s != ' ' && *s != '\t' && *s != '\r')
            return 0;
    return 1;
}

int rg_sens_rows_load(const char *path, rg_sens_rows *out, char *err, size_t errlen)
{
    char *text, *field[MAX_COLUMNS];
    size_t len;
    int col[RG_SENS_NPARAM] = {-1, -1, -1, -1};
    if (!out)
        return RG_EINVAL;
    memset(out, 0, sizeof *out);
    int rc = rg_read_file(path, MAX_ROWS_BYTES, &text, &len, err, errlen);
    if (rc)
        return rc;
    if (strlen(text) != len) {
        free(text);
        return failf(path, err, errlen, RG_EPARSE, 0, "NUL byte in file");
    }
    int64_t cap = 0, line = 0;
    int ncol = 0;
    char *p = text, *next;
    if (strncmp(p, "\xEF\xBB\xBF", 3) == 0) // a UTF-8 byte-order mark, as spreadsheets write
        p += 3;
    rc = RG_OK;
    for (; p && rc == RG_OK; p = next) {
        next = strchr(p, '\n');
        if (next)
            *next++ = '\0';
        line++;
        if (blank(p))
            continue;
        int n = split(p, field);
        if (n < 0) {
            rc = failf(path, err, errlen, RG_ELIMIT, line, "more than %d columns", MAX_COLUMNS);
            break;
        }
        if (ncol == 0) { // the header
            ncol = n;
            for (int c = 0; c < n && rc == RG_OK; c++)
                for (int id = 0; id < RG_SENS_NPARAM; id++)
                    if (strcmp(field[c], rg_sens_param_name(id)) == 0) {
                        if (col[id] >= 0)
                            rc = failf(path, err, errlen, RG_EPARSE, line, "column '%s' appears twice", field[c]);
                        col[id] = c;
                    }
            for (int id = 0; id < RG_SENS_NPARAM && rc == RG_OK; id++)
                if (col[id] < 0)
                    rc = failf(path, err, errlen, RG_EPARSE, line,
                               "missing column '%s' (the header must name m,h,F_mld,F_lat)", rg_sens_param_name(id));
            continue;
        }
        if (n != ncol) {
            rc = failf(path, err, errlen, RG_EPARSE, line, "%d fields, but the header has %d", n, ncol);
            break;
        }
        if (out->n == RG_MAX_ROWS) {
            rc = failf(path, err, errlen, RG_ELIMIT, line, "more than %" PRId64 " rows", RG_MAX_ROWS);
            break;
        }
        if (out->n == cap) {
            int64_t nc = cap ? 2 * cap : 64;
            void *v = realloc(out->v, (size_t)nc * sizeof *out->v);
            if (!v) {
                rc = failf(path, err, errlen, RG_ENOMEM, line, "out of memory");
                break;
            }
            out->v = v;
            cap = nc;
        }
        for (int id = 0; id < RG_SENS_NPARAM; id++) {
            const char *f = field[col[id]];
            const char *name = rg_sens_param_name(id);
            char *end;
            errno = 0;
            double v = strtod(f, &end);
            if (!*f || *end || !isfinite(v) || errno == ERANGE) {
                rc = failf(path, err, errlen, RG_EPARSE, line, "column %s: '%.40s' is not a finite number", name, f);
                break;
            }
            if ((id == RG_SENS_M || id == RG_SENS_H) && !(v > 0)) {
                rc = failf(path, err, errlen, RG_ECONFIG, line, "column %s: must be positive, got %g", name, v);
                break;
            }
            if (v < 0) {
                rc = failf(path, err, errlen, RG_ECONFIG, line, "column %s: must not be negative, got %g", name, v);
                break;
            }
            out->v[out->n][id] = v;
        }
        out->n++;
    }
    free(text);
    if (rc == RG_OK && ncol == 0)
        rc = failf(path, err, errlen, RG_EPARSE, 0, "empty file: expected a header m,h,F_mld,F_lat and rows");
    if (rc == RG_OK && out->n == 0)
        rc = failf(path, err, errlen, RG_EPARSE, 0, "no rows after the header");
    if (rc == RG_OK && !(out->y = calloc((size_t)out->n, sizeof *out->y)))
        rc = failf(path, err, errlen, RG_ENOMEM, 0, "out of memory");
    if (rc)
        rg_sens_rows_free(out);
    return rc;
}

typedef struct rows_job {
    const rg_sens *s;
    rg_sens_rows *rows;
} rows_job;

static int eval_rows(void *user, int64_t i0, int64_t i1)
{
    rows_job *j = user;
    return rg_sens_max_heights(j->s, i1 - i0, (const double(*)[RG_SENS_NPARAM])(j->rows->v + i0), j->rows->y + i0);
}

int rg_sens_rows_eval(const rg_sens *s, rg_sens_rows *rows, int threads)
{
    if (!s || !rows || !rows->v || !rows->y)
        return RG_EINVAL;
    rows_job j = {s, rows};
    return rg_parallel_for(rows->n, threads, eval_rows, &j);
}

int rg_sens_rows_write(const rg_sens_rows *rows, const char *path, char *err, size_t errlen)
{
    rg_bufout *b;
    if (!rows || !rows->v || !rows->y)
        return RG_EINVAL;
    int rc = rg_bopen(path, &b, err, errlen);
    if (rc)
        return rc;
    rg_bprintf(b, "m,h,F_mld,F_lat,max_height\n");
    for (int64_t i = 0; i < rows->n; i++)
        rg_bprintf(b, "%.10g,%.10g,%.10g,%.10g,%.10g\n", rows->v[i][0], rows->v[i][1], rows->v[i][2], rows->v[i][3],
                   isnan(rows->y[i]) ? fabs(rows->y[i]) : rows->y[i]); // "nan", not "-nan"
    return rg_bcommit(b, err, errlen);
}

void rg_sens_rows_free(rg_sens_rows *rows)
{
    if (!rows)
        return;
    free(rows->v);
    free(rows->y);
    memset(rows, 0, sizeof *rows);
}
