/* realpath (POSIX, but under the XSI option): resolving a symbolic link to write its target. */
#define _XOPEN_SOURCE 700
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include "io.h"
#include "jsonutil.h"
#include "rocketgym/error.h"

/* Length of the temporary file's suffix, ".tmp.XXXXXX". */
#define RG_TMP_SUFFIX_LEN 11

/* Bytes buffered before a write(2). */
#define RG_OFILE_BUF (64u << 10)

struct rg_ofile {
    char *name; // the caller's path, for messages
    char *path; // the file written: the target of a symbolic link, when name is one
    char *tmp;  // NULL when written directly (a device, a FIFO: nothing to rename)
    int fd;
    gzFile gz; // NULL when plain
    int failed;
    size_t used;
    char buf[RG_OFILE_BUF];
};

/* Writes "path: " and the formatted reason into err (path shown by rg_msg_path, so the reason
 * always fits an RG_ERRLEN buffer); returns code. */
static int failf(char *err, size_t errlen, int code, const char *path, const char *fmt, ...) RG_PRINTF(5, 6);
static int failf(char *err, size_t errlen, int code, const char *path, const char *fmt, ...)
{
    char shown[RG_MSG_PATH_MAX + 4], prefix[RG_MSG_PATH_MAX + 8];
    snprintf(prefix, sizeof prefix, "%s: ", rg_msg_path(shown, sizeof shown, path));
    va_list ap;
    va_start(ap, fmt);
    rg_vmsgf(err, errlen, code, prefix, fmt, ap);
    va_end(ap);
    return code;
}

static int fail(char *err, size_t errlen, int code, const char *path, const char *what, int e)
{
    return failf(err, errlen, code, path, "%s%s%s", what, e ? ": " : "", e ? strerror(e) : "");
}

static int ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), k = strlen(suffix);
    return n >= k && strcmp(s + n - k, suffix) == 0;
}

int rg_path_check(const char *path, const char *file, char *err, size_t errlen)
{
    if (!path || !*path)
        return fail(err, errlen, RG_EINVAL, "<output>", "no output path", 0);
    // A file is written through "NAME.tmp.XXXXXX" beside it; a directory is made as it is.
    size_t extra = file ? RG_TMP_SUFFIX_LEN : 0, plen = strlen(path), flen = file ? strlen(file) : 0;
    if (plen + flen + extra > PATH_MAX - 1)
        return failf(err, errlen, RG_ELIMIT, path,
                     "path too long: %zu bytes%s%s%s, over the system's limit of %d (PATH_MAX)", plen + flen + extra,
                     file ? " with " : "", file && *file ? file : "",
                     file ? (*file ? " and its temporary name" : "its temporary name") : "", PATH_MAX - 1);
    for (size_t i = 0, n; i < plen + flen; i += n + 1) {
        n = 0; // the component at i of path followed by file
        while (i + n < plen + flen && (i + n < plen ? path[i + n] : file[i + n - plen]) != '/')
            n++;
        size_t len = n + (i + n == plen + flen ? extra : 0);
        if (len > NAME_MAX)
            return failf(err, errlen, RG_ELIMIT, path,
                         "a name in the path is too long: %zu bytes%s, over the system's limit of %d (NAME_MAX)", len,
                         extra && i + n == plen + flen ? " with its temporary file's suffix" : "", NAME_MAX);
    }
    return RG_OK;
}

/* Opens the existing non-regular file path (a device, a FIFO) to be written directly. */
static int open_direct(rg_ofile *f, char *err, size_t errlen)
{
    f->fd = open(f->path, O_WRONLY | O_NOCTTY | O_CLOEXEC);
    if (f->fd < 0)
        return fail(err, errlen, RG_EIO, f->name, "cannot open", errno);
    return RG_OK;
}

/* Creates the temporary file beside f->path, to be renamed over it at commit. */
static int open_temporary(rg_ofile *f, char *err, size_t errlen)
{
    size_t n = strlen(f->path) + RG_TMP_SUFFIX_LEN + 1;
    if (!(f->tmp = malloc(n)))
        return fail(err, errlen, RG_ENOMEM, f->name, "out of memory", 0);
    snprintf(f->tmp, n, "%s.tmp.XXXXXX", f->path);
    f->fd = mkstemp(f->tmp);
    if (f->fd < 0) {
        int e = errno;
        free(f->tmp);
        f->tmp = NULL;
        return fail(err, errlen, RG_EIO, f->name, "cannot create", e);
    }
    fchmod(f->fd, 0644);
    return RG_OK;
}

/* Decides how path is written (see io.h): sets f->path to what is written and opens it. */
static int open_target(rg_ofile *f, const char *path, char *err, size_t errlen)
{
    struct stat st;
    if (lstat(path, &st) != 0) {
        if (errno != ENOENT)
            return fail(err, errlen, RG_EIO, path, "cannot create", errno);
        return (f->path = strdup(path)) ? open_temporary(f, err, errlen)
                                        : fail(err, errlen, RG_ENOMEM, path, "out of memory", 0);
    }
    if (S_ISLNK(st.st_mode)) { // write through the link: its target is what the user means
        if (!(f->path = realpath(path, NULL)))
            return fail(err, errlen, RG_EIO, path, "symbolic link to nothing that can be written", errno);
        if (stat(f->path, &st) != 0)
            return fail(err, errlen, RG_EIO, path, "cannot create", errno);
    } else if (!(f->path = strdup(path))) {
        return fail(err, errlen, RG_ENOMEM, path, "out of memory", 0);
    }
    if (S_ISDIR(st.st_mode))
        return fail(err, errlen, RG_EIO, path, "is a directory", 0);
    return S_ISREG(st.st_mode) ? open_temporary(f, err, errlen) : open_direct(f, err, errlen);
}

int rg_ofile_open(const char *path, int gzip, rg_ofile **out, char *err, size_t errlen)
{
    *out = NULL;
    int rc = rg_path_check(path, "", err, errlen);
    if (rc)
        return rc;
    rg_ofile *f = malloc(sizeof *f);
    if (!f)
        return fail(err, errlen, RG_ENOMEM, path, "out of memory", 0);
    memset(f, 0, offsetof(rg_ofile, buf));
    f->fd = -1;
    if (!(f->name = strdup(path)))
        rc = fail(err, errlen, RG_ENOMEM, path, "out of memory", 0);
    else
        rc = open_target(f, path, err, errlen);
    if (rc) {
        free(f->path);
        free(f->name);
        free(f);
        return rc;
    }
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

const char *rg_ofile_temp(const rg_ofile *f) { return f->tmp; }

void rg_ofile_fail(rg_ofile *f, int e)
{
    if (f && !f->failed)
        f->failed = e ? e : EIO;
}

/* The reason of zlib's last failure on f: errno when it was the system's, else EIO. */
static int gz_errno(rg_ofile *f, int saved)
{
    int zerr = Z_OK;
    gzerror(f->gz, &zerr);
    return zerr == Z_ERRNO && saved ? saved : EIO;
}

/* Writes len bytes straight to the file or the gzip stream. */
static int write_out(rg_ofile *f, const void *data, size_t len)
{
    const char *p = data;
    while (len > 0) {
        if (f->gz) {
            unsigned chunk = len > (1u << 30) ? (1u << 30) : (unsigned)len;
            errno = 0;
            int w = gzwrite(f->gz, p, chunk);
            if (w <= 0) {
                f->failed = gz_errno(f, errno);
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
    if (n < 0) {
        rg_ofile_fail(f, errno);
        return RG_EIO;
    }
    if ((size_t)n < sizeof small)
        return rg_ofile_write(f, small, (size_t)n);
    char *big = malloc((size_t)n + 1);
    if (!big) {
        rg_ofile_fail(f, ENOMEM);
        return RG_ENOMEM;
    }
    va_start(ap, fmt);
    vsnprintf(big, (size_t)n + 1, fmt, ap);
    va_end(ap);
    int rc = rg_ofile_write(f, big, (size_t)n);
    free(big);
    return rc;
}

int rg_ofile_errno(const rg_ofile *f) { return f->failed; }

static void free_file(rg_ofile *f)
{
    free(f->tmp);
    free(f->path);
    free(f->name);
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
    if (f->tmp)
        unlink(f->tmp);
    free_file(f);
}

/* Syncs the directory holding path, so the rename itself is durable. Returns 0 or the errno of
 * a failed sync; a directory that cannot be opened for it (no read permission), or a file system
 * that cannot sync directories (EINVAL, ENOTSUP), is not a failure. */
static int sync_dir(const char *path)
{
    char *dir = strdup(path);
    if (!dir)
        return ENOMEM;
    char *slash = strrchr(dir, '/');
    const char *d = ".";
    if (slash) {
        *slash = '\0';
        d = *dir ? dir : "/";
    }
    int fd = open(d, O_RDONLY | O_DIRECTORY), e = 0;
    if (fd >= 0) {
        if (fsync(fd) != 0 && errno != EINVAL && errno != ENOTSUP)
            e = errno;
        close(fd);
    }
    free(dir);
    return e;
}

int rg_ofile_commit(rg_ofile *f, char *err, size_t errlen)
{
    flush_buf(f);
    int e = f->failed;
    if (f->gz) {
        errno = 0;
        int zrc = gzclose(f->gz);
        if (zrc != Z_OK && !e)
            e = zrc == Z_ERRNO && errno ? errno : EIO;
        f->gz = NULL;
    }
    // A device or a FIFO may not sync (EINVAL, ENOTSUP: /dev/null, a pipe); only a file must.
    if (!e && fsync(f->fd) != 0 && (f->tmp || (errno != EINVAL && errno != ENOTSUP && errno != EROFS)))
        e = errno;
    if (close(f->fd) != 0 && !e)
        e = errno;
    f->fd = -1;
    if (!e && f->tmp && rename(f->tmp, f->path) != 0)
        e = errno;
    if (e) {
        int rc = fail(err, errlen, RG_EIO, f->name, "write failed", e);
        if (f->tmp)
            unlink(f->tmp);
        free_file(f);
        return rc;
    }
    int rc = RG_OK;
    if (f->tmp && (e = sync_dir(f->path)) != 0) // the file is in place, but may not outlive a crash
        rc = fail(err, errlen, RG_EIO, f->name, "written, but its directory could not be synced", e);
    free_file(f);
    return rc;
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
        if (strncmp(e->d_name, base, n) != 0 || strncmp(e->d_name + n, ".tmp.", 5) != 0 ||
            strlen(e->d_name + n + 5) != 6)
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
    int rc = rg_path_check(path, NULL, err, errlen);
    if (rc)
        return rc;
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
