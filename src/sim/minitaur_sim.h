#pragma once
// The simulated Minitaur at its control period: a World, the DC motor model
// applied at every physics step, and the sensors (latency by interpolation in
// a history of physics-step observations, as the public environment does, and
// optional Gaussian noise). Motor angles are in the motor convention (joint
// angle times the direction sign; reset pose pi/2 everywhere).
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <vector>

#include "core/random.h"
#include "sim/motor_model.h"
#include "sim/world.h"

namespace hrlq {

// What the robot's own sensors report (delayed by the control latency, noisy).
struct RobotObservation {
  double roll = 0, pitch = 0, yaw = 0;  // rad
  // Angular velocity in the base frame (a gyro), rad/s: x = roll rate, y = pitch rate.
  Eigen::Vector3d body_rate = Eigen::Vector3d::Zero();
  Vec8 motor_angles = Vec8::Zero();      // rad, motor convention
  Vec8 motor_velocities = Vec8::Zero();  // rad/s, motor convention

  // The paper's 4 IMU values: roll, pitch, roll rate, pitch rate.
  Eigen::Vector4d Imu() const { return {roll, pitch, body_rate.x(), body_rate.y()}; }
};

class MinitaurSim {
 public:
  // Throws InputError if the options are invalid (names the option). Call
  // Reset() to start an episode before stepping or observing.
  MinitaurSim(std::shared_ptr<const RobotModel> model, const SimOptions& options, uint64_t noise_seed = 0);
  ~MinitaurSim();

  const SimOptions& options() const { return options_; }
  const RobotModel& model() const { return *model_; }

  // Starts an episode: a fresh world, the reset pose at (x, y) with `yaw`, and
  // settle_s of holding it. Afterwards time_s() == 0. The sensor noise
  // generator restarts from `noise_seed` (the constructor's seed if absent).
  void Reset(double x = 0, double y = 0, double yaw = 0, std::optional<uint64_t> noise_seed = {});
  bool started() const { return world_ != nullptr; }
  // One control period holding `motor_commands` (motor convention, rad).
  void Step(const Vec8& motor_commands);

  double time_s() const;  // since the end of settling
  int64_t control_steps() const { return control_steps_; }
  int64_t physics_steps() const;  // since Reset, settling included

  const RobotObservation& Observe() const { return observation_; }  // delayed, noisy
  // Ground truth, now.
  BaseState TrueBase() const { return world_->Base(); }
  Eigen::Vector3d TrueRollPitchYaw() const;
  Eigen::Vector3d CenterOfMass() const { return world_->CenterOfMass(); }
  Vec8 TrueMotorAngles() const;                                     // motor convention
  Vec8 TrueMotorVelocities() const;                                 // motor convention
  const Vec8& AppliedTorques() const { return applied_torque_; }    // motor convention, N m
  const Vec8& ObservedTorques() const { return observed_torque_; }  // sensor, N m
  const World& world() const { return *world_; }

  // Up-vector z component below this or base below this height: fallen (the
  // public environment's rule).
  bool HasFallen(double min_up_z = 0.85, double min_height_m = 0.13) const;

 private:
  // One physics step's truth. The orientation is kept as a quaternion and
  // turned into angles only for the policy's (delayed) observation, not at
  // every physics step.
  struct Sample {
    Eigen::Quaterniond orientation;
    Eigen::Vector3d angular_velocity;  // world frame
    Vec8 q, qdot;
  };
  struct Imu {
    Eigen::Vector3d rpy;
    Eigen::Vector3d body_rate;
  };
  void PhysicsStep(const Vec8& motor_commands);
  void Record();
  // The sample `latency_s` ago, linearly interpolated between physics steps
  // (as the public environment does); with `imu`, also the delayed angles and
  // body rates.
  Sample Delayed(double latency_s, Imu* imu = nullptr) const;
  void UpdateObservation();

  std::shared_ptr<const RobotModel> model_;
  SimOptions options_;
  std::unique_ptr<World> world_;
  uint64_t noise_seed_;
  Rng noise_;
  std::vector<Sample> history_;  // ring buffer, newest at head_
  size_t head_ = 0, size_ = 0;
  int64_t settle_steps_ = 0;
  int64_t control_steps_ = 0;
  RobotObservation observation_;
  Vec8 applied_torque_ = Vec8::Zero();
  Vec8 observed_torque_ = Vec8::Zero();
};

}  // namespace hrlq
