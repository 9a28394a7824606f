#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

#include "bufout.h"
#include "rocketgym/error.h"

int rg_bflush(rg_bufout *b)
{
    if (b->len && !b->rc)
        b->rc = rg_ofile_write(b->f, b->buf, b->len);
    b->len = 0;
    return b->rc;
}

void rg_bprintf(rg_bufout *b, const char *fmt, ...)
{
    va_list ap;
    if (b->rc)
        return;
    for (int attempt = 0; attempt < 2; attempt++) {
        size_t room = sizeof b->buf - b->len;
        va_start(ap, fmt);
        int n = vsnprintf(b->buf + b->len, room, fmt, ap);
        va_end(ap);
        if (n < 0) {
            b->rc = RG_EIO;
            rg_ofile_fail(b->f, errno);
            return;
        }
        if ((size_t)n < room) {
            b->len += (size_t)n;
            return;
        }
        if (rg_bflush(b))
            return;
        if ((size_t)n >= sizeof b->buf) { // longer than the whole buffer: write it directly
            char *big = malloc((size_t)n + 1);
            if (!big) {
                b->rc = RG_ENOMEM;
                rg_ofile_fail(b->f, ENOMEM);
                return;
            }
            va_start(ap, fmt);
            vsnprintf(big, (size_t)n + 1, fmt, ap);
            va_end(ap);
            b->rc = rg_ofile_write(b->f, big, (size_t)n);
            free(big);
            return;
        }
    }
}

int rg_bopen(const char *path, rg_bufout **out, char *err, size_t errlen)
{
    *out = NULL;
    rg_bufout *b = malloc(sizeof *b);
    if (!b) {
        if (err && errlen)
            snprintf(err, errlen, "%s: out of memory", path);
        return RG_ENOMEM;
    }
    b->rc = 0;
    b->len = 0;
    b->path = path;
    int rc = rg_ofile_open(path, -1, &b->f, err, errlen);
    if (rc) {
        free(b);
        return rc;
    }
    *out = b;
    return RG_OK;
}

int rg_bcommit(rg_bufout *b, char *err, size_t errlen)
{
    // A failed write marked the file (rg_ofile_write, rg_ofile_fail): the commit then removes it
    // and names the path and the system's reason.
    rg_bflush(b);
    int rc = rg_ofile_commit(b->f, err, errlen);
    free(b);
    return rc;
}

void rg_babort(rg_bufout *b)
{
    if (!b)
        return;
    rg_ofile_abort(b->f);
    free(b);
}
