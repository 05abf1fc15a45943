/* cosim/cosim.h — the co-simulation module's doorway: scenario files, the
 * command line, outputs, comparisons and sweeps. */
#ifndef BW_COSIM_H
#define BW_COSIM_H

#include "cli.h"
#include "scenario.h"

#endif
