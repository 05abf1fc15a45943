/* robot/robot.h — the robot module's doorway: actuators, reduced models and
 * (later) geometry and kinematics. */
#ifndef BW_ROBOT_H
#define BW_ROBOT_H

#include "thrust.h"

#endif
