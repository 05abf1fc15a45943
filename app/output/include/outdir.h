/* app/output/include/outdir.h — an output folder, claimed for one process */
#ifndef BW_OUTDIR_H
#define BW_OUTDIR_H

#include <stddef.h>

#include "core.h"

#define BW_OUTDIR_LOCK ".burrow.lock"

/* Create dir (and its parents), check that it is a directory this process
 * can write, and take an advisory lock on it: an fcntl write lock on
 * dir/<lock> (NULL: BW_OUTDIR_LOCK), held until the process exits and
 * released by the kernel even after kill -9. The lock file records the
 * holder: pid, start time and `what` (the command line). A folder locked by
 * another process is refused: BW_EIO naming the holder. Parts of one job that
 * may share a folder (sweep shards) each take a lock of their own name.
 * Temporaries "*.tmp.<pid>" of processes that no longer exist (a killed run)
 * are removed, in dir and two levels of subfolders. A process may claim
 * several folders; claiming one twice is a no-op. */
bw_status bw_outdir_claim(const char *dir, const char *lock, const char *what, char *err,
                          size_t errlen);

#endif
