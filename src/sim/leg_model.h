#pragma once
// The Minitaur leg model: per leg a swing (fore/aft rotation of the leg) and an
// extension (leg length), mapped to the two motor angles of the leg, as in the
// public environment (minitaur.py, ConvertFromLegModel). Angles in the motor
// convention (joint angle times the motor's direction sign).
//
// For motor i of leg l = i / 2:
//   angle_i = pi - (pi/4) (extension_l + 1.5) + s_i (pi/4) swing_l,
//   s_i = +1 for i even, -1 for i odd, negated for the right legs (i >= 4).
// The reset pose (all motors at pi/2) is swing 0, extension 0.5.
#include <Eigen/Core>

#include "sim/robot_model.h"

namespace hrlq {

struct LegPose {
  Eigen::Vector4d swing = Eigen::Vector4d::Zero();      // per leg, leg order
  Eigen::Vector4d extension = Eigen::Vector4d::Zero();  // per leg
};

Vec8 LegToMotorAngles(const LegPose& legs);
LegPose MotorAnglesToLeg(const Vec8& motor_angles);

}  // namespace hrlq
