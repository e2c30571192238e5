#pragma once
// Off-screen 3-D renders of the Minitaur on its path with OSMesa (Mesa's
// software GL: no display, no GPU). The ground is a light checkerboard with
// the path's allowed region drawn dark on it and the centreline on top; the
// robot's links are drawn with their collision shapes from the robot model
// (boxes, cylinders, spheres: base, motor housings, legs); one directional
// light gives shading, and planar projected shadows on the ground make depth
// read. Two cameras: one that follows the robot from behind and above, and a
// fixed overhead one that sees the whole path.
//
// One renderer owns one GL context: create and use it on one thread.
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "control/rollout.h"
#include "sim/robot_model.h"
#include "task/path.h"

namespace hrlq::render {

enum class CameraMode { kFollow, kOverhead };

struct RenderOptions {
  int width_px = 640, height_px = 480;
  CameraMode camera = CameraMode::kFollow;
  double follow_distance_m = 1.1;  // behind the robot, along its heading
  double follow_height_m = 0.55;   // above the ground
  double fov_y_deg = 45;
  bool shadows = true;
  bool IsValid(std::string* error) const;
};

// Every body's world pose (World::BodyPose order), and where the robot is.
struct RobotPose {
  std::vector<Eigen::Isometry3d> bodies;
  double t_s = 0;
  Eigen::Vector3d base = Eigen::Vector3d::Zero();
  double yaw_rad = 0;
};

// The poses of a trajectory, every `every`-th sample (and the last), placed
// with World::SetPose from the base pose and joint angles. Throws
// InputError(trajectory.source) if the trajectory has no joint angles.
std::vector<RobotPose> PosesFromTrajectory(std::shared_ptr<const RobotModel> model, const TrajectoryCsv& trajectory,
                                           int every);

// At most `count` of `poses` for a composite still, evenly spread along the
// base's track and at least `min_spacing_m` apart on the ground, so that no
// two overlap: the first, then each pose that far along from the last taken
// (spacing: the track's length over count - 1, or min_spacing_m if more),
// and the last when it is that far from the one before. A robot that stayed
// within min_spacing_m of its start gives one pose.
std::vector<RobotPose> CompositePoses(const std::vector<RobotPose>& poses, int count, double min_spacing_m);

class SceneRenderer {
 public:
  // `path` may be null (no region drawn). Throws std::runtime_error if no GL
  // context can be made.
  SceneRenderer(std::shared_ptr<const RobotModel> model, std::shared_ptr<const Path> path, RenderOptions options);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // Draws the robot in every pose given (one for a video frame, several for a
  // composite still); the follow camera follows the last. Returns the image:
  // RGB, 3 bytes per pixel, rows top first.
  const std::vector<uint8_t>& Render(const std::vector<RobotPose>& robots);
  // Where a world point lands in the last image rendered (column, row in
  // pixels from the top left), for labels drawn over it; none before the
  // first render or behind the camera.
  std::optional<Eigen::Vector2d> PixelOf(const Eigen::Vector3d& world) const;
  const RenderOptions& options() const { return options_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  RenderOptions options_;
};

}  // namespace hrlq::render
