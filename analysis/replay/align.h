#pragma once
// Clock and frame alignment of a robot log with motion capture.
//
// Unknowns (5):
//   clock:  t_mocap = clock_offset_s + (1 + clock_drift) t_robot
//   frame:  p_path(x, y) = R(frame_yaw_rad) p_mocap(x, y) + frame_shift_m,
//           yaw_path = yaw_mocap + frame_yaw_rad
// Assumed: the robot log's roll and pitch are the body's (IMU), its yaw is in
// the path frame (sim logs: exact; hardware: the IMU heading zeroed at the
// path's start heading), and at its t = 0 the robot stood at its logged
// position (sim logs, dead reckoning from the start pose) or, without one,
// at the path's start.
//
// Residuals, per capture frame with a pose (every `sample_stride`-th), with
// the robot log resampled at the frame's robot time by a Gaussian kernel a
// log period wide (none where the log has a gap longer than max_gap_s), under a Huber loss of scale
// `huber` (whitened units):
//   tilt (2): (roll, pitch)_mocap - (roll, pitch)_robot   / tilt_sigma_rad
//             (roll and pitch do not depend on the frame's yaw, so the
//             gait's body oscillation pins the clock)
//   yaw (1):  wrap(yaw_mocap + frame_yaw - yaw_robot)      / yaw_sigma_rad
// and one anchor (2): R p_mocap(t_robot = 0) + shift - p_start / start_sigma_m.
// The log, not the capture, is resampled: it is the faster, less noisy
// signal. Linear interpolation of a noisy signal biases the clock (by up to
// half a sample period: interpolated noise is smallest half-way between
// samples); so does resampling the noisier capture (seen: 2 to 3 ms at
// 1.5 mm marker noise); the kernel's noise variance hardly depends on the
// position between samples.
//
// A dead-reckoned position track is not fitted, only compared after the
// fact (position_rms_m): its error is a random walk, time-correlated, which
// a clock error mimics (1 cm of odometry error at 0.2 m/s looks like 50 ms)
// and which biased the frame by centimetres when it was fitted; it is exact
// at the start, which the anchor uses.
//
// Two stages: (1) the clock and the frame's yaw from tilt and yaw; (2) the
// frame (yaw, shift) from yaw and the anchor with the clock held.
// Start: a grid search of the clock offset over the range where the two logs
// overlap by half the robot log (tilt and yaw spread scored), the frame from
// the circular mean yaw difference and the anchor. Uncertainty: Ceres'
// covariance at each stage's solution, scaled by its reduced chi-square (so
// it reflects the scatter actually seen, not only the sigmas given); it
// treats residuals as independent.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "logs/robot_log.h"
#include "replay/marker_pose.h"
#include "task/path.h"

namespace hrlq::replay {

struct AlignmentOptions {
  // Search range of the clock offset, s; unset: where the logs overlap.
  std::optional<double> offset_min_s, offset_max_s;
  double offset_grid_s = 0.002;  // grid step of the initial search, s
  bool fit_drift = true;         // false: drift held at 0
  // Drift is fitted only over robot logs at least this long, s: over a few
  // seconds it is not observable above the offset's noise (200 ppm is 1 ms
  // in 5 s), and fitting it lets a wrong drift trade against the offset
  // (seen: -1400 +- 350 ppm over 3 s for a true 200 ppm).
  double min_span_for_drift_s = 8;
  double tilt_sigma_rad = 0.01;
  double yaw_sigma_rad = 0.02;
  double start_sigma_m = 0.02;
  double huber = 2.0;  // whitened
  double max_gap_s = 0.05;
  int sample_stride = 1;  // use every n-th capture frame
  // Width of the Gaussian kernel that resamples the robot log, in its
  // median periods (0: linear interpolation, which biases the clock).
  double kernel_periods = 1.0;
  Pose2 start;  // the path's start pose (anchor without a recorded position)

  bool IsValid(std::string* error) const;
};

struct AlignmentResult {
  double clock_offset_s = 0, clock_drift = 0, frame_yaw_rad = 0;
  Eigen::Vector2d frame_shift_m = Eigen::Vector2d::Zero();
  // One standard deviation (NaN when the covariance could not be computed).
  // 1 sigma: the clock's and the yaw's by a block bootstrap of the
  // orientation fit (correlated residuals; solve.h), the shift's by Ceres'
  // covariance (it rests on the start anchor); the *_iid ones: Ceres'
  // covariance, which assumes independent residuals.
  double clock_offset_std_s = NAN, clock_drift_std = NAN, frame_yaw_std_rad = NAN;
  double clock_offset_std_iid_s = NAN, clock_drift_std_iid = NAN, frame_yaw_std_iid_rad = NAN;
  int bootstrap_block_frames = 0;
  Eigen::Vector2d frame_shift_std_m = Eigen::Vector2d::Constant(NAN);
  int samples = 0;  // capture frames matched to the robot log
  double tilt_rms_rad = 0, yaw_rms_rad = 0;
  double position_rms_m = NAN;  // logged position against the aligned capture (dead-reckoning drift)
  bool drift_fitted = false;    // see AlignmentOptions::min_span_for_drift_s
  bool used_position = false;   // anchored on the logged position (else the path start)
  // Ceres summary.
  int iterations = 0;
  double initial_cost = 0, final_cost = 0;
  std::string termination, brief_report;

  double MocapTime(double t_robot_s) const { return clock_offset_s + (1 + clock_drift) * t_robot_s; }
  double RobotTime(double t_mocap_s) const { return (t_mocap_s - clock_offset_s) / (1 + clock_drift); }
  Eigen::Vector2d ToPath(const Eigen::Vector2d& xy_mocap) const;
  double YawToPath(double yaw_mocap) const { return yaw_mocap + frame_yaw_rad; }
};

// Throws InputError (naming the logs) when there is nothing to align: no
// valid mocap pose, or no overlap in the search range.
AlignmentResult AlignClocksAndFrames(const logs::RobotLog& robot, const std::vector<MarkerPose>& mocap,
                                     const std::string& mocap_source, const AlignmentOptions& options);

// Key: value lines for a report file.
std::string FormatAlignment(const AlignmentResult& a);

}  // namespace hrlq::replay
