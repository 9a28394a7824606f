/* Internal: buffered formatted output into an rg_ofile (one write per 64 KiB, not per field). */
#ifndef RG_BUFOUT_H
#define RG_BUFOUT_H

#include <stddef.h>

#include "io.h"
#include "rocketgym/export.h"

typedef struct rg_bufout {
    rg_ofile *f;
    const char *path; // the caller's, for messages
    int rc;           // first error
    size_t len;       // bytes in buf
    char buf[65536];
} rg_bufout;

/* Appends formatted text; errors are kept in b->rc. */
void rg_bprintf(rg_bufout *b, const char *fmt, ...) RG_PRINTF(2, 3);

/* Writes what is buffered; returns b->rc. */
int rg_bflush(rg_bufout *b);

/* Opens path (gzip by ".gz" suffix) into a heap-allocated writer. Returns 0 or the open error. */
int rg_bopen(const char *path, rg_bufout **out, char *err, size_t errlen);

/* Flushes and commits (or, after an error, aborts) and frees b. Returns 0 or an error naming path. */
int rg_bcommit(rg_bufout *b, char *err, size_t errlen);

/* Aborts and frees b; NULL is allowed. */
void rg_babort(rg_bufout *b);

#endif
