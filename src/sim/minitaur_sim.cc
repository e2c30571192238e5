#include "sim/minitaur_sim.h"

#include <cmath>

#include "core/error.h"

namespace hrlq {
namespace {
Vec8 Direction() {
  Vec8 d;
  for (int k = 0; k < 8; ++k) d[k] = MinitaurLayout::kMotorDirection[k];
  return d;
}
double WrapPi(double a) { return std::remainder(a, 2.0 * M_PI); }
}  // namespace

MinitaurSim::MinitaurSim(std::shared_ptr<const RobotModel> model, const SimOptions& options, uint64_t noise_seed)
    : model_(std::move(model)), options_(options), noise_seed_(noise_seed), noise_(noise_seed) {
  std::string err;
  if (!options_.IsValid(&err)) throw InputError("simulation options", 0, "", err);
  const double max_latency = std::max(options_.sensors.pd_latency_s, options_.sensors.control_latency_s);
  history_.resize(static_cast<size_t>(std::ceil(max_latency / options_.physics.time_step_s)) + 3);
}

MinitaurSim::~MinitaurSim() = default;

void MinitaurSim::Reset(double x, double y, double yaw, std::optional<uint64_t> noise_seed) {
  noise_.Seed(noise_seed.value_or(noise_seed_));
  world_ = std::make_unique<World>(model_, options_.physics);
  world_->SetResetPose(x, y, yaw);
  head_ = 0;
  size_ = 0;
  control_steps_ = 0;
  applied_torque_.setZero();
  observed_torque_.setZero();
  Record();
  const Vec8 hold = Vec8::Constant(MinitaurLayout::kResetMotorAngle);
  settle_steps_ = std::lround(options_.settle_s / options_.physics.time_step_s);
  for (int64_t i = 0; i < settle_steps_; ++i) PhysicsStep(hold);
  UpdateObservation();
}

void MinitaurSim::Step(const Vec8& motor_commands) {
  HRLQ_CHECK(world_ != nullptr, "MinitaurSim::Reset() must be called before Step()");
  HRLQ_CHECK(motor_commands.allFinite(), "motor commands must be finite");
  const int n = options_.substeps();
  for (int i = 0; i < n; ++i) PhysicsStep(motor_commands);
  ++control_steps_;
  UpdateObservation();
}

void MinitaurSim::PhysicsStep(const Vec8& cmd) {
  const Sample pd = Delayed(options_.sensors.pd_latency_s);
  const Vec8& qdot_true = history_[head_].qdot;  // the newest sample is now
  const Vec8 dir = Direction();
  Vec8 joint_torque;
  for (int k = 0; k < 8; ++k) {
    const MotorOutput m = MotorTorque(options_.motor, cmd[k], pd.q[k], pd.qdot[k], qdot_true[k]);
    applied_torque_[k] = m.torque_nm;
    observed_torque_[k] = m.observed_torque_nm;
    joint_torque[k] = dir[k] * m.torque_nm;
  }
  world_->SetMotorTorques(joint_torque);
  world_->Step();
  Record();
}

void MinitaurSim::Record() {
  Sample s;
  const BaseState b = world_->Base();
  s.orientation = b.orientation;
  s.angular_velocity = b.angular_velocity;
  s.q = TrueMotorAngles();
  s.qdot = TrueMotorVelocities();
  head_ = (head_ + 1) % history_.size();
  history_[head_] = s;
  size_ = std::min(size_ + 1, history_.size());
}

MinitaurSim::Sample MinitaurSim::Delayed(double latency, Imu* imu) const {
  const double dt = options_.physics.time_step_s;
  auto at = [&](size_t ago) -> const Sample& { return history_[(head_ + history_.size() - ago) % history_.size()]; };
  auto imu_of = [](const Sample& x) {
    return Imu{RollPitchYaw(x.orientation), x.orientation.conjugate() * x.angular_velocity};
  };
  size_t n = 0;
  double alpha = 0;
  if (latency <= 0 || size_ == 1) {
    n = 0;
  } else {
    n = static_cast<size_t>(latency / dt);
    if (n + 1 >= size_) {
      n = size_ - 1;
    } else {
      alpha = (latency - n * dt) / dt;
    }
  }
  const Sample& a = at(n);
  if (alpha == 0) {
    if (imu) *imu = imu_of(a);
    return a;
  }
  const Sample& b = at(n + 1);
  Sample s = a;
  s.q = (1 - alpha) * a.q + alpha * b.q;
  s.qdot = (1 - alpha) * a.qdot + alpha * b.qdot;
  if (imu) {
    const Imu ia = imu_of(a), ib = imu_of(b);
    imu->body_rate = (1 - alpha) * ia.body_rate + alpha * ib.body_rate;
    for (int i = 0; i < 3; ++i) imu->rpy[i] = WrapPi(ia.rpy[i] + alpha * WrapPi(ib.rpy[i] - ia.rpy[i]));
  }
  return s;
}

void MinitaurSim::UpdateObservation() {
  Imu imu;
  const Sample s = Delayed(options_.sensors.control_latency_s, &imu);
  const SensorOptions& so = options_.sensors;
  RobotObservation& o = observation_;
  o.roll = imu.rpy[0];
  o.pitch = imu.rpy[1];
  o.yaw = imu.rpy[2];
  o.body_rate = imu.body_rate;
  o.motor_angles = s.q;
  o.motor_velocities = s.qdot;
  if (so.noise_rpy_rad > 0) {
    o.roll += so.noise_rpy_rad * noise_.Normal();
    o.pitch += so.noise_rpy_rad * noise_.Normal();
    o.yaw = WrapPi(o.yaw + so.noise_rpy_rad * noise_.Normal());
  }
  if (so.noise_rate_radps > 0)
    for (int i = 0; i < 3; ++i) o.body_rate[i] += so.noise_rate_radps * noise_.Normal();
  if (so.noise_motor_angle_rad > 0)
    for (int k = 0; k < 8; ++k) o.motor_angles[k] += so.noise_motor_angle_rad * noise_.Normal();
  if (so.noise_motor_velocity_radps > 0)
    for (int k = 0; k < 8; ++k) o.motor_velocities[k] += so.noise_motor_velocity_radps * noise_.Normal();
}

double MinitaurSim::time_s() const { return control_steps_ * options_.control_period_s; }

int64_t MinitaurSim::physics_steps() const { return world_->steps(); }

Eigen::Vector3d MinitaurSim::TrueRollPitchYaw() const { return RollPitchYaw(world_->Base().orientation); }

Vec8 MinitaurSim::TrueMotorAngles() const { return world_->MotorJointAngles().cwiseProduct(Direction()); }

Vec8 MinitaurSim::TrueMotorVelocities() const { return world_->MotorJointVelocities().cwiseProduct(Direction()); }

bool MinitaurSim::HasFallen(double min_up_z, double min_height_m) const {
  const BaseState b = world_->Base();
  const Eigen::Vector3d up = b.orientation * Eigen::Vector3d::UnitZ();
  return up.z() < min_up_z || b.position.z() < min_height_m;
}

}  // namespace hrlq
