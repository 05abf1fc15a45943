/* robot/robot.h — the robot module's doorway: geometry and surface mesh, mass
 * properties, and the reduced models that need no engine (the hybrid
 * stick-slip thrust model, bicycle and needle kinematics). */
#ifndef BW_ROBOT_H
#define BW_ROBOT_H

#include "geometry.h"
#include "kinematics.h"
#include "thrust.h"

#endif
