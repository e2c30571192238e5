#include "sim/sim_options.h"

#include <fmt/format.h>

#include <cmath>

#include "core/checks.h"
#include "core/error.h"

namespace hrlq {
namespace {
bool Fail(std::string* error, const std::string& msg) {
  if (error) *error = msg;
  return false;
}
bool Finite(double v) { return std::isfinite(v); }
}  // namespace

bool PhysicsOptions::IsValid(std::string* e) const {
  // Below 10 us a run is thousands of times slower than real time and a
  // control period's step count overflows: it could not finish.
  if (!FiniteInRange(time_step_s, 1e-5, 0.01))
    return Fail(e, fmt::format("physics.time_step_s = {}: must be in [1e-05, 0.01]", CompactNumber(time_step_s)));
  if (solver_iterations < 1 || solver_iterations > 10000)
    return Fail(e, fmt::format("physics.solver_iterations = {}: must be in [1, 10000]", solver_iterations));
  if (!(Finite(residual_threshold) && residual_threshold >= 0))
    return Fail(e, fmt::format("physics.residual_threshold = {}: must be >= 0", residual_threshold));
  if (!(Finite(erp2) && erp2 >= 0 && erp2 <= 1)) return Fail(e, "physics.erp2: must be in [0, 1]");
  if (!(Finite(friction_erp) && friction_erp >= 0 && friction_erp <= 1))
    return Fail(e, "physics.friction_erp: must be in [0, 1]");
  if (!(Finite(linear_slop) && linear_slop >= 0)) return Fail(e, "physics.linear_slop: must be >= 0");
  if (!(Finite(warmstarting_factor) && warmstarting_factor >= 0 && warmstarting_factor <= 1))
    return Fail(e, "physics.warmstarting_factor: must be in [0, 1]");
  if (!(Finite(articulated_warmstarting_factor) && articulated_warmstarting_factor >= 0 &&
        articulated_warmstarting_factor <= 1))
    return Fail(e, "physics.articulated_warmstarting_factor: must be in [0, 1]");
  if (!(Finite(gravity_mps2) && gravity_mps2 >= 0)) return Fail(e, "physics.gravity_mps2: must be >= 0");
  if (!(Finite(body_damping) && body_damping >= 0)) return Fail(e, "physics.body_damping: must be >= 0");
  if (!(Finite(loop_erp) && loop_erp >= 0 && loop_erp <= 1)) return Fail(e, "physics.loop_erp: must be in [0, 1]");
  if (loop_inner_iterations < 1 || loop_inner_iterations > 100)
    return Fail(e, "physics.loop_inner_iterations: must be in [1, 100]");
  if (!(Finite(loop_max_impulse) && loop_max_impulse > 0)) return Fail(e, "physics.loop_max_impulse: must be > 0");
  if (!(Finite(ground_friction) && ground_friction >= 0))
    return Fail(e, fmt::format("physics.ground_friction = {}: must be >= 0", ground_friction));
  if (!(Finite(ground_restitution) && ground_restitution >= 0 && ground_restitution <= 1))
    return Fail(e, fmt::format("physics.ground_restitution = {}: must be in [0, 1]", ground_restitution));
  if (ground_shape != GroundShape::kPlane && ground_shape != GroundShape::kBox)
    return Fail(e, fmt::format("physics.ground_shape = {}: must be plane or box", static_cast<int>(ground_shape)));
  return true;
}

bool MotorOptions::IsValid(std::string* e) const {
  if (!(Finite(kp) && kp >= 0)) return Fail(e, fmt::format("motor.kp = {}: must be >= 0", kp));
  if (!(Finite(kd) && kd >= 0)) return Fail(e, fmt::format("motor.kd = {}: must be >= 0", kd));
  if (!(Finite(voltage_v) && voltage_v > 0)) return Fail(e, "motor.voltage_v: must be > 0");
  if (!(Finite(resistance_ohm) && resistance_ohm > 0)) return Fail(e, "motor.resistance_ohm: must be > 0");
  if (!(Finite(torque_constant_nm_per_a) && torque_constant_nm_per_a > 0))
    return Fail(e, "motor.torque_constant_nm_per_a: must be > 0");
  if (!(Finite(viscous_damping) && viscous_damping >= 0)) return Fail(e, "motor.viscous_damping: must be >= 0");
  if (!(Finite(voltage_clip_v) && voltage_clip_v > 0)) return Fail(e, "motor.voltage_clip_v: must be > 0");
  if (!(Finite(observed_torque_limit_nm) && observed_torque_limit_nm > 0))
    return Fail(e, "motor.observed_torque_limit_nm: must be > 0");
  if (current_table_a.size() < 2 || current_table_a.size() != torque_table_nm.size())
    return Fail(e, "motor.current_table_a / torque_table_nm: need equal lengths >= 2");
  for (size_t i = 0; i < current_table_a.size(); ++i) {
    if (!Finite(current_table_a[i]) || !Finite(torque_table_nm[i]))
      return Fail(e, "motor tables: values must be finite");
    if (i > 0 && !(current_table_a[i] > current_table_a[i - 1]))
      return Fail(e, "motor.current_table_a: must be strictly increasing");
  }
  if (current_table_a[0] != 0.0) return Fail(e, "motor.current_table_a: must start at 0");
  if (!(Finite(strength_ratio) && strength_ratio >= 0 && strength_ratio <= 1))
    return Fail(e, "motor.strength_ratio: must be in [0, 1]");
  return true;
}

bool SensorOptions::IsValid(std::string* e) const {
  if (!(Finite(pd_latency_s) && pd_latency_s >= 0 && pd_latency_s <= 0.5))
    return Fail(e, fmt::format("sensors.pd_latency_s = {}: must be in [0, 0.5]", pd_latency_s));
  if (!(Finite(control_latency_s) && control_latency_s >= 0 && control_latency_s <= 0.5))
    return Fail(e, fmt::format("sensors.control_latency_s = {}: must be in [0, 0.5]", control_latency_s));
  for (double v : {noise_motor_angle_rad, noise_motor_velocity_radps, noise_rpy_rad, noise_rate_radps})
    if (!(Finite(v) && v >= 0)) return Fail(e, "sensors.noise_*: must be >= 0");
  return true;
}

int SimOptions::substeps() const { return static_cast<int>(std::lround(control_period_s / physics.time_step_s)); }

bool SimOptions::IsValid(std::string* e) const {
  if (!model.IsValid(e) || !physics.IsValid(e) || !motor.IsValid(e) || !sensors.IsValid(e)) return false;
  if (!(Finite(control_period_s) && control_period_s > 0 && control_period_s <= 0.1))
    return Fail(e, fmt::format("control_period_s = {}: must be in (0, 0.1]", control_period_s));
  const int n = substeps();
  if (n < 1 || std::abs(n * physics.time_step_s - control_period_s) > 1e-9 * control_period_s + 1e-12)
    return Fail(e, fmt::format("control_period_s = {} is not a whole number of physics steps of {} s", control_period_s,
                               physics.time_step_s));
  if (!(Finite(settle_s) && settle_s >= 0 && settle_s <= 10))
    return Fail(e, fmt::format("settle_s = {}: must be in [0, 10]", settle_s));
  return true;
}

SimOptions SimOptions::Preset(const std::string& name) {
  SimOptions o;
  if (name == "default") return o;
  if (name == "high_fidelity") {
    o.physics.time_step_s = 0.001;
    o.physics.solver_iterations = 300;
    o.physics.residual_threshold = 1e-9;
    o.physics.articulated_warmstarting_factor = 0;
    o.physics.friction_anchors = false;
    o.physics.planar_loops = false;
    o.model.merge_fixed_links = false;
    o.model.ground_contact = GroundContact::kAll;
    return o;
  }
  if (name == "pybullet") {
    o.physics.time_step_s = 0.002;
    o.physics.solver_iterations = 60;
    o.physics.articulated_warmstarting_factor = 0;
    o.physics.friction_anchors = false;
    o.physics.planar_loops = false;
    o.model.merge_fixed_links = false;
    o.model.ground_contact = GroundContact::kAll;
    o.control_period_s = 0.010;
    o.motor.kd = 0.02;
    o.sensors.pd_latency_s = 0;
    o.sensors.control_latency_s = 0;
    // The rest of what the public environment does (bench/studies/turning_fidelity.md, turning
    // fidelity): no friction cone (enableConeFriction=0), self-collision (its
    // default self_collision_enabled=True), pybullet's default multibody
    // damping (remove_default_joint_damping=False), its plane.urdf box, its
    // inertia rule, and its reset: 100 physics steps holding the reset pose.
    o.physics.cone_friction = false;
    o.physics.self_collision = true;
    o.physics.body_damping = 0.04;
    o.physics.ground_shape = GroundShape::kBox;
    o.model.inertia = InertiaSource::kPybullet;
    o.settle_s = 0.2;
    return o;
  }
  if (name == "v1") {
    // The defaults before the turning fidelity study (bench/studies/turning_fidelity.md), kept
    // so that anything run with them can be run again.
    return WithV1Contact(o);
  }
  throw InputError("--preset", 0, "", "unknown preset '" + name + "' (default, high_fidelity, pybullet, v1)");
}

SimOptions SimOptions::WithV1Contact(SimOptions o) {
  o.physics.cone_friction = PhysicsV1::kConeFriction;
  o.physics.self_collision = PhysicsV1::kSelfCollision;
  o.physics.ground_shape = PhysicsV1::kGroundShape;
  o.physics.body_damping = 0;
  o.model.inertia = InertiaSource::kCollisionShapes;
  o.settle_s = 0.5;
  return o;
}

std::vector<std::string> SimOptions::PresetNames() { return {"default", "high_fidelity", "pybullet", "v1"}; }

}  // namespace hrlq
