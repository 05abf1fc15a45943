/* burrow.h — the whole library in one include (<burrow/burrow.h>): status
 * codes, the version and spatial math (core.h), the reduced models and their
 * pipeline (reduced.h), the granular medium (media.h), the rigid-body engine
 * (engine.h), the robot (robot.h), the co-simulation and the turn table
 * (cosim.h), and scenario files as library objects (case.h). The manual:
 * docs/library.md. */
#ifndef BW_BURROW_H
#define BW_BURROW_H

#include "core.h"
#include "reduced.h"
#include "media.h"
#include "engine.h"
#include "robot.h"
#include "cosim.h"
#include "plan.h"
#include "case.h"

#endif
