/* progress.csv: rows streamed through a bounded buffer, synced at checkpoints, read back on resume. */
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "jsonutil.h"
#include "progress_log.h"
#include "rocketgym/error.h"

/* Bytes buffered before a write. */
#define RG_PLOG_BUF (64u << 10)
/* Longest row: an int64, three "%.6f" doubles, a "%.6g" double (under 32 bytes), the flag, the
 * phase, separators. Rows are formatted into at least this much room. */
#define RG_PLOG_ROW_MAX (20 + 3 * RG_PLOG_NUM_MAX + 32 + 1 + 5 + 7 + 1)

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

/* Writes v in decimal at p; returns the end. */
static char *put_u64(char *p, uint64_t v)
{
    char digits[20];
    int k = 0;
    do
        digits[k++] = (char)('0' + v % 10);
    while ((v /= 10) != 0);
    while (k)
        *p++ = digits[--k];
    return p;
}

/* Writes v in decimal at p ("%" PRId64, "%d"); returns the end. */
static char *put_i64(char *p, int64_t v)
{
    if (v < 0)
        *p++ = '-';
    return put_u64(p, v < 0 ? 0 - (uint64_t)v : (uint64_t)v);
}

char *rg_plog_fixed6(char *p, double x)
{
#ifdef __SIZEOF_INT128__
    __extension__ typedef unsigned __int128 u128;
    uint64_t bits;
    memcpy(&bits, &x, sizeof bits);
    const int bexp = (int)(bits >> 52 & 0x7ff);
    if (bexp < 1023 + 43) { // finite and |x| < 2^43: x 10^6 rounds to an integer below 2^63
        const uint64_t mant = bits & ((1ULL << 52) - 1), m = bexp ? mant | 1ULL << 52 : mant;
        const int shift = 1075 - (bexp ? bexp : 1); // x = m 2^-shift, shift >= 10
        uint64_t q = 0;
        if (shift < 128) { // else x 10^6 < 2^(53 + 20 - 128): rounds to 0
            const u128 n = (u128)m * 1000000u, whole = n >> shift, rem = n - (whole << shift),
                       half = (u128)1 << (shift - 1);
            q = (uint64_t)whole + (rem > half || (rem == half && (whole & 1))); // to nearest, ties to even
        }
        if (bits >> 63)
            *p++ = '-';
        p = put_u64(p, q / 1000000);
        *p++ = '.';
        uint64_t frac = q % 1000000;
        for (int k = 5; k >= 0; k--, frac /= 10)
            p[k] = (char)('0' + frac % 10);
        return p + 6;
    }
#endif
    return p + snprintf(p, RG_PLOG_NUM_MAX, "%.6f", x);
}

int rg_plog_row(rg_plog *l, const rg_prow *r, char *err, size_t errlen)
{
    if (l->fd < 0)
        return RG_OK;
    int rc;
    if (RG_PLOG_BUF - l->len < RG_PLOG_ROW_MAX && (rc = flush(l, err, errlen)))
        return rc;
    if (!l->measure_len || memcmp(&l->measure, &r->measure, sizeof r->measure) != 0) {
        int n = snprintf(l->measure_text, sizeof l->measure_text, "%.6g", r->measure);
        if (n < 0 || (size_t)n >= sizeof l->measure_text) { // cannot happen: "%.6g" is under 14 bytes
            rg_jctx ctx = {l->path, err, errlen};
            return rg_jfail(&ctx, RG_ELIMIT, NULL, "a row does not fit its buffer");
        }
        l->measure = r->measure;
        l->measure_len = (size_t)n;
    }
    // "%" PRId64 ",%.6f,%.6f,%d,%.6f,%.6g,%s\n": episode, return, max altitude, success, bound,
    // measure, phase (snprintf's text, written faster).
    char *const start = l->buf + l->len;
    char *p = start;
    p = put_i64(p, r->episode);
    *p++ = ',';
    p = rg_plog_fixed6(p, r->ret);
    *p++ = ',';
    p = rg_plog_fixed6(p, r->max_alt);
    *p++ = ',';
    p = put_i64(p, r->success);
    *p++ = ',';
    p = rg_plog_fixed6(p, r->bound);
    *p++ = ',';
    memcpy(p, l->measure_text, l->measure_len);
    p += l->measure_len;
    const char *phase = r->phase ? ",eval\n" : ",train\n";
    const size_t plen = strlen(phase);
    memcpy(p, phase, plen);
    p += plen;
    const size_t n = (size_t)(p - start);
    l->len += n;
    l->bytes += (int64_t)n;
    return RG_OK;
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
