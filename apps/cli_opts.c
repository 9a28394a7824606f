/* The tools' option tables: getopt_long's table, the value checks, --help, and the shared main. */
#include <errno.h>
#include <inttypes.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <getopt.h>

#include "cli.h"
#include "cli_opts.h"
#include "cli_signal.h"
#include "rocketgym/version.h"

/* --help's lines end before this column. */
#define HELP_WIDTH 100

enum { VAL_HELP = 'h', VAL_VERSION = 'V', VAL_FIRST = 1000 };

static void *field(void *settings, const cli_option *o) { return (char *)settings + o->off; }

static const void *cfield(const void *settings, const cli_option *o) { return (const char *)settings + o->off; }

/* Stores optarg into o's field. Returns 0, or -1 after printing the error. */
static int store(const char *tool, const cli_option *o, const char *arg, void *settings)
{
    char opt[64];
    snprintf(opt, sizeof opt, "--%s", o->name);
    switch (o->type) {
    case CLI_FLAG: *(int *)field(settings, o) = 1; return 0;
    case CLI_TEXT: *(const char **)field(settings, o) = arg; return 0;
    case CLI_TEXTS: {
        cli_texts *t = field(settings, o);
        if (t->n == CLI_MAX_TEXTS) {
            cli_error(tool, "too many %s options", opt);
            return -1;
        }
        t->v[t->n++] = arg;
        return 0;
    }
    case CLI_LONG: return cli_long(tool, opt, arg, (long)o->lo, (long)o->hi, field(settings, o));
    case CLI_U64: return cli_u64(tool, opt, arg, field(settings, o));
    case CLI_REAL: return cli_double(tool, opt, arg, o->lo, o->hi, field(settings, o));
    }
    return -1;
}

/* Checks that exactly one source (CLI_ONE_OF) was given, once. Returns 0 or RG_EXIT_USAGE. */
static int check_sources(const cli_tool *tool, const unsigned char *given)
{
    int sources = 0, count = 0;
    for (size_t i = 0; i < tool->n_opts; i++)
        if (tool->opts[i].flags & CLI_ONE_OF)
            sources++, count += given[i];
    if (sources == 0 || count == 1)
        return 0;
    char names[256] = "";
    for (size_t i = 0, k = 0; i < tool->n_opts; i++)
        if (tool->opts[i].flags & CLI_ONE_OF) {
            size_t at = strlen(names);
            snprintf(names + at, sizeof names - at, "%s--%s", k++ ? ", " : "", tool->opts[i].name);
        }
    cli_error(tool->name, "give exactly one of %s", names);
    return cli_usage_error(tool->name);
}

/* Parses argv into settings and given. Returns -1 to run, else the exit status. */
static int parse(const cli_tool *tool, int argc, char **argv, void *settings, unsigned char *given)
{
    struct option longs[CLI_MAX_OPTS + 3];
    size_t n = tool->n_opts;
    for (size_t i = 0; i < n; i++)
        longs[i] = (struct option){tool->opts[i].name, tool->opts[i].arg ? required_argument : no_argument, NULL,
                                   VAL_FIRST + (int)i};
    longs[n] = (struct option){"help", no_argument, NULL, VAL_HELP};
    longs[n + 1] = (struct option){"version", no_argument, NULL, VAL_VERSION};
    longs[n + 2] = (struct option){NULL, 0, NULL, 0};
    opterr = 0;
    int c;
    while ((c = getopt_long(argc, argv, "", longs, NULL)) != -1) {
        if (c == VAL_HELP) {
            cli_help(tool, stdout);
            return RG_EXIT_OK;
        }
        if (c == VAL_VERSION) {
            printf("%s (rocketgym) %s\n", tool->name, rg_version());
            return RG_EXIT_OK;
        }
        if (c < VAL_FIRST || c >= VAL_FIRST + (int)n) {
            if (optopt >= VAL_FIRST && optopt < VAL_FIRST + (int)n) // an option of the table, without its value
                cli_error(tool->name, "missing value for option '%s'", argv[optind - 1]);
            else
                cli_error(tool->name, "unknown option '%s'", argv[optind - 1]);
            return cli_usage_error(tool->name);
        }
        const cli_option *o = &tool->opts[c - VAL_FIRST];
        if (store(tool->name, o, optarg, settings))
            return cli_usage_error(tool->name);
        if (given[c - VAL_FIRST] < 255)
            given[c - VAL_FIRST]++;
    }
    if (optind < argc) {
        cli_error(tool->name, "unexpected argument '%s'", argv[optind]);
        return cli_usage_error(tool->name);
    }
    return check_sources(tool, given) ? RG_EXIT_USAGE : -1;
}

int cli_given(const cli_tool *tool, const cli_run *r, const char *name)
{
    for (size_t i = 0; i < tool->n_opts; i++)
        if (strcmp(tool->opts[i].name, name) == 0)
            return r->given[i];
    return 0;
}

/* Prints text from column at, wrapped before HELP_WIDTH, continuing lines at column indent. */
static void wrap(FILE *f, const char *text, int at, int indent)
{
    const char *p = text;
    int col = at, first = 1;
    while (*p) {
        while (*p == ' ')
            p++;
        size_t w = strcspn(p, " ");
        if (!w)
            break;
        if (!first && col + 1 + (int)w > HELP_WIDTH) {
            fprintf(f, "\n%*s", indent, "");
            col = indent;
        } else if (!first) {
            fputc(' ', f);
            col++;
        }
        fwrite(p, 1, w, f);
        col += (int)w;
        p += w;
        first = 0;
    }
    fputc('\n', f);
}

/* Writes the " (RANGE; default D)" that follows o's help into buf. */
static void suffix(const cli_option *o, const void *defaults, char *buf, size_t len)
{
    char range[64] = "", def[128] = "";
    if (o->type == CLI_LONG)
        snprintf(range, sizeof range, "%.0f to %.0f", o->lo, o->hi);
    else if (o->type == CLI_REAL)
        snprintf(range, sizeof range, "%g to %g", o->lo, o->hi);
    else if (o->type == CLI_U64)
        snprintf(range, sizeof range, "0 to 2^64-1");
    if (o->def)
        snprintf(def, sizeof def, "%s", o->def);
    else if (o->type == CLI_LONG)
        snprintf(def, sizeof def, "%ld", *(const long *)cfield(defaults, o));
    else if (o->type == CLI_U64)
        snprintf(def, sizeof def, "%" PRIu64, *(const uint64_t *)cfield(defaults, o));
    else if (o->type == CLI_REAL)
        snprintf(def, sizeof def, "%g", *(const double *)cfield(defaults, o));
    else if (o->type == CLI_TEXT && *(const char *const *)cfield(defaults, o))
        snprintf(def, sizeof def, "%s", *(const char *const *)cfield(defaults, o));
    if (*range || *def)
        snprintf(buf, len, " (%s%s%s%s)", range, *range && *def ? "; " : "", *def ? "default " : "", def);
    else
        buf[0] = '\0';
}

void cli_help(const cli_tool *tool, FILE *f)
{
    int width = (int)strlen("--help, --version");
    for (size_t i = 0; i < tool->n_opts; i++) {
        const cli_option *o = &tool->opts[i];
        int w = 2 + (int)strlen(o->name) + (o->arg ? 1 + (int)strlen(o->arg) : 0);
        width = w > width ? w : width;
    }
    fprintf(f, "%s\n", tool->synopsis);
    for (size_t i = 0; i < tool->n_opts; i++) {
        const cli_option *o = &tool->opts[i];
        char name[96], text[1024], tail[256];
        snprintf(name, sizeof name, "--%s%s%s", o->name, o->arg ? " " : "", o->arg ? o->arg : "");
        suffix(o, tool->defaults, tail, sizeof tail);
        snprintf(text, sizeof text, "%s%s", o->help, tail);
        fprintf(f, "  %-*s  ", width, name);
        wrap(f, text, 4 + width, 4 + width);
        if (o->more)
            o->more(f);
    }
    fprintf(f, "  --help, --version\n\n");
    if (tool->epilog)
        tool->epilog(f);
    char status[512];
    snprintf(status, sizeof status,
             "Exit status: 0 success, 1 %s, 2 bad input or usage%s%s. SIGINT, SIGTERM and SIGHUP end it "
             "without leaving temporary files, as killed by that signal.",
             tool->status1, tool->status2 ? " " : "", tool->status2 ? tool->status2 : "");
    wrap(f, status, 0, 0);
}

/* Flushes stdout and stderr; a write that failed turns success into RG_EXIT_FAIL. */
static int finish(const char *tool, int status)
{
    errno = 0;
    int failed = fflush(stdout) != 0, e = errno;
    if (failed || ferror(stdout)) {
        if (failed && e)
            cli_error(tool, "standard output: write failed: %s", strerror(e));
        else
            cli_error(tool, "standard output: write failed");
        status = status ? status : RG_EXIT_FAIL;
    }
    if (fflush(stderr) != 0 || ferror(stderr))
        status = status ? status : RG_EXIT_FAIL;
    return status;
}

int cli_main(const cli_tool *tool, int argc, char **argv)
{
    unsigned char given[CLI_MAX_OPTS] = {0};
    if (tool->n_opts > CLI_MAX_OPTS) { // a table this parser cannot hold (every tool's --help test finds it)
        cli_error(tool->name, "%zu options, over CLI_MAX_OPTS (%d)", tool->n_opts, CLI_MAX_OPTS);
        return RG_EXIT_FAIL;
    }
    void *settings = malloc(tool->size);
    if (!settings) {
        cli_error(tool->name, "out of memory");
        return RG_EXIT_FAIL;
    }
    memcpy(settings, tool->defaults, tool->size);
    int status = parse(tool, argc, argv, settings, given);
    if (status < 0) {
        cli_signals_install();
        cli_run r = {argc, argv, given};
        status = tool->run(settings, &r);
    }
    free(settings);
    return finish(tool->name, status);
}
