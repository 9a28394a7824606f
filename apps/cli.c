#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "rocketgym/error.h"

void cli_error(const char *tool, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "%s: ", tool);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

/* The one integer parser of every flag: optional '-' (signed only), then decimal digits and nothing
 * else (no whitespace, no '+', no base prefix). Returns 0 with the magnitude in *mag and the sign
 * in *neg, or -1 when arg is not of that form or its magnitude is over 2^64-1. */
static int parse_whole(const char *arg, int sign_allowed, int *neg, uint64_t *mag)
{
    const char *p = arg;
    *neg = sign_allowed && *p == '-';
    p += *neg;
    if (*p < '0' || *p > '9')
        return -1;
    uint64_t v = 0;
    for (; *p; p++) {
        if (*p < '0' || *p > '9')
            return -1;
        unsigned d = (unsigned)(*p - '0');
        if (v > (UINT64_MAX - d) / 10)
            return -1;
        v = v * 10 + d;
    }
    *mag = v;
    return 0;
}

int cli_long(const char *tool, const char *opt, const char *arg, long lo, long hi, long *out)
{
    int neg;
    uint64_t mag;
    // Magnitudes past LONG_MAX (or -LONG_MIN) are "not a whole number": a long cannot hold them.
    if (parse_whole(arg, 1, &neg, &mag) || mag > (uint64_t)LONG_MAX + (uint64_t)neg) {
        cli_error(tool, "%s: '%s' is not a whole number", opt, arg);
        return -1;
    }
    long v = neg ? (mag == (uint64_t)LONG_MAX + 1 ? LONG_MIN : -(long)mag) : (long)mag;
    if (v < lo || v > hi) {
        cli_error(tool, "%s: %ld is out of range (%ld to %ld)", opt, v, lo, hi);
        return -1;
    }
    *out = v;
    return 0;
}

int cli_u64(const char *tool, const char *opt, const char *arg, uint64_t *out)
{
    int neg;
    if (*arg == '-' || *arg == '+') {
        cli_error(tool, "%s: '%s' is not a non-negative whole number", opt, arg);
        return -1;
    }
    if (parse_whole(arg, 0, &neg, out)) {
        cli_error(tool, "%s: '%s' is not a whole number below 2^64", opt, arg);
        return -1;
    }
    return 0;
}

int cli_double(const char *tool, const char *opt, const char *arg, double lo, double hi, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(arg, &end);
    // strtod skips leading whitespace; a flag's value is the number and nothing else.
    if (!*arg || isspace((unsigned char)*arg) || *end || !isfinite(v)) {
        cli_error(tool, "%s: '%s' is not a finite number", opt, arg);
        return -1;
    }
    if (v < lo || v > hi) {
        cli_error(tool, "%s: %g is out of range (%g to %g)", opt, v, lo, hi);
        return -1;
    }
    *out = v;
    return 0;
}

void cli_json_number(double v)
{
    if (isfinite(v))
        printf("%.17g", v);
    else
        fputs("null", stdout);
}

void cli_json_string(const char *s)
{
    putchar('"');
    for (; *s; s++) {
        const unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            printf("\\%c", c);
        else if (c < 0x20)
            printf("\\u%04x", c);
        else
            putchar(c);
    }
    putchar('"');
}

int cli_write_failed(const char *tool, rg_ofile *f, int rc, const char *what)
{
    char err[RG_ERRLEN];
    if (rc == RG_EIO && f) { // the writer's own failure: its file and the system's reason
        rg_ofile_fail(f, 0);
        rg_ofile_commit(f, err, sizeof err);
        cli_error(tool, "%s", err);
    } else {
        rg_ofile_abort(f);
        cli_error(tool, "%s failed: %s", what, rg_strerror(rc));
    }
    return RG_EXIT_FAIL;
}

rg_model *cli_model(const char *tool, const char *spec, const char *def)
{
    char name[64], err[RG_ERRLEN];
    rg_model *m = NULL;
    if (!spec) {
        snprintf(name, sizeof name, "builtin:%s", def);
        spec = name;
    }
    if (rg_model_load(spec, &m, err, sizeof err) != 0) {
        cli_error(tool, "%s", err);
        return NULL;
    }
    return m;
}

int cli_usage_error(const char *tool)
{
    fprintf(stderr, "Try '%s --help' for more information.\n", tool);
    return RG_EXIT_USAGE;
}

double cli_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void cli_meter(char *buf, int64_t done, int64_t total)
{
    const int width = CLI_METER_SIZE - 1;
    int fill = (int)(width * (double)done / (double)(total > 0 ? total : 1));
    for (int i = 0; i < width; i++)
        buf[i] = i < fill ? '#' : '.';
    buf[width] = '\0';
}
