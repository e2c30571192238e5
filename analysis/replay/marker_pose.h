#pragma once
// The robot's pose per motion-capture frame from its visible markers.
//
// Per frame, with the visible markers m_i (mocap frame, m) of layout
// positions b_i (body frame, m):
//   minimise  sum_i  rho( |R b_i + t - m_i|^2 )     over R in SO(3), t
// with rho a Huber loss of scale `huber_m` (a marker reflected or mislabelled
// by the capture system costs linearly, not quadratically). Started from the
// closed-form least-squares fit (Kabsch / Horn, SVD of the cross-covariance),
// then refined by Ceres (angle-axis rotation). Frames with fewer than the
// layout's min_markers visible get no pose (`valid` false, reason given).
//
// The heading and position that the high level sees are the solved yaw and
// (x, y) of the body origin.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "logs/mocap.h"

namespace hrlq::replay {

struct MarkerPoseOptions {
  // Huber scale, m: residuals beyond it count linearly. Around 3 to 5 times
  // the capture's marker noise.
  double huber_m = 0.01;
  // Ceres iterations per frame; the closed-form start is already close, so a
  // few suffice.
  int max_iterations = 10;
  // Markers whose residual after solving exceeds this are counted as outliers, m.
  double outlier_m = 0.03;
  bool IsValid(std::string* error) const;
};

struct MarkerPose {
  double t_s = 0;  // capture clock
  bool valid = false;
  int markers = 0;                                     // visible markers used
  int outliers = 0;                                    // of them, residual over outlier_m
  double rms_m = 0;                                    // residual RMS over the inliers, m
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // body origin, mocap frame, m
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();  // roll, pitch, yaw, rad
};

struct MarkerPoseSummary {
  int frames = 0, solved = 0, too_few_markers = 0;
  int outlier_markers = 0;
  double mean_rms_m = 0;
};

MarkerPose SolveMarkerPose(const logs::MocapFrame& frame, const logs::MarkerLayout& layout,
                           const MarkerPoseOptions& options);
// Every frame; rigid-body logs are passed through (valid, rpy filled).
std::vector<MarkerPose> SolveMarkerPoses(const logs::MocapLog& log, const logs::MarkerLayout* layout,
                                         const MarkerPoseOptions& options, MarkerPoseSummary* summary = nullptr);

}  // namespace hrlq::replay
