/* Internal (not exported): parameter sets read from a CSV file (the sensitivity tool's --rows,
 * e.g. the paper's table, section III.D) and their objective. */
#ifndef RG_SENS_ROWS_H
#define RG_SENS_ROWS_H

#include <stddef.h>

#include "rocketgym/analysis.h"

/* Most rows of a --rows file. */
#define RG_MAX_ROWS 10000000L

/* Parameter sets read from a CSV file, and their objective. */
typedef struct rg_sens_rows {
    long n;                        // rows
    double (*v)[RG_SENS_NPARAM];   // m (kg), h (m), F_mld (N), F_lat (N) per row (owned)
    double *y;                     // max heights (m) once evaluated (owned)
} rg_sens_rows;

/* Loads a CSV whose header names the columns m, h, F_mld, F_lat (any order; other columns are
 * ignored). Errors name the file, line and column. On success free *out with rg_sens_rows_free.
 * Returns 0, RG_EIO, RG_EPARSE, RG_ECONFIG, RG_ELIMIT or RG_ENOMEM. */
int rg_sens_rows_load(const char *path, rg_sens_rows *out, char *err, size_t errlen);

/* Evaluates rg_sens_max_height for every row into rows->y. Returns 0, RG_ENOMEM or RG_ETHREAD. */
int rg_sens_rows_eval(const rg_sens *s, rg_sens_rows *rows, int threads);

/* Writes the rows as CSV m,h,F_mld,F_lat,max_height to path atomically. */
int rg_sens_rows_write(const rg_sens_rows *rows, const char *path, char *err, size_t errlen);

/* Frees what rows owns and zeroes it; NULL is allowed. */
void rg_sens_rows_free(rg_sens_rows *rows);

#endif
