/* robot/robot.h — the robot module's doorway: geometry and surface mesh, mass
 * properties, the medium-facing mesh, and the robot built in the engine
 * (assembly), on top of the reduced models (reduced.h: thrust model,
 * kinematics, the actuator laws and roll schedules). */
#ifndef BW_ROBOT_H
#define BW_ROBOT_H

#include "reduced.h"
#include "geometry.h"
#include "assembly.h"

#endif
