/* robot/include/robot.h — the robot module's doorway: geometry and surface mesh, mass
 * properties, the reduced models that need no engine (hybrid thrust model,
 * bicycle and needle kinematics), actuators and controllers, and the robot
 * built in the engine (assembly). */
#ifndef BW_ROBOT_H
#define BW_ROBOT_H

#include "geometry.h"
#include "kinematics.h"
#include "thrust.h"
#include "actuator.h"
#include "assembly.h"

#endif
