/* The tools under SIGINT, SIGTERM and SIGHUP: nothing left behind, and the signal's status.
 *
 * The tool layer owns a registry of the temporary files (and directories it made) that are not
 * yet results; the library keeps no such state. On a signal the handler (async-signal-safe:
 * unlink, rmdir, sigaction, sigprocmask, raise) removes every registered entry, restores the
 * default action and raises the signal again, so the tool ends as killed by it. Around steps that
 * make or finish a file whose name the registry cannot know in time (mkstemp's, a library's own
 * output), the tool holds signals: one that comes then is acted on at the release. A tool that
 * asks for a stop (train) is told of the first signal instead, and stops at its next chance; a
 * second signal ends it at once. */
#ifndef RG_CLI_SIGNAL_H
#define RG_CLI_SIGNAL_H

#include "io.h"

/* Installs the handler for SIGINT, SIGTERM and SIGHUP, and SIGPIPE (cli_main does). */
void cli_signals_install(void);

/* Registers path, removed on a signal (dir: with rmdir, when empty, after every file). Returns a
 * slot for cli_temp_drop, or -1 when path is NULL or the registry is full or path too long
 * (then nothing is registered). */
int cli_temp_add(const char *path, int dir);

/* Forgets slot (a result now, or already removed); -1 is allowed. */
void cli_temp_drop(int slot);

/* Defers signals until the matching cli_release (holds nest). */
void cli_hold(void);
void cli_release(void);

/* From now on the first signal only asks for a stop: cli_stop_requested returns it. */
void cli_stop_on_signal(void);

/* The signal that asked for a stop, or 0. */
int cli_stop_requested(void);

/* Ends the process as killed by sig (after removing the registered entries). */
void cli_die(int sig);

/* rg_ofile_open with the temporary file registered: *slot is its slot (-1: none). */
int cli_ofile_open(const char *path, int gzip, rg_ofile **out, int *slot, char *err, size_t errlen);

/* rg_ofile_commit, then the temporary file forgotten. */
int cli_ofile_commit(rg_ofile *f, int slot, char *err, size_t errlen);

/* rg_ofile_abort, then the temporary file forgotten. */
void cli_ofile_abort(rg_ofile *f, int slot);

#endif
