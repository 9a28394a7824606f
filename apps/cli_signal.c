/* The signal registry of the tools (see cli_signal.h). Entries are written by the main thread
 * and read by the handler, which may run on any thread: an entry's path is complete before its
 * live flag is set (a signal fence orders the two). */
#include <signal.h>
#include <stdatomic.h>
#include <string.h>
#include <unistd.h>

#include "cli_signal.h"

enum { TEMPS = 16, PATH_LEN = 4096 + 16 };

static char temp_path[TEMPS][PATH_LEN];
static volatile sig_atomic_t temp_live[TEMPS]; // 0 free, 1 a file, 2 a directory
static volatile sig_atomic_t hold_depth, held_signal, stop_mode, stop_signal;

/* SIGPIPE (a closed pipe on stdout) too: it ends the tool as ever, without leaving files. */
static const int signals[] = {SIGINT, SIGTERM, SIGHUP, SIGPIPE};

void cli_die(int sig)
{
    for (int k = 1; k <= 2; k++) // the files, then the directories (now empty, if they were ours)
        for (int i = 0; i < TEMPS; i++)
            if (temp_live[i] == k)
                (void)(k == 1 ? unlink(temp_path[i]) : rmdir(temp_path[i]));
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = SIG_DFL;
    sigemptyset(&sa.sa_mask);
    sigaction(sig, &sa, NULL);
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, sig);
    sigprocmask(SIG_UNBLOCK, &set, NULL);
    raise(sig);
    _exit(128 + sig); // not reached: the default action of these signals ends the process
}

static void on_signal(int sig)
{
    if (stop_mode && !stop_signal && sig != SIGPIPE) {
        stop_signal = sig;
        return;
    }
    if (hold_depth > 0) {
        held_signal = sig;
        return;
    }
    cli_die(sig);
}

void cli_signals_install(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sa.sa_flags = SA_RESTART; // a handler that returns (a held or stop signal) fails no system call
    sigemptyset(&sa.sa_mask);
    for (size_t i = 0; i < sizeof signals / sizeof signals[0]; i++)
        sigaddset(&sa.sa_mask, signals[i]); // one handler at a time
    for (size_t i = 0; i < sizeof signals / sizeof signals[0]; i++) {
        struct sigaction old;
        // A signal ignored when the tool started (nohup, a background job) stays ignored.
        if (sigaction(signals[i], NULL, &old) == 0 && old.sa_handler == SIG_IGN)
            continue;
        sigaction(signals[i], &sa, NULL);
    }
}

int cli_temp_add(const char *path, int dir)
{
    if (!path || strlen(path) >= PATH_LEN)
        return -1;
    for (int i = 0; i < TEMPS; i++)
        if (!temp_live[i]) {
            memcpy(temp_path[i], path, strlen(path) + 1);
            atomic_signal_fence(memory_order_seq_cst);
            temp_live[i] = dir ? 2 : 1;
            return i;
        }
    return -1;
}

void cli_temp_drop(int slot)
{
    if (slot >= 0 && slot < TEMPS)
        temp_live[slot] = 0;
    atomic_signal_fence(memory_order_seq_cst);
}

void cli_hold(void)
{
    hold_depth = hold_depth + 1;
    atomic_signal_fence(memory_order_seq_cst);
}

void cli_release(void)
{
    atomic_signal_fence(memory_order_seq_cst);
    hold_depth = hold_depth - 1;
    atomic_signal_fence(memory_order_seq_cst);
    if (hold_depth == 0 && held_signal)
        cli_die(held_signal);
}

void cli_stop_on_signal(void) { stop_mode = 1; }

int cli_stop_requested(void) { return stop_signal; }

int cli_ofile_open(const char *path, int gzip, rg_ofile **out, int *slot, char *err, size_t errlen)
{
    cli_hold(); // between mkstemp and the registration, a signal waits
    int rc = rg_ofile_open(path, gzip, out, err, errlen);
    *slot = rc ? -1 : cli_temp_add(rg_ofile_temp(*out), 0);
    cli_release();
    return rc;
}

int cli_ofile_commit(rg_ofile *f, int slot, char *err, size_t errlen)
{
    int rc = rg_ofile_commit(f, err, errlen);
    cli_temp_drop(slot);
    return rc;
}

void cli_ofile_abort(rg_ofile *f, int slot)
{
    rg_ofile_abort(f);
    cli_temp_drop(slot);
}
