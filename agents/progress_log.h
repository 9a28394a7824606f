/* Internal: progress.csv, one row per episode, streamed: rows are appended as they come, through
 * a buffer of bounded size, and a checkpoint syncs the file and records how many of its bytes are
 * valid. Resume reads the rows back (validating each) and cuts the file to that size. */
#ifndef RG_PROGRESS_LOG_H
#define RG_PROGRESS_LOG_H

#include <stddef.h>
#include <stdint.h>

/* One row. */
typedef struct rg_prow {
    int64_t episode; // 1-based count of episodes used when this one ended (the row's number)
    double ret;      // return
    double max_alt;  // m
    double bound;    // m
    double measure;  // the agent's progress measure (its column name is in the header)
    int success;     // 1 when not failed
    int phase;       // 0 training rollout, 1 evaluation
} rg_prow;

typedef struct rg_plog {
    int fd; // -1: rows are not written (closed, or a process that writes no files)
    char *path;
    char *buf; // rows not yet written
    size_t len;
    int64_t bytes;  // size of the file with the buffered rows
    double measure; // the last row's measure, and its text (measure_len 0: none yet)
    char measure_text[32];
    size_t measure_len;
} rg_plog;

/* A log that writes nothing (fd -1). */
void rg_plog_none(rg_plog *l);

/* Creates (or truncates) path and buffers header + "\n". Returns 0 or RG_EIO/RG_ENOMEM with a
 * message naming the file in err. */
int rg_plog_create(rg_plog *l, const char *path, const char *header, char *err, size_t errlen);

/* Reopens path for appending after its first `bytes` bytes (what follows is cut off). */
int rg_plog_reopen(rg_plog *l, const char *path, int64_t bytes, char *err, size_t errlen);

/* Appends one row (formatting cannot overflow: any finite or non-finite double fits). */
int rg_plog_row(rg_plog *l, const rg_prow *r, char *err, size_t errlen);

/* Writes the buffered rows and syncs the file: l->bytes are then on disk. A file no longer at its
 * path (removed or replaced under the writer) is RG_EIO, "FILE: was removed or replaced ...". */
int rg_plog_sync(rg_plog *l, char *err, size_t errlen);

/* Closes the file (without syncing) and frees the buffers. */
void rg_plog_close(rg_plog *l);

/* Reads the first `rows` rows of path after a header line equal to header, checking each (row k
 * has episode k, success 0 or 1, phase train or eval, numbers whole) and that they end at byte
 * `bytes`; calls row(user, r) for each. Returns 0 or RG_EPARSE/RG_EIO with "FILE: line N: ..."
 * in err. */
int rg_plog_scan(const char *path, const char *header, int64_t rows, int64_t bytes,
                 void (*row)(void *user, const rg_prow *r), void *user, char *err, size_t errlen);

#endif
