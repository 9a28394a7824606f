/* progress.csv: rows streamed through a bounded buffer, synced at checkpoints, read back on resume. */
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "fixed6.h"
#include "jsonutil.h"
#include "progress_log.h"
#include "rocketgym/error.h"

/* Bytes buffered before a write. */
#define RG_PLOG_BUF (64u << 10)
/* Longest row: an int64, three "%.6f" doubles (up to 309 digits, sign, point, 6 decimals), a
 * "%.6g" double, the flag, the phase, separators. Rows are formatted into at least this much room. */
#define RG_PLOG_ROW_MAX (20 + 3 * (1 + 309 + 1 + 6) + 16 + 1 + 5 + 7 + 1)

static int io_fail(const rg_plog *l, int code, const char *what, char *err, size_t errlen)
{
    rg_jctx ctx = {l->path, err, errlen};
    return rg_jfail(&ctx, code, NULL, "%s: %s", what, strerror(errno));
}

void rg_plog_none(rg_plog *l) { *l = (rg_plog){.fd = -1}; }

static int open_log(rg_plog *l, const char *path, int flags, char *err, size_t errlen)
{
    rg_plog_none(l);
    l->path = strdup(path);
    l->buf = malloc(RG_PLOG_BUF);
    if (!l->path || !l->buf) {
        rg_plog_close(l);
        rg_jctx ctx = {path, err, errlen};
        return rg_jfail(&ctx, RG_ENOMEM, NULL, "out of memory");
    }
    // Never through a link, and only a regular file: the run directory is untrusted.
    struct stat st;
    l->fd = open(path, flags | O_WRONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK, 0666);
    if (l->fd < 0 || fstat(l->fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        if (l->fd >= 0)
            errno = EINVAL;
        int rc = l->fd >= 0 ? rg_jfail(&(rg_jctx){path, err, errlen}, RG_EINVAL, NULL, "not a regular file")
                            : io_fail(l, RG_EIO, "cannot open", err, errlen);
        rg_plog_close(l);
        return rc;
    }
    return RG_OK;
}

int rg_plog_create(rg_plog *l, const char *path, const char *header, char *err, size_t errlen)
{
    if (unlink(path) != 0 && errno != ENOENT) { // a new file, whatever was there (a link is not followed)
        rg_jctx ctx = {path, err, errlen};
        return rg_jfail(&ctx, RG_EIO, NULL, "cannot replace: %s", strerror(errno));
    }
    int rc = open_log(l, path, O_CREAT | O_EXCL, err, errlen);
    if (rc)
        return rc;
    size_t n = strlen(header);
    if (n + 1 > RG_PLOG_BUF)
        return RG_EINVAL;
    memcpy(l->buf, header, n);
    l->buf[n] = '\n';
    l->len = n + 1;
    l->bytes = (int64_t)l->len;
    return RG_OK;
}

int rg_plog_reopen(rg_plog *l, const char *path, int64_t bytes, char *err, size_t errlen)
{
    int rc = open_log(l, path, 0, err, errlen);
    if (rc)
        return rc;
    if (ftruncate(l->fd, (off_t)bytes) != 0 || lseek(l->fd, (off_t)bytes, SEEK_SET) < 0) {
        rc = io_fail(l, RG_EIO, "cannot cut to the checkpoint's size", err, errlen);
        rg_plog_close(l);
        return rc;
    }
    l->bytes = bytes;
    return RG_OK;
}

static int flush(rg_plog *l, char *err, size_t errlen)
{
    size_t done = 0;
    while (done < l->len) {
        ssize_t n = write(l->fd, l->buf + done, l->len - done);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0) {
            if (n == 0)
                errno = EIO;
            return io_fail(l, RG_EIO, "write failed", err, errlen);
        }
        done += (size_t)n;
    }
    l->len = 0;
    return RG_OK;
}

int rg_plog_row(rg_plog *l, const rg_prow *r, char *err, size_t errlen)
{
    if (l->fd < 0)
        return RG_OK;
    int rc;
    if (RG_PLOG_BUF - l->len < RG_PLOG_ROW_MAX && (rc = flush(l, err, errlen)))
        return rc;
    // "%" PRId64 ",%.6f,%.6f,%d,%.6f,%.6g,%s\n" without printf where it is slow: the numbers
    // through rg_fixed6 (the same bytes), the measure's text kept while it does not change (a
    // round's rows share it).
    char *const start = l->buf + l->len, *p = start, *const end = l->buf + RG_PLOG_BUF;
    int n;
    uint64_t now, was; // the same bits, not merely an equal value (0 and -0 print apart)
    memcpy(&now, &r->measure, sizeof now);
    memcpy(&was, &l->measure, sizeof was);
    if (now != was || !l->measure_len) {
        n = snprintf(l->measure_text, sizeof l->measure_text, "%.6g", r->measure);
        if (n < 0 || (size_t)n >= sizeof l->measure_text)
            goto overflow; // cannot happen: %.6g is at most 13 characters
        l->measure = r->measure;
        l->measure_len = (size_t)n;
    }
    p += rg_int64_text(p, r->episode);
    const double fixed[3] = {r->ret, r->max_alt, r->bound};
    for (int k = 0; k < 3; k++) {
        *p++ = ',';
        if ((n = rg_fixed6(p, (size_t)(end - p), fixed[k])) < 0 || n >= end - p)
            goto overflow; // cannot happen: room >= RG_PLOG_ROW_MAX
        p += n;
        if (k == 1) {
            *p++ = ',';
            p += rg_int64_text(p, r->success);
        }
    }
    const char *phase = r->phase ? "eval" : "train";
    if ((size_t)(end - p) < 1 + l->measure_len + 1 + strlen(phase) + 2)
        goto overflow;
    *p++ = ',';
    memcpy(p, l->measure_text, l->measure_len);
    p += l->measure_len;
    *p++ = ',';
    memcpy(p, phase, strlen(phase));
    p += strlen(phase);
    *p++ = '\n';
    l->len += (size_t)(p - start);
    l->bytes += p - start;
    return RG_OK;
overflow:;
    rg_jctx ctx = {l->path, err, errlen};
    return rg_jfail(&ctx, RG_ELIMIT, NULL, "a row does not fit its buffer");
}

int rg_plog_sync(rg_plog *l, char *err, size_t errlen)
{
    if (l->fd < 0)
        return RG_OK;
    int rc = flush(l, err, errlen);
    if (rc)
        return rc;
    if (fsync(l->fd) != 0)
        return io_fail(l, RG_EIO, "sync failed", err, errlen);
    // Rows written to a file that was removed or replaced under the run are lost, and the
    // checkpoint about to count them would not resume: stop here, saying so.
    struct stat now, named;
    if (fstat(l->fd, &now) != 0)
        return io_fail(l, RG_EIO, "cannot check", err, errlen);
    if (now.st_nlink == 0 || lstat(l->path, &named) != 0 || named.st_dev != now.st_dev || named.st_ino != now.st_ino)
        return rg_jfail(&(rg_jctx){l->path, err, errlen}, RG_EIO, NULL,
                        "was removed or replaced during the run: its rows are lost, and the run cannot go on");
    return RG_OK;
}

void rg_plog_close(rg_plog *l)
{
    if (l->fd >= 0)
        close(l->fd);
    free(l->path);
    free(l->buf);
    rg_plog_none(l);
}

/* Parses one row's text (without its newline) as row number k. Returns 0 or -1. */
static int parse_row(char *line, int64_t k, rg_prow *r)
{
    char *field[7], *p = line, *end;
    for (int i = 0; i < 7; i++) {
        field[i] = p;
        char *comma = strchr(p, ',');
        if ((i < 6) != (comma != NULL))
            return -1;
        if (comma) {
            *comma = '\0';
            p = comma + 1;
        }
    }
    errno = 0;
    long long ep = strtoll(field[0], &end, 10);
    if (*end || errno || !*field[0] || ep != k)
        return -1;
    r->episode = ep;
    double *num[] = {&r->ret, &r->max_alt, NULL, &r->bound, &r->measure};
    for (int i = 1; i < 6; i++) {
        if (i == 3)
            continue;
        if (!*field[i] || field[i][0] == ' ')
            return -1;
        *num[i - 1] = strtod(field[i], &end);
        if (*end)
            return -1;
    }
    if (strcmp(field[3], "0") != 0 && strcmp(field[3], "1") != 0)
        return -1;
    r->success = field[3][0] == '1';
    if (strcmp(field[6], "train") != 0 && strcmp(field[6], "eval") != 0)
        return -1;
    r->phase = field[6][0] == 'e';
    return 0;
}

int rg_plog_scan(const char *path, const char *header, int64_t rows, int64_t bytes,
                 void (*row)(void *user, const rg_prow *r), void *user, char *err, size_t errlen)
{
    rg_jctx ctx = {path, err, errlen};
    struct stat st;
    int fd = open(path, O_RDONLY | O_CLOEXEC | O_NONBLOCK); // a FIFO must not block the resume
    if (fd < 0)
        return rg_jfail(&ctx, RG_EIO, NULL, "cannot open: %s", strerror(errno));
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        close(fd);
        return rg_jfail(&ctx, RG_EPARSE, NULL, "not a regular file");
    }
    FILE *f = fdopen(fd, "r");
    if (!f) {
        close(fd);
        return rg_jfail(&ctx, RG_ENOMEM, NULL, "out of memory");
    }
    char *line = NULL;
    size_t cap = 0;
    int64_t offset = 0;
    int rc = RG_OK;
    ssize_t n = getline(&line, &cap, f);
    if (n <= 0 || line[n - 1] != '\n' || (size_t)(n - 1) != strlen(header) || strncmp(line, header, (size_t)n - 1) != 0)
        rc = rg_jfail(&ctx, RG_EPARSE, NULL, "line 1: expected the header '%s'", header);
    offset = n > 0 ? n : 0;
    for (int64_t k = 1; !rc && k <= rows; k++) {
        n = getline(&line, &cap, f);
        rg_prow r;
        if (n <= 0 || line[n - 1] != '\n' || (line[n - 1] = '\0', (size_t)(n - 1) != strlen(line)) ||
            offset + n > bytes || parse_row(line, k, &r)) {
            rc = rg_jfail(&ctx, RG_EPARSE, NULL,
                          "line %" PRId64 ": missing or malformed row (the checkpoint has %" PRId64 " rows in %" PRId64
                          " bytes)",
                          k + 1, rows, bytes);
            break;
        }
        offset += n;
        row(user, &r);
    }
    if (!rc && offset != bytes)
        rc = rg_jfail(&ctx, RG_EPARSE, NULL, "%" PRId64 " rows end at byte %" PRId64 ", the checkpoint says %" PRId64,
                      rows, offset, bytes);
    if (!rc && ferror(f))
        rc = rg_jfail(&ctx, RG_EIO, NULL, "read failed: %s", strerror(errno));
    free(line);
    fclose(f);
    return rc;
}
