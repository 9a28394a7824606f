#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <getopt.h>

#include "cli.h"

void cli_error(const char *tool, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "%s: ", tool);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

int cli_long(const char *tool, const char *opt, const char *arg, long lo, long hi, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(arg, &end, 10);
    if (!*arg || *end || errno == ERANGE) {
        cli_error(tool, "%s: '%s' is not a whole number", opt, arg);
        return -1;
    }
    if (v < lo || v > hi) {
        cli_error(tool, "%s: %ld is out of range (%ld to %ld)", opt, v, lo, hi);
        return -1;
    }
    *out = v;
    return 0;
}

int cli_u64(const char *tool, const char *opt, const char *arg, uint64_t *out)
{
    char *end;
    errno = 0;
    if (!*arg || *arg == '-') {
        cli_error(tool, "%s: '%s' is not a non-negative whole number", opt, arg);
        return -1;
    }
    unsigned long long v = strtoull(arg, &end, 10);
    if (*end || errno == ERANGE) {
        cli_error(tool, "%s: '%s' is not a whole number below 2^64", opt, arg);
        return -1;
    }
    *out = (uint64_t)v;
    return 0;
}

int cli_double(const char *tool, const char *opt, const char *arg, double lo, double hi, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(arg, &end);
    if (!*arg || *end || !isfinite(v)) {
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

int cli_bad_option(const char *tool, char **argv)
{
    if (optopt)
        cli_error(tool, "missing value for option '%s'", argv[optind - 1]);
    else
        cli_error(tool, "unknown option '%s'", argv[optind - 1]);
    return cli_usage_error(tool);
}

int cli_no_operands(const char *tool, int argc, char **argv)
{
    if (optind >= argc)
        return 0;
    cli_error(tool, "unexpected argument '%s'", argv[optind]);
    return cli_usage_error(tool);
}
