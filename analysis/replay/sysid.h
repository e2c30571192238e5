#pragma once
// System identification beyond the paper: the motor model's parameters and
// the foot friction fitted to a robot log with Ceres.
//
// Model: the logged commands replayed open loop in the simulation from the
// log's start (its first pose; the robot settled first, as every run does),
// the command of each control step held (a dropped step holds the previous
// one). Residuals: for every valid step in the fit window, the simulated
// motor angles minus the logged ones (8, rad). The base's motion diverges
// open loop within seconds, the motor angles much less: they follow the
// commands through the PD loop, shaped by the gains, the latency, the
// strength and the legs' loads. The gap is measured on a held-out window
// (after the fit window) with the nominal and with the fitted parameters.
//
// Parameters (any subset): "strength" (MotorOptions::strength_ratio), "kp"
// and "kd" (scales of the nominal gains), "latency" (SensorOptions::
// pd_latency_s, s), "friction" (PhysicsOptions::ground_friction), "payload"
// (ModelOptions::payload_kg: a point mass at the base's payload position). Derivatives
// by central differences (each evaluation is a simulation of the window).
#include <string>
#include <vector>

#include "logs/robot_log.h"
#include "sim/sim_options.h"

namespace hrlq::replay {

struct SysIdOptions {
  std::vector<std::string> parameters = {"strength", "latency", "friction"};
  double fit_start_s = 0, fit_end_s = 2;  // fit window, robot clock
  double test_end_s = 4;                  // held-out window: [fit_end_s, test_end_s]
  int max_iterations = 15;
  double huber_rad = 0.1;          // robust loss on each angle residual
  int bootstrap_replicates = 400;  // of the block bootstrap (cheap: linearised at the fit)
  uint64_t bootstrap_seed = 1;
  bool IsValid(std::string* error) const;
};

struct SysIdParameter {
  std::string name;
  double nominal = 0, fitted = 0;
  // 1 sigma. `std`: a moving-block bootstrap of the fit's scores (the
  // residuals of neighbouring steps are correlated: the same gait phase, the
  // same contact; BlockBootstrapStd in solve.h); `std_iid`: Ceres'
  // covariance scaled by the reduced chi-square, which assumes independent
  // residuals. NaN if unavailable.
  double std = NAN, std_iid = NAN;
};

struct SysIdResult {
  std::vector<SysIdParameter> parameters;
  double fit_rms_nominal_rad = 0, fit_rms_fitted_rad = 0;    // motor-angle RMS gap, fit window
  double test_rms_nominal_rad = 0, test_rms_fitted_rad = 0;  // held-out window
  int residual_steps = 0;
  int bootstrap_block_steps = 0;  // the bootstrap's block length, steps (residual autocorrelation)
  int iterations = 0;
  std::string termination;
  SimOptions fitted;  // the nominal options with the fitted values
};

// Throws InputError naming the log for windows outside it or without valid steps.
SysIdResult IdentifySystem(const logs::RobotLog& log, const SimOptions& nominal, const SysIdOptions& options);
std::string FormatSysId(const SysIdResult& r);

}  // namespace hrlq::replay
