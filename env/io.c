#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include "rocketgym/error.h"
#include "io.h"

/* Bytes buffered before a write(2). */
#define RG_OFILE_BUF (64u << 10)

struct rg_ofile {
    char *path;
    char *tmp;
    int fd;
    gzFile gz; // NULL when plain
    int failed;
    size_t used;
    char buf[RG_OFILE_BUF];
};

static int fail(char *err, size_t errlen, int code, const char *path, const char *what, int e)
{
    if (err && errlen)
        snprintf(err, errlen, "%s: %s%s%s", path, what, e ? ": " : "", e ? strerror(e) : "");
    return code;
}

static int ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), k = strlen(suffix);
    return n >= k && strcmp(s + n - k, suffix) == 0;
}

int rg_ofile_open(const char *path, int gzip, rg_ofile **out, char *err, size_t errlen)
{
    *out = NULL;
    if (!path || !*path)
        return fail(err, errlen, RG_EINVAL, "<output>", "no output path", 0);
    struct stat st;
    if (stat(path, &st) == 0 && S_ISDIR(st.st_mode))
        return fail(err, errlen, RG_EIO, path, "is a directory", 0);
    rg_ofile *f = malloc(sizeof *f);
    if (f)
        memset(f, 0, offsetof(rg_ofile, buf));
    size_t n = strlen(path);
    if (!f || !(f->path = strdup(path)) || !(f->tmp = malloc(n + 16))) {
        if (f) {
            free(f->path);
            free(f);
        }
        return fail(err, errlen, RG_ENOMEM, path, "out of memory", 0);
    }
    snprintf(f->tmp, n + 16, "%s.tmp.XXXXXX", path);
    f->fd = mkstemp(f->tmp);
    if (f->fd < 0) {
        int e = errno;
        free(f->tmp);
        free(f->path);
        free(f);
        return fail(err, errlen, RG_EIO, path, "cannot create", e);
    }
    fchmod(f->fd, 0644);
    if (gzip < 0)
        gzip = ends_with(path, ".gz");
    if (gzip) {
        int fd2 = dup(f->fd);
        f->gz = fd2 >= 0 ? gzdopen(fd2, "wb6") : NULL;
        if (!f->gz) {
            if (fd2 >= 0)
                close(fd2);
            rg_ofile_abort(f);
            return fail(err, errlen, RG_EIO, path, "cannot start gzip stream", 0);
        }
    }
    *out = f;
    return RG_OK;
}

/* Writes len bytes straight to the file or the gzip stream. */
static int write_out(rg_ofile *f, const void *data, size_t len)
{
    const char *p = data;
    while (len > 0) {
        if (f->gz) {
            unsigned chunk = len > (1u << 30) ? (1u << 30) : (unsigned)len;
            int w = gzwrite(f->gz, p, chunk);
            if (w <= 0) {
                f->failed = EIO;
                return RG_EIO;
            }
            p += w;
            len -= (size_t)w;
        } else {
            ssize_t w = write(f->fd, p, len);
            if (w < 0 && errno == EINTR)
                continue;
            if (w <= 0) {
                f->failed = w < 0 ? errno : EIO;
                return RG_EIO;
            }
            p += w;
            len -= (size_t)w;
        }
    }
    return RG_OK;
}

static int flush_buf(rg_ofile *f)
{
    int rc = f->used ? write_out(f, f->buf, f->used) : RG_OK;
    f->used = 0;
    return rc;
}

int rg_ofile_write(rg_ofile *f, const void *data, size_t len)
{
    if (f->failed)
        return RG_EIO;
    if (f->used + len > sizeof f->buf && flush_buf(f))
        return RG_EIO;
    if (len > sizeof f->buf)
        return write_out(f, data, len);
    memcpy(f->buf + f->used, data, len);
    f->used += len;
    return RG_OK;
}

int rg_ofile_printf(rg_ofile *f, const char *fmt, ...)
{
    char small[1024];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(small, sizeof small, fmt, ap);
    va_end(ap);
    if (n < 0)
        return RG_EIO;
    if ((size_t)n < sizeof small)
        return rg_ofile_write(f, small, (size_t)n);
    char *big = malloc((size_t)n + 1);
    if (!big)
        return RG_ENOMEM;
    va_start(ap, fmt);
    vsnprintf(big, (size_t)n + 1, fmt, ap);
    va_end(ap);
    int rc = rg_ofile_write(f, big, (size_t)n);
    free(big);
    return rc;
}

static void free_file(rg_ofile *f)
{
    free(f->tmp);
    free(f->path);
    free(f);
}

void rg_ofile_abort(rg_ofile *f)
{
    if (!f)
        return;
    if (f->gz)
        gzclose(f->gz);
    if (f->fd >= 0)
        close(f->fd);
    unlink(f->tmp);
    free_file(f);
}

/* Syncs the directory holding path, so the rename itself is durable. */
static void sync_dir(const char *path)
{
    char *dir = strdup(path);
    if (!dir)
        return;
    char *slash = strrchr(dir, '/');
    const char *d = ".";
    if (slash) {
        *slash = '\0';
        d = *dir ? dir : "/";
    }
    int fd = open(d, O_RDONLY | O_DIRECTORY);
    if (fd >= 0) {
        fsync(fd);
        close(fd);
    }
    free(dir);
}

int rg_ofile_commit(rg_ofile *f, char *err, size_t errlen)
{
    flush_buf(f);
    int e = f->failed;
    if (f->gz) {
        if (gzclose(f->gz) != Z_OK && !e)
            e = EIO;
        f->gz = NULL;
    }
    if (!e && fsync(f->fd) != 0)
        e = errno;
    if (close(f->fd) != 0 && !e)
        e = errno;
    f->fd = -1;
    if (!e && rename(f->tmp, f->path) != 0)
        e = errno;
    if (e) {
        int rc = fail(err, errlen, RG_EIO, f->path, "write failed", e);
        unlink(f->tmp);
        free_file(f);
        return rc;
    }
    sync_dir(f->path);
    free_file(f);
    return RG_OK;
}

void rg_ofile_clean(const char *path)
{
    char *dir = strdup(path);
    if (!dir)
        return;
    char *slash = strrchr(dir, '/');
    const char *base = slash ? slash + 1 : path, *d = ".";
    if (slash) {
        *slash = '\0';
        d = *dir ? dir : "/";
    }
    size_t n = strlen(base);
    DIR *dh = opendir(d);
    struct dirent *e;
    while (dh && (e = readdir(dh))) {
        // Exactly what rg_ofile_open's mkstemp template makes: base ".tmp." and six characters.
        if (strncmp(e->d_name, base, n) != 0 || strncmp(e->d_name + n, ".tmp.", 5) != 0 || strlen(e->d_name + n + 5) != 6)
            continue;
        char full[4096];
        if (snprintf(full, sizeof full, "%s/%s", d, e->d_name) < (int)sizeof full)
            unlink(full);
    }
    if (dh)
        closedir(dh);
    free(dir);
}

int rg_write_file_atomic(const char *path, const void *data, size_t len, char *err, size_t errlen)
{
    rg_ofile *f;
    int rc = rg_ofile_open(path, 0, &f, err, errlen);
    if (rc)
        return rc;
    rg_ofile_write(f, data, len);
    return rg_ofile_commit(f, err, errlen);
}

int rg_mkdirs(const char *path, char *err, size_t errlen)
{
    char *buf = strdup(path);
    if (!buf)
        return fail(err, errlen, RG_ENOMEM, path, "out of memory", 0);
    for (char *p = buf + 1;; p++) {
        if (*p == '/' || *p == '\0') {
            char c = *p;
            *p = '\0';
            struct stat st;
            if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
                int e = errno;
                free(buf);
                return fail(err, errlen, RG_EIO, path, "cannot create directory", e);
            }
            if (stat(buf, &st) != 0 || !S_ISDIR(st.st_mode)) {
                free(buf);
                return fail(err, errlen, RG_EIO, path, "is not a directory", ENOTDIR);
            }
            *p = c;
            if (c == '\0')
                break;
        }
    }
    free(buf);
    // A directory we cannot write into is caught here rather than after the work is done.
    if (access(path, W_OK) != 0)
        return fail(err, errlen, RG_EIO, path, "directory is not writable", errno);
    return RG_OK;
}
