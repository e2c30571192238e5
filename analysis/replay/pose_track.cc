#include "replay/pose_track.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/world.h"

namespace hrlq::replay {

double Pose3::Yaw() const { return RollPitchYaw(orientation)[2]; }

Eigen::Quaterniond FromRollPitchYaw(const Eigen::Vector3d& rpy) {
  return Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX());
}

int PoseTrack::LastAtOrBefore(double t) const {
  const auto it = std::upper_bound(t_s.begin(), t_s.end(), t);
  return static_cast<int>(it - t_s.begin()) - 1;
}

Pose3 PoseTrack::At(double t) const {
  if (t <= t_s.front()) return poses.front();
  if (t >= t_s.back()) return poses.back();
  const int i = LastAtOrBefore(t);
  const double a = (t - t_s[i]) / (t_s[i + 1] - t_s[i]);
  Pose3 p;
  p.position = (1 - a) * poses[i].position + a * poses[i + 1].position;
  p.orientation = poses[i].orientation.slerp(a, poses[i + 1].orientation);
  return p;
}

double PoseTrack::GapAround(double t) const {
  if (empty() || t < t_s.front() || t > t_s.back()) return std::numeric_limits<double>::infinity();
  const int i = LastAtOrBefore(t);
  if (i + 1 >= static_cast<int>(size())) return 0;
  return t_s[i + 1] - t_s[i];
}

PoseTrack PoseTrackFromTrajectory(const std::vector<TrajectorySample>& traj) {
  PoseTrack track;
  for (const auto& s : traj) {
    if (!track.empty() && !(s.t_s > track.t_s.back())) continue;
    track.t_s.push_back(s.t_s);
    Pose3 p;
    p.position = s.base;
    p.orientation = FromRollPitchYaw(s.rpy);
    track.poses.push_back(p);
  }
  return track;
}

}  // namespace hrlq::replay
