#pragma once
// A robot's pose over time (base position and orientation), sampled at
// increasing times, interpolated between samples (linear position, slerp
// orientation) and held beyond the ends.
#include <Eigen/Geometry>
#include <vector>

#include "control/rollout.h"

namespace hrlq::replay {

struct Pose3 {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  double Yaw() const;  // rad, ZYX
};

struct PoseTrack {
  std::vector<double> t_s;  // strictly increasing
  std::vector<Pose3> poses;
  bool empty() const { return t_s.empty(); }
  size_t size() const { return t_s.size(); }
  Pose3 At(double t) const;
  // Index of the last sample at or before t (-1 if none).
  int LastAtOrBefore(double t) const;
  // Longest interval between samples around t, s: the span of the samples
  // bracketing t (infinite outside the track).
  double GapAround(double t) const;
};

Eigen::Quaterniond FromRollPitchYaw(const Eigen::Vector3d& rpy);  // R = Rz Ry Rx
PoseTrack PoseTrackFromTrajectory(const std::vector<TrajectorySample>& trajectory);

}  // namespace hrlq::replay
