/* Internal (not exported): durable output files. What is written depends on what the path names now:
 *   - nothing, or a regular file: a temporary file "NAME.tmp.XXXXXX" in the same directory is
 *     written, flushed, synced, then renamed over it, so a reader sees the old file, the new one,
 *     or nothing: never half;
 *   - a symbolic link: its target, resolved (realpath), is written by these same rules; the link
 *     stays a link. A link to nothing (dangling, or a loop) is refused;
 *   - a device, a FIFO or any other non-regular file: written directly, in place, as every Unix
 *     tool does (--out /dev/null discards, /dev/full fails with ENOSPC): never replaced by a
 *     regular file, and no temporary file is made beside it (not in /dev);
 *   - a directory: refused.
 * Every failure names the path and the system's reason (strerror). */
#ifndef RG_IO_H
#define RG_IO_H

#include <stddef.h>

#include "rocketgym/export.h"

typedef struct rg_ofile rg_ofile;

/* Checks, before anything is created, that path fits the system's limits: at most PATH_MAX - 1
 * bytes and every name at most NAME_MAX bytes. file NULL: path is a directory to create. Else
 * path followed by file (e.g. "/summary.json", or "") is a file to write, checked with its
 * temporary file's ".tmp.XXXXXX". Returns 0, RG_EINVAL (empty path) or RG_ELIMIT, with
 * "path: what is wrong" in err. rg_ofile_open and rg_mkdirs call it themselves. */
int rg_path_check(const char *path, const char *file, char *err, size_t errlen);

/* Opens path for writing as described above (a temporary file beside it, or the file itself). gzip: 1 compresses with
 * zlib, 0 does not, -1 decides by a
 * ".gz" suffix. On success *out must be finished with rg_ofile_commit or rg_ofile_abort. */
int rg_ofile_open(const char *path, int gzip, rg_ofile **out, char *err, size_t errlen);

/* The temporary file f writes until its commit ("NAME.tmp.XXXXXX"), or NULL when f writes its
 * target directly: what a caller must remove should it end before the commit or abort (a tool's
 * signal handler). */
const char *rg_ofile_temp(const rg_ofile *f);

/* Writes len bytes. Returns 0 or RG_EIO (the error is reported again by commit). */
int rg_ofile_write(rg_ofile *f, const void *data, size_t len);

/* Writes formatted text. Returns 0 or RG_EIO. */
int rg_ofile_printf(rg_ofile *f, const char *fmt, ...) RG_PRINTF(2, 3);

/* Flushes, syncs and renames the file into place, then frees f. On failure the temporary file is
 * removed, the target is untouched, and "path: write failed: reason" goes into err (ENOSPC is
 * "No space left on device"). Then the directory is synced, so the rename lasts a crash: a
 * failed sync is RG_EIO, "path: written, but its directory could not be synced: reason" (the new
 * file is in place). Written directly: flushes and closes (a device that cannot sync is not an
 * error). */
int rg_ofile_commit(rg_ofile *f, char *err, size_t errlen);

/* Marks f failed with the errno value e (0: EIO) unless it already failed; its commit then
 * fails with "path: write failed: strerror(e)". For writers that fail before reaching f. */
void rg_ofile_fail(rg_ofile *f, int e);

/* Returns the errno value that failed f's writes (a full disk: ENOSPC), or 0 while none has. */
int rg_ofile_errno(const rg_ofile *f);

/* Removes the temporary file and frees f; NULL is allowed. Written directly, what was written
 * stays written. */
void rg_ofile_abort(rg_ofile *f);

/* Removes the temporary files a killed writer of path left behind ("path.tmp.XXXXXX"). */
void rg_ofile_clean(const char *path);

/* Writes data to path atomically in one call (no compression). */
int rg_write_file_atomic(const char *path, const void *data, size_t len, char *err, size_t errlen);

/* Creates directory path and its missing parents (mode 0777 less umask). Returns 0 or RG_EIO with
 * a message in err. */
int rg_mkdirs(const char *path, char *err, size_t errlen);

#endif
