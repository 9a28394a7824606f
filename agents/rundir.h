/* Internal: a run directory has one owner, the process holding the exclusive lock on DIR/.lock. */
#ifndef RG_RUNDIR_H
#define RG_RUNDIR_H

#include <stddef.h>

/* Name of the lock file inside a run directory. */
#define RG_RUNDIR_LOCK ".lock"

/* Takes the exclusive lock of run directory dir (which must exist) without waiting, and writes
 * this process's id into the lock file. Returns the lock's descriptor (>= 0; closing it releases
 * the lock), or RG_EINVAL with "DIR is in use by process N" when another holder has it, or RG_EIO. */
int rg_rundir_lock(const char *dir, char *err, size_t errlen);

#endif
