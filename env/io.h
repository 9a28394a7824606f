/* Internal (not exported): durable output files, written to a temporary file in the same
 * directory, flushed, synced, then renamed over the target, so a reader sees the old file, the new
 * one, or nothing: never half. */
#ifndef RG_IO_H
#define RG_IO_H

#include <stddef.h>

#include "rocketgym/export.h"

typedef struct rg_ofile rg_ofile;

/* Opens a temporary file beside path. gzip: 1 compresses with zlib, 0 does not, -1 decides by a
 * ".gz" suffix. On success *out must be finished with rg_ofile_commit or rg_ofile_abort. */
int rg_ofile_open(const char *path, int gzip, rg_ofile **out, char *err, size_t errlen);

/* Writes len bytes. Returns 0 or RG_EIO (the error is reported again by commit). */
int rg_ofile_write(rg_ofile *f, const void *data, size_t len);

/* Writes formatted text. Returns 0 or RG_EIO. */
int rg_ofile_printf(rg_ofile *f, const char *fmt, ...) RG_PRINTF(2, 3);

/* Flushes, syncs and renames the file into place, then frees f. On failure the temporary file is
 * removed, the target is untouched, and a message naming the path goes into err. */
int rg_ofile_commit(rg_ofile *f, char *err, size_t errlen);

/* Removes the temporary file and frees f; NULL is allowed. */
void rg_ofile_abort(rg_ofile *f);

/* Removes the temporary files a killed writer of path left behind ("path.tmp.XXXXXX"). */
void rg_ofile_clean(const char *path);

/* Writes data to path atomically in one call (no compression). */
int rg_write_file_atomic(const char *path, const void *data, size_t len, char *err, size_t errlen);

/* Creates directory path and its missing parents (mode 0777 less umask). Returns 0 or RG_EIO with
 * a message in err. */
int rg_mkdirs(const char *path, char *err, size_t errlen);

#endif
