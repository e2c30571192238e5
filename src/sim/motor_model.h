#pragma once
// The public environment's "accurate" DC motor model in position mode, as a
// pure function (Pinocchio style): PD in PWM units, PWM clipping, back-EMF,
// net-voltage clipping and the empirical current-to-torque table.
#include "sim/sim_options.h"

namespace hrlq {

struct MotorOutput {
  double torque_nm = 0;           // applied to the joint (motor convention)
  double observed_torque_nm = 0;  // what the torque sensor reports
  double pwm = 0;                 // after clipping to [-1, 1]
  double current_a = 0;           // signed
};

// q_cmd: commanded angle; q_obs, qdot_obs: what the PD loop sees (delayed);
// qdot_true: the true velocity (for back-EMF). All in the motor convention.
MotorOutput MotorTorque(const MotorOptions& m, double q_cmd, double q_obs, double qdot_obs, double qdot_true);

// Torque magnitude for a current magnitude, from the empirical table.
double TorqueFromCurrent(const MotorOptions& m, double current_magnitude_a);

}  // namespace hrlq
