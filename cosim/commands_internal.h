/* cosim/commands_internal.h — the commands' entry points (private to cosim/) */
#ifndef BW_COMMANDS_INTERNAL_H
#define BW_COMMANDS_INTERNAL_H

#include "cli.h"

#endif
