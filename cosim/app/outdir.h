/* cosim/app/outdir.h — an output folder, claimed for one process */
#ifndef BW_OUTDIR_H
#define BW_OUTDIR_H

#include <stddef.h>

#include "core.h"

/* Create dir (and its parents), check that it is a directory this process
 * can write, and take an advisory lock on it (fcntl write lock on
 * dir/.burrow.lock, held until the process exits, released by the kernel
 * even after kill -9). The lock file records the holder: pid, start time and
 * `what` (the command line). A folder locked by another process is refused:
 * BW_EIO naming the holder. Once the lock is held, no other burrow writes
 * there: temporaries "*.tmp.<pid>" left by an earlier run that was killed
 * are removed (in dir and its subfolders, two levels down). A process may
 * claim several folders; claiming one twice is a no-op. */
bw_status bw_outdir_claim(const char *dir, const char *what, char *err, size_t errlen);

#endif
