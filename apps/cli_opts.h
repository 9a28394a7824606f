/* The tools' options as data. One table per tool gives each option's name, value, range, default
 * and help; the same table feeds getopt_long, the value checks, --help and the check of the docs'
 * option tables (tests/test_tool_docs.c). cli_main is every tool's main: it parses the options,
 * installs the signal handlers (cli_signal.h), runs the tool, and checks that what it wrote to
 * stdout and stderr was written. */
#ifndef RG_CLI_OPTS_H
#define RG_CLI_OPTS_H

#include <stddef.h>
#include <stdio.h>

typedef enum cli_type {
    CLI_FLAG,  // int, set to 1
    CLI_TEXT,  // const char *
    CLI_TEXTS, // cli_texts: the option may repeat
    CLI_LONG,  // long in [lo, hi] (cli_long)
    CLI_U64,   // uint64_t, 0 to 2^64-1 (cli_u64)
    CLI_REAL,  // double in [lo, hi] (cli_double)
} cli_type;

/* The values of a repeatable option, in the order given. */
#define CLI_MAX_TEXTS 64
typedef struct cli_texts {
    const char *v[CLI_MAX_TEXTS];
    int n;
} cli_texts;

/* Option flags. */
#define CLI_ONE_OF 1u // a source: exactly one of the tool's CLI_ONE_OF options must be given, once
#define CLI_RUN 2u    // a setting of a fresh run (train: refused beside --resume)

typedef struct cli_option {
    const char *name; // without "--"
    const char *arg;  // the value's name in --help ("FILE"); NULL for a flag
    cli_type type;
    size_t off;            // offset of the value in the tool's settings
    double lo, hi;         // CLI_LONG, CLI_REAL: the inclusive range
    const char *def;       // the default as --help shows it; NULL: the settings' initial value ("": none shown)
    const char *help;      // one line of text; --help wraps it and adds the range and default
    unsigned flags;        // CLI_ONE_OF, CLI_RUN
    void (*more)(FILE *f); // prints further lines after this option's help (NULL: none)
} cli_option;

/* A parsed command line, for the tool's run. */
typedef struct cli_run {
    int argc;
    char **argv;
    const unsigned char *given; // times each option of the table was given (saturating at 255)
} cli_run;

typedef struct cli_tool {
    const char *name;
    const char *synopsis;    // the "Usage:" lines and the description, before the options
    const cli_option *opts;  // the table (--help and --version are added to it)
    size_t n_opts;           // at most CLI_MAX_OPTS
    void (*epilog)(FILE *f); // printed after the options (NULL: nothing)
    const char *status1;     // what exit status 1 means ("internal failure (I/O)")
    const char *status2;     // what status 2 covers beyond bad input or usage (NULL: nothing)
    const void *defaults;    // the settings before any option (copied into the tool's settings)
    size_t size;             // of the settings
    int (*run)(void *settings, const cli_run *r);
} cli_tool;

#define CLI_MAX_OPTS 24

/* The tool's main: parses argv against tool's table into a copy of its defaults (a bad value,
 * an unknown option, an operand or not exactly one source: the error and exit 2; --help and
 * --version print and exit 0), installs the signal handlers, then runs the tool. Before
 * returning, stdout is flushed and checked, and stderr: a write that failed makes a success
 * exit 1, with "tool: standard output: write failed: reason" when stdout failed. */
int cli_main(const cli_tool *tool, int argc, char **argv);

/* Returns the number of times option name of r's tool was given. */
int cli_given(const cli_tool *tool, const cli_run *r, const char *name);

/* Prints tool's --help to f. */
void cli_help(const cli_tool *tool, FILE *f);

#endif
