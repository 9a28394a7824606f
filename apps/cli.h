/* Shared helpers of the command-line tools: strict number parsing, config loading, messages
 * (the options themselves: cli_opts.h). Exit codes: 0 success, 1 internal failure, 2 bad input
 * or usage. */
#ifndef RG_CLI_H
#define RG_CLI_H

#include <stdint.h>

#include "io.h"
#include "rocketgym/model.h"

#define RG_EXIT_OK 0
#define RG_EXIT_FAIL 1
#define RG_EXIT_USAGE 2

/* The progress display of long runs (train, sensitivity), on stderr: a line redrawn at most every
 * CLI_PROGRESS_TTY s on a terminal, a plain line every CLI_PROGRESS_PLAIN s otherwise. */
#define CLI_PROGRESS_TTY 0.2
#define CLI_PROGRESS_PLAIN 5.0

/* Seconds on the monotonic clock (for rates and the progress display's pacing). */
double cli_now(void);

/* Writes the progress meter of done out of total (24 characters, '#' done, '.' to do, and a
 * terminator) into buf, which holds at least CLI_METER_SIZE bytes. total <= 0 reads as 1. */
#define CLI_METER_SIZE 25
void cli_meter(char *buf, int64_t done, int64_t total);

/* Prints "tool: message" to stderr. */
void cli_error(const char *tool, const char *fmt, ...) RG_PRINTF(2, 3);

/* Every integer flag of every tool goes through cli_long or cli_u64, one parser: decimal digits
 * only, with a leading '-' for signed values; no whitespace, no '+', no base prefix, and the
 * full range checked (a value a long or uint64_t cannot hold is refused, never wrapped). */

/* Parses a whole decimal integer in [lo, hi] for option opt; on error prints and returns -1. */
int cli_long(const char *tool, const char *opt, const char *arg, long lo, long hi, long *out);

/* Parses an unsigned 64-bit integer (a seed), 0 to 2^64-1; a sign is refused. */
int cli_u64(const char *tool, const char *opt, const char *arg, uint64_t *out);

/* Parses a finite double in [lo, hi] (strtod's syntax, but no leading whitespace). */
int cli_double(const char *tool, const char *opt, const char *arg, double lo, double hi, double *out);

/* Prints v to stdout as a JSON number with 17 significant digits (it reads back bit-exactly), or
 * as null when v is not finite: inf and nan are not JSON, and every --json output parses with a
 * strict JSON parser. null means "not a finite number" (a statistic of a flight whose state
 * overflowed, for example). */
void cli_json_number(double v);

/* Prints s to stdout as a JSON string (quotes, backslashes and control characters escaped). */
void cli_json_string(const char *s);

/* Ends f (NULL allowed) after a run whose row writer returned rc != 0: RG_EIO, the writer's
 * failure, is reported as "path: write failed: reason" (ENOSPC named); anything else as "what
 * failed: rg_strerror(rc)". The temporary file is removed. Returns RG_EXIT_FAIL. */
int cli_write_failed(const char *tool, rg_ofile *f, int rc, const char *what);

/* Loads spec (a path or builtin:NAME; NULL means builtin:def). Prints the error and returns NULL. */
rg_model *cli_model(const char *tool, const char *spec, const char *def);

/* Prints "try 'tool --help'" after a usage error and returns RG_EXIT_USAGE. */
int cli_usage_error(const char *tool);

#endif
