/* Durable writes (util/io.c) respect what the path names: a regular file is replaced atomically,
 * a symbolic link's target is written (the link stays), a device or FIFO is written in place (no
 * temporary file beside it, the node stays), a directory or a dangling link is refused; every
 * failure names the path and the system's reason; path limits are checked before anything is
 * created, and messages about long paths keep their reason. */
#define _DEFAULT_SOURCE // syscall(): the real fsync beside this file's own
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "io.h"
#include "testutil.h"

static char work[1024];

/* The errno an fsync of a directory fails with (0: fsync as usual). This test program's fsync
 * stands in for the C library's, the library's calls included (static linking), so a failing
 * disk can be played without one. */
static int dir_fsync_errno;

int fsync(int fd)
{
    struct stat st;
    if (dir_fsync_errno && fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
        errno = dir_fsync_errno;
        return -1;
    }
    return (int)syscall(SYS_fsync, fd);
}

static void setup_work(const char *tag) { tu_tmpdir(work, sizeof work, tag); }

static void teardown_work(void)
{
    tu_remove_tree(work);
    work[0] = '\0';
}

/* Writes text to path through rg_ofile (gzip as given); returns the commit's code, its message
 * in err. */
static int write_text(const char *path, int gzip, const char *text, char *err, size_t errlen)
{
    rg_ofile *f;
    int rc = rg_ofile_open(path, gzip, &f, err, errlen);
    if (rc)
        return rc;
    rg_ofile_write(f, text, strlen(text));
    return rg_ofile_commit(f, err, errlen);
}

static void assert_contents(const char *path, const char *want)
{
    char *got = tu_read_file(path, NULL);
    if (!got || strcmp(got, want) != 0)
        fail_msg("%s holds '%s', expected '%s'", path, got ? got : "(nothing)", want);
    free(got);
}

/* Fails when dir holds a "*.tmp.*" entry. */
static void assert_no_temporary(const char *dir)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    struct dirent *e;
    while ((e = readdir(d)))
        if (strstr(e->d_name, ".tmp.")) {
            closedir(d);
            fail_msg("%s holds a temporary file %s", dir, e->d_name);
        }
    closedir(d);
}

static void ofile_replaces_a_regular_file_atomically_leaving_no_temporary(void **state)
{
    (void)state;
    setup_work("io-regular");
    char path[1200], err[RG_ERRLEN];
    snprintf(path, sizeof path, "%s/out.csv", work);
    tu_write_file(path, "old\n", 4);
    struct stat before, after;
    assert_int_equal(stat(path, &before), 0);
    assert_int_equal(write_text(path, 0, "new\n", err, sizeof err), 0);
    assert_contents(path, "new\n");
    assert_int_equal(stat(path, &after), 0);
    assert_true(before.st_ino != after.st_ino); // renamed over, not rewritten in place
    assert_no_temporary(work);
    teardown_work();
}

static void ofile_through_a_symlink_writes_the_target_and_keeps_the_link(void **state)
{
    (void)state;
    setup_work("io-link");
    char target[1300], link[1200], sub[1100], err[RG_ERRLEN];
    snprintf(sub, sizeof sub, "%s/elsewhere", work);
    assert_int_equal(mkdir(sub, 0777), 0);
    snprintf(target, sizeof target, "%s/target.csv", sub);
    snprintf(link, sizeof link, "%s/link.csv", work);
    tu_write_file(target, "old\n", 4);
    assert_int_equal(symlink("elsewhere/target.csv", link), 0);
    assert_int_equal(write_text(link, 0, "new\n", err, sizeof err), 0);
    struct stat st;
    assert_int_equal(lstat(link, &st), 0);
    assert_true(S_ISLNK(st.st_mode));
    assert_contents(target, "new\n");
    assert_no_temporary(work);
    assert_no_temporary(sub);
    // A link to a link: the final target.
    char link2[1200];
    snprintf(link2, sizeof link2, "%s/link2.csv", work);
    assert_int_equal(symlink("link.csv", link2), 0);
    assert_int_equal(write_text(link2, 0, "newer\n", err, sizeof err), 0);
    assert_int_equal(lstat(link2, &st), 0);
    assert_true(S_ISLNK(st.st_mode));
    assert_contents(target, "newer\n");
    teardown_work();
}

static void ofile_refuses_a_dangling_symlink_and_creates_nothing(void **state)
{
    (void)state;
    setup_work("io-dangling");
    char link[1200], err[RG_ERRLEN];
    snprintf(link, sizeof link, "%s/link.csv", work);
    assert_int_equal(symlink("missing/target.csv", link), 0);
    assert_int_equal(write_text(link, 0, "x\n", err, sizeof err), RG_EIO);
    char want[1400];
    snprintf(want, sizeof want, "%s: symbolic link to nothing that can be written: No such file or directory", link);
    assert_string_equal(err, want);
    assert_int_equal(tu_dir_entries(work), 1); // the link, and nothing else
    teardown_work();
}

static void ofile_refuses_a_directory(void **state)
{
    (void)state;
    setup_work("io-dir");
    char err[RG_ERRLEN], want[1200];
    assert_int_equal(write_text(work, 0, "x\n", err, sizeof err), RG_EIO);
    snprintf(want, sizeof want, "%s: is a directory", work);
    assert_string_equal(err, want);
    teardown_work();
}

/* A link in the work directory to dev: tests reach /dev/null and /dev/full through one, so that
 * a library that replaced what it writes would replace the link, never the device node. */
static void dev_link(char *buf, size_t len, const char *dev)
{
    snprintf(buf, len, "%s/%s", work, strrchr(dev, '/') + 1);
    assert_int_equal(symlink(dev, buf), 0);
}

/* After writing through link to the device dev: the link is still a link, the node still the
 * same character device, and nothing was left in /dev or beside the link. */
static void assert_device_untouched(const char *link, const char *dev, const struct stat *before)
{
    struct stat st;
    assert_int_equal(lstat(link, &st), 0);
    assert_true(S_ISLNK(st.st_mode));
    assert_int_equal(stat(dev, &st), 0);
    assert_true(S_ISCHR(st.st_mode));
    assert_true(before->st_ino == st.st_ino && before->st_rdev == st.st_rdev);
    assert_no_temporary("/dev");
    assert_int_equal(tu_dir_entries(work), 1);
}

/* /dev/null is written in place: the node stays a character device, the link a link, and no
 * temporary file is made in /dev (an unprivileged user could not make one). */
static void ofile_writes_dev_null_in_place_and_leaves_the_device_node(void **state)
{
    (void)state;
    setup_work("io-null");
    char link[1200], err[RG_ERRLEN];
    dev_link(link, sizeof link, "/dev/null");
    struct stat before;
    assert_int_equal(stat("/dev/null", &before), 0);
    assert_int_equal(write_text(link, 0, "discarded\n", err, sizeof err), 0);
    assert_int_equal(write_text(link, 1, "discarded\n", err, sizeof err), 0);
    assert_device_untouched(link, "/dev/null", &before);
    teardown_work();
}

/* /dev/full fails as every Unix tool does: with ENOSPC, named (by the path given). */
static void ofile_reports_enospc_on_dev_full_plain_and_gzip(void **state)
{
    (void)state;
    setup_work("io-full-dev");
    char link[1200], err[RG_ERRLEN], want[1300];
    dev_link(link, sizeof link, "/dev/full");
    snprintf(want, sizeof want, "%s: write failed: No space left on device", link);
    struct stat before;
    assert_int_equal(stat("/dev/full", &before), 0);
    for (int gzip = 0; gzip <= 1; gzip++) {
        assert_int_equal(write_text(link, gzip, "x\n", err, sizeof err), RG_EIO);
        assert_string_equal(err, want);
        // More than the buffer: the failure comes from a write, not the final flush.
        rg_ofile *f;
        assert_int_equal(rg_ofile_open(link, gzip, &f, err, sizeof err), 0);
        static char block[1 << 16];
        memset(block, 'x', sizeof block);
        int failed = 0;
        for (int i = 0; i < 64 && !failed; i++) // gzip compresses repetition: many blocks
            failed = rg_ofile_write(f, block, sizeof block) != 0;
        assert_int_equal(rg_ofile_commit(f, err, sizeof err), RG_EIO);
        assert_string_equal(err, want);
    }
    assert_device_untouched(link, "/dev/full", &before);
    teardown_work();
}

static void ofile_writes_a_fifo_directly(void **state)
{
    (void)state;
    setup_work("io-fifo");
    char fifo[1200], err[RG_ERRLEN];
    snprintf(fifo, sizeof fifo, "%s/pipe", work);
    assert_int_equal(mkfifo(fifo, 0644), 0);
    int fds[2];
    assert_int_equal(pipe(fds), 0);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) { // the reader: copies the FIFO into the pipe
        close(fds[0]);
        int in = open(fifo, O_RDONLY);
        char buf[256];
        ssize_t n;
        while (in >= 0 && (n = read(in, buf, sizeof buf)) > 0)
            if (write(fds[1], buf, (size_t)n) != n)
                _exit(2);
        _exit(in >= 0 ? 0 : 1);
    }
    close(fds[1]);
    int rc = write_text(fifo, 0, "through the pipe\n", err, sizeof err);
    char got[256] = {0};
    ssize_t n = read(fds[0], got, sizeof got - 1);
    close(fds[0]);
    int status;
    waitpid(pid, &status, 0);
    assert_int_equal(rc, 0);
    assert_true(n > 0);
    assert_string_equal(got, "through the pipe\n");
    struct stat st;
    assert_int_equal(lstat(fifo, &st), 0);
    assert_true(S_ISFIFO(st.st_mode));
    assert_int_equal(tu_dir_entries(work), 1);
    teardown_work();
}

/* A name of n bytes of c. */
static char *repeat(char c, size_t n)
{
    char *s = malloc(n + 1);
    memset(s, c, n);
    s[n] = '\0';
    return s;
}

static void path_check_refuses_paths_over_path_max_and_names_over_name_max(void **state)
{
    (void)state;
    char err[RG_ERRLEN];
    // The whole path: PATH_MAX - 1 bytes with the temporary name's 11, no more.
    char *p = repeat('d', PATH_MAX - 1 - 11);
    for (size_t i = 200; i < strlen(p); i += 201)
        p[i] = '/';
    assert_int_equal(rg_path_check(p, "", err, sizeof err), 0);
    p[strlen(p) - 1] = '\0';
    assert_int_equal(rg_path_check(p, "/x", err, sizeof err), RG_ELIMIT);
    assert_non_null(strstr(
        err, "path too long: 4096 bytes with /x and its temporary name, over the system's limit of 4095 (PATH_MAX)"));
    assert_int_equal(rg_path_check(p, NULL, err, sizeof err), 0); // a directory: no temporary name
    free(p);
    // One name: NAME_MAX bytes, the last one with ".tmp.XXXXXX".
    char *name = repeat('n', NAME_MAX), path[NAME_MAX + 64];
    snprintf(path, sizeof path, "/tmp/%s/x", name);
    assert_int_equal(rg_path_check(path, "", err, sizeof err), 0);
    assert_int_equal(rg_path_check(path + 0, NULL, err, sizeof err), 0);
    snprintf(path, sizeof path, "/tmp/%s", name);
    assert_int_equal(rg_path_check(path, NULL, err, sizeof err), 0);
    assert_int_equal(rg_path_check(path, "", err, sizeof err), RG_ELIMIT);
    assert_non_null(strstr(err, ": a name in the path is too long: 266 bytes with its temporary file's suffix, over "
                                "the system's limit of 255 (NAME_MAX)"));
    snprintf(path, sizeof path, "/tmp/%sX/y", name);
    assert_int_equal(rg_path_check(path, NULL, err, sizeof err), RG_ELIMIT);
    assert_non_null(
        strstr(err, ": a name in the path is too long: 256 bytes, over the system's limit of 255 (NAME_MAX)"));
    free(name);
    assert_int_equal(rg_path_check("", "", err, sizeof err), RG_EINVAL);
    assert_string_equal(err, "<output>: no output path");
}

/* Nothing is created for a path over the limits: not the 408 nested directories a truncated
 * 5000-byte name once made. */
static void mkdirs_refuses_an_overlong_path_before_creating_anything(void **state)
{
    (void)state;
    setup_work("io-mkdirs");
    char err[RG_ERRLEN];
    size_t n = strlen(work) + 5000;
    char *p = malloc(n + 2);
    int k = snprintf(p, n + 2, "%s/", work);
    for (size_t i = (size_t)k; i < n; i++)
        p[i] = (i - (size_t)k) % 10 == 9 ? '/' : 'd';
    p[n] = '\0';
    assert_int_equal(rg_mkdirs(p, err, sizeof err), RG_ELIMIT);
    assert_int_equal(tu_dir_entries(work), 0);
    rg_ofile *f;
    assert_int_equal(rg_ofile_open(p, 0, &f, err, sizeof err), RG_ELIMIT);
    assert_int_equal(tu_dir_entries(work), 0);
    free(p);
    teardown_work();
}

/* A message about a path longer than any the system opens still ends with its reason: the path
 * is shown as its head and tail around "...". */
static void long_path_messages_keep_their_reason(void **state)
{
    (void)state;
    char err[RG_ERRLEN];
    char *p = repeat('q', 100000);
    assert_int_equal(rg_path_check(p, "", err, sizeof err), RG_ELIMIT);
    assert_true(strlen(err) < sizeof err - 1);
    assert_non_null(strstr(err, "qqq...qqq"));
    assert_non_null(strstr(err, "qqq: path too long: 100011 bytes"));
    assert_non_null(strstr(err, "(PATH_MAX)"));
    rg_model *m = NULL;
    assert_int_equal(rg_model_load(p, &m, err, sizeof err), RG_EIO);
    assert_non_null(strstr(err, "qqq...qqq"));
    assert_non_null(strstr(err, "qqq: cannot open: File name too long"));
    free(p);
    // Two full-length paths fit (a file and the file embedded in it, as policy messages have).
    assert_true(RG_ERRLEN > 2 * PATH_MAX + 256);
}

/* The directory is synced after the rename: a failed sync (EIO) is reported with the file's path
 * and the reason (the new file is in place); a file system that cannot sync directories (EINVAL)
 * is not an error. */
static void ofile_reports_a_failed_directory_sync(void **state)
{
    (void)state;
    setup_work("io-dirsync");
    char path[1200], err[RG_ERRLEN], want[1400];
    snprintf(path, sizeof path, "%s/out.csv", work);
    dir_fsync_errno = EIO;
    int rc = write_text(path, 0, "new\n", err, sizeof err);
    dir_fsync_errno = EINVAL;
    int rc_einval = write_text(path, 0, "newer\n", err + 2048, sizeof err - 2048);
    dir_fsync_errno = 0;
    char *text = tu_read_file(path, NULL);
    int in_place = text && strcmp(text, "newer\n") == 0, entries = tu_dir_entries(work);
    free(text);
    teardown_work();
    snprintf(want, sizeof want, "%s: written, but its directory could not be synced: Input/output error", path);
    TU_CHECK(rc == RG_EIO && strcmp(err, want) == 0, "rc %d, '%s', expected '%s'", rc, err, want);
    TU_CHECK(rc_einval == RG_OK, "EINVAL from a directory's fsync failed the write: %s", err + 2048);
    TU_CHECK(in_place && entries == 1, "the file is not in place alone (%d entries)", entries);
}

/* A regular file on a full file system: ENOSPC named, the old contents kept, no temporary
 * left. Needs a small tmpfs (root); skipped otherwise, /dev/full covers the message. */
static void full_filesystem_keeps_the_old_file_and_names_enospc(void **state)
{
    (void)state;
    setup_work("io-full");
    char mnt[1200], path[1300], err[RG_ERRLEN];
    snprintf(mnt, sizeof mnt, "%s/mnt", work);
    if (!tu_mount_tmpfs(mnt, "64k")) {
        teardown_work();
        print_message("no small tmpfs here (needs root): skipped\n");
        skip();
    }
    snprintf(path, sizeof path, "%s/out.csv", mnt);
    tu_write_file(path, "old\n", 4);
    rg_ofile *f;
    int rc = rg_ofile_open(path, 0, &f, err, sizeof err);
    if (!rc) {
        static char block[1 << 16];
        memset(block, 'x', sizeof block);
        for (int i = 0; i < 4; i++)
            rg_ofile_write(f, block, sizeof block);
        rc = rg_ofile_commit(f, err, sizeof err);
    }
    char want[1400];
    snprintf(want, sizeof want, "%s: write failed: No space left on device", path);
    int ok = rc == RG_EIO && strcmp(err, want) == 0;
    char *old = tu_read_file(path, NULL);
    int kept = old && strcmp(old, "old\n") == 0, entries = tu_dir_entries(mnt);
    free(old);
    umount(mnt);
    teardown_work();
    if (!ok)
        fail_msg("rc %d, '%s', expected '%s'", rc, err, want);
    assert_true(kept);
    assert_int_equal(entries, 1);
}

/* evaluate --trajectory-out a FIFO: opened once, before the work (the unwritable-output check),
 * and written at the end through that same opening, so the reader sees one whole CSV and the
 * tool does not wait for a second reader. */
static void evaluate_trajectory_to_a_fifo_is_one_stream(void **state)
{
    (void)state;
    setup_work("io-evaluate-fifo");
    char fifo[1200], copy[1200], capture[1200], bin[1200];
    snprintf(fifo, sizeof fifo, "%s/pipe", work);
    snprintf(copy, sizeof copy, "%s/copy.csv", work);
    snprintf(capture, sizeof capture, "%s/run", work);
    snprintf(bin, sizeof bin, "%s/evaluate", RG_BIN_DIR);
    assert_int_equal(mkfifo(fifo, 0644), 0);
    pid_t reader = fork();
    assert_true(reader >= 0);
    if (reader == 0) { // reads the FIFO to its end, once
        alarm(60);
        int in = open(fifo, O_RDONLY), out = open(copy, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        char buf[4096];
        ssize_t n;
        while (in >= 0 && out >= 0 && (n = read(in, buf, sizeof buf)) > 0)
            if (write(out, buf, (size_t)n) != n)
                _exit(2);
        _exit(in >= 0 && out >= 0 ? 0 : 1);
    }
    const char *args[] = {"--baseline", "pd", "--episodes", "3", "--trajectory-out", fifo, NULL};
    pid_t pid = tu_spawn(bin, args, capture);
    // A second reader after 5 s unblocks a tool that wrongly opens the FIFO twice: it is then
    // caught by the check below, not by the test's timeout.
    int hung = 1;
    for (int i = 0; i < 100 && hung; i++) { // WNOWAIT: tu_wait reaps it
        siginfo_t info = {0};
        hung = !(waitid(P_PID, (id_t)pid, &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == pid);
        if (hung)
            nanosleep(&(struct timespec){0, 50000000}, NULL);
    }
    if (hung) {
        int fd = open(fifo, O_RDONLY | O_NONBLOCK);
        if (fd >= 0)
            close(fd);
    }
    tu_result r = tu_wait(pid, capture);
    int rstatus;
    waitpid(reader, &rstatus, 0);
    assert_false(hung);
    assert_int_equal(r.status, 0);
    size_t len;
    char *csv = tu_read_file(copy, &len);
    assert_non_null(csv);
    assert_true(strncmp(csv, "t,x,y,z,", 8) == 0 && len > 100 && csv[len - 1] == '\n');
    free(csv);
    tu_result_free(&r);
    teardown_work();
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(ofile_replaces_a_regular_file_atomically_leaving_no_temporary),
    cmocka_unit_test(ofile_through_a_symlink_writes_the_target_and_keeps_the_link),
    cmocka_unit_test(ofile_refuses_a_dangling_symlink_and_creates_nothing),
    cmocka_unit_test(ofile_refuses_a_directory),
    cmocka_unit_test(ofile_writes_dev_null_in_place_and_leaves_the_device_node),
    cmocka_unit_test(ofile_reports_enospc_on_dev_full_plain_and_gzip),
    cmocka_unit_test(ofile_writes_a_fifo_directly),
    cmocka_unit_test(path_check_refuses_paths_over_path_max_and_names_over_name_max),
    cmocka_unit_test(mkdirs_refuses_an_overlong_path_before_creating_anything),
    cmocka_unit_test(long_path_messages_keep_their_reason),
    cmocka_unit_test(ofile_reports_a_failed_directory_sync),
    cmocka_unit_test(full_filesystem_keeps_the_old_file_and_names_enospc),
    cmocka_unit_test(evaluate_trajectory_to_a_fifo_is_one_stream),
};

RG_TEST_MAIN(tests)
