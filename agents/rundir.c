/* Run-directory ownership: flock on DIR/.lock, held for the trainer's life. */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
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
    int fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) {
        snprintf(err, errlen, "%s: cannot open: %s", path, strerror(errno));
        return RG_EIO;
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
