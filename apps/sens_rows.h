/* The sensitivity tool's --rows: parameter sets read from a CSV file (e.g. the paper's table,
 * section III.D), their max heights, and the CSV they are written back as. */
#ifndef RG_SENS_ROWS_H
#define RG_SENS_ROWS_H

#include <stddef.h>
#include <stdint.h>

#include "rocketgym/analysis.h"

/* Most rows of a rows file. */
#define RG_MAX_ROWS INT64_C(10000000)

/* Parameter sets and their objective. */
typedef struct rg_sens_rows {
    int64_t n;                   // rows
    double (*v)[RG_SENS_NPARAM]; // m (kg), h (m), F_mld (N), F_lat (N) per row (owned)
    double *y;                   // max heights (m), zero until evaluated (owned)
} rg_sens_rows;

/* Loads a CSV whose header names the columns m, h, F_mld, F_lat (any order; other columns are
 * ignored). Errors name the file, line and column. On success free *out with rg_sens_rows_free;
 * on failure *out owns nothing. Returns 0, RG_EIO, RG_EPARSE, RG_ECONFIG, RG_ELIMIT or RG_ENOMEM. */
int rg_sens_rows_load(const char *path, rg_sens_rows *out, char *err, size_t errlen);

/* Evaluates rg_sens_max_height of s for every row of a loaded rows into rows->y, on threads
 * threads. Returns 0, RG_EINVAL (NULL s, or rows not loaded), RG_ENOMEM or RG_ETHREAD. */
int rg_sens_rows_eval(const rg_sens *s, rg_sens_rows *rows, int threads);

/* Writes the rows as CSV m,h,F_mld,F_lat,max_height to path atomically. Returns 0, RG_EINVAL
 * (rows not loaded), or RG_ELIMIT, RG_EIO or RG_ENOMEM with a message naming path in err. */
int rg_sens_rows_write(const rg_sens_rows *rows, const char *path, char *err, size_t errlen);

/* Frees what rows owns and zeroes it; NULL is allowed. */
void rg_sens_rows_free(rg_sens_rows *rows);

#endif
