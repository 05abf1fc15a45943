/* burrow.h — the whole library in one include (<burrow/burrow.h>): status
 * codes and the version (core.h), the granular medium (media.h), the
 * rigid-body engine (engine.h), the robot and its reduced models (robot.h),
 * the co-simulation and the reduced pipeline (cosim.h), and scenario files as
 * library objects (case.h). The manual: docs/library.md. */
#ifndef BW_BURROW_H
#define BW_BURROW_H

#include "core.h"
#include "media.h"
#include "engine.h"
#include "robot.h"
#include "cosim.h"
#include "plan.h"
#include "case.h"

#endif
