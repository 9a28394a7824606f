/* Shared helpers of the command-line tools: strict number parsing, config loading, messages.
 * Exit codes: 0 success, 1 internal failure, 2 bad input or usage. */
#ifndef RG_CLI_H
#define RG_CLI_H

#include <stdint.h>

#include "rocketgym/model.h"

#define RG_EXIT_OK 0
#define RG_EXIT_FAIL 1
#define RG_EXIT_USAGE 2

/* Prints "tool: message" to stderr. */
void cli_error(const char *tool, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Parses a whole decimal integer in [lo, hi] for option opt; on error prints and returns -1. */
int cli_long(const char *tool, const char *opt, const char *arg, long lo, long hi, long *out);

/* Parses an unsigned 64-bit integer (a seed). */
int cli_u64(const char *tool, const char *opt, const char *arg, uint64_t *out);

/* Parses a finite double in [lo, hi]. */
int cli_double(const char *tool, const char *opt, const char *arg, double lo, double hi, double *out);

/* Loads spec (a path or builtin:NAME; NULL means builtin:def). Prints the error and returns NULL. */
rg_model *cli_model(const char *tool, const char *spec, const char *def);

/* Reports getopt_long's '?' (an unknown option, or one missing its value) and returns
 * RG_EXIT_USAGE. Call with opterr = 0. */
int cli_bad_option(const char *tool, char **argv);

/* Returns 0 when getopt_long left no operands, else reports the first and returns RG_EXIT_USAGE. */
int cli_no_operands(const char *tool, int argc, char **argv);

/* Prints "try 'tool --help'" after a usage error and returns RG_EXIT_USAGE. */
int cli_usage_error(const char *tool);

#endif
