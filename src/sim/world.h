#pragma once
// One simulated world: a Bullet multibody Minitaur on flat ground. Everything
// that changes during a rollout lives here (like MuJoCo's mjData); the model is
// shared and const. One World per rollout and thread: no globals, no locks.
//
// This layer knows joints and torques only; the motor model, sensors and
// timing are in MinitaurSim.
#include <Eigen/Geometry>
#include <memory>

#include "sim/robot_model.h"
#include "sim/sim_options.h"

namespace hrlq {

struct BaseState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();               // URDF base link origin, world, m
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // base link in world
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();        // of the base COM, world, m/s
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();       // world frame, rad/s
};

class World {
 public:
  World(std::shared_ptr<const RobotModel> model, const PhysicsOptions& options);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const RobotModel& model() const { return *model_; }
  const PhysicsOptions& options() const { return options_; }

  // Places the robot: base link at `position` with `orientation`, motor and
  // knee joint angles (joint convention, motor order), zero velocities.
  void SetPose(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation, const Vec8& motor_joint_angles,
               const Vec8& knee_joint_angles);
  // Places the robot in the public environment's reset pose at (x, y, 0.2)
  // with the given yaw.
  void SetResetPose(double x = 0, double y = 0, double yaw = 0);

  // Joint torques (joint convention, motor order, N m) for the next Step().
  void SetMotorTorques(const Vec8& torques);
  // Advances one physics step of options().time_step_s.
  void Step();

  double time_s() const { return time_s_; }
  int64_t steps() const { return steps_; }

  BaseState Base() const;
  Vec8 MotorJointAngles() const;      // rad, joint convention
  Vec8 MotorJointVelocities() const;  // rad/s, joint convention
  Vec8 KneeJointAngles() const;
  // Centre of mass of the whole robot, world, m.
  Eigen::Vector3d CenterOfMass() const;
  // Largest distance between the two toe points of a leg (the loop closure
  // error), m.
  double LoopClosureError() const;
  // Number of contact points between robot and ground after the last step.
  int GroundContacts() const;
  // Number of contact points between two bodies of the robot (self-collision).
  int SelfContacts() const;
  // Solver iterations used by the last step (the solver may exit early).
  int LastSolverIterations() const;
  // World pose of a body's frame (its principal COM frame).
  Eigen::Isometry3d BodyPose(int body) const;
  // World pose of a URDF link frame, for rendering and replay.
  Eigen::Isometry3d LinkPose(const std::string& urdf_link) const;

 private:
  struct Impl;
  std::shared_ptr<const RobotModel> model_;
  PhysicsOptions options_;
  std::unique_ptr<Impl> impl_;
  double time_s_ = 0;
  int64_t steps_ = 0;
};

// Angles of a rotation as roll (x), pitch (y), yaw (z), R = Rz Ry Rx, as
// pybullet's getEulerFromQuaternion.
Eigen::Vector3d RollPitchYaw(const Eigen::Quaterniond& q);

}  // namespace hrlq
