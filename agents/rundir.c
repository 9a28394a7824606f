/* Run-directory ownership: flock on DIR/.lock, held for the trainer's life. */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "rocketgym/error.h"
#include "rundir.h"

int rg_rundir_lock(const char *dir, char *err, size_t errlen)
{
    char path[4096];
    if (snprintf(path, sizeof path, "%s/%s", dir, RG_RUNDIR_LOCK) >= (int)sizeof path) {
        snprintf(err, errlen, "%s: path too long", dir);
        return RG_EINVAL;
    }
    // flock locks belong to the open file: a second trainer in the same process is refused too.
    // Never through a link, and only a regular file (the run directory is untrusted).
    int fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK, 0666);
    struct stat st;
    if (fd < 0) {
        snprintf(err, errlen, "%s: cannot open: %s", path, strerror(errno));
        return errno == ELOOP || errno == EISDIR ? RG_EINVAL : RG_EIO;
    }
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        snprintf(err, errlen, "%s: not a regular file", path);
        close(fd);
        return RG_EINVAL;
    }
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
        int e = errno;
        char pid[32] = "";
        ssize_t n = pread(fd, pid, sizeof pid - 1, 0);
        pid[n > 0 ? n : 0] = '\0';
        pid[strcspn(pid, "\n")] = '\0';
        close(fd);
        if (e == EWOULDBLOCK) {
            snprintf(err, errlen, "%s is in use by process %s", dir, *pid ? pid : "(unknown)");
            return RG_EINVAL;
        }
        snprintf(err, errlen, "%s: cannot lock: %s", path, strerror(e));
        return RG_EIO;
    }
    char text[32];
    int n = snprintf(text, sizeof text, "%ld\n", (long)getpid());
    if (ftruncate(fd, 0) != 0 || pwrite(fd, text, (size_t)n, 0) != n) {
        snprintf(err, errlen, "%s: cannot write: %s", path, strerror(errno));
        close(fd);
        return RG_EIO;
    }
    return fd;
}
