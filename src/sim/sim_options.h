#pragma once
// Options of the simulation: physics, actuation, sensing and timing. Plain
// structs with documented defaults and IsValid(), in the Ceres style. The
// defaults are the project's chosen settings (see bench/studies/fidelity.md, fidelity
// study and turning fidelity); Preset() gives the named alternatives, "v1"
// the defaults before the turning fidelity study.
#include <string>
#include <vector>

#include "sim/robot_model.h"

namespace hrlq {

// The ground's collision shape.
enum class GroundShape {
  kPlane,  // an infinite plane z = 0 (one contact point per touching shape and step)
  kBox,    // pybullet's plane.urdf: a 30 x 30 x 10 m box with its top at z = 0, whose
           // box-box contacts give a lower leg's end up to four points at once
};

// Fields added after the first settings ("v1", the defaults until the turning
// fidelity study against the public simulator; bench/studies/turning_fidelity.md): a config
// that has a `physics` section without one of them keeps v1's value, so every
// committed run config and experiment reads as it did; only the C++ defaults
// (and a config with no physics section, or one that names a preset) give
// today's. The writer leaves them out while they hold v1's value, so a v1
// config is written as it was. These are v1's values:
struct PhysicsV1 {
  static constexpr bool kSelfCollision = false;
  static constexpr bool kConeFriction = true;
  static constexpr GroundShape kGroundShape = GroundShape::kPlane;
};

struct PhysicsOptions {
  // Physics step, s. Smaller is more accurate and proportionally slower.
  double time_step_s = 0.002;
  // Upper bound on sequential-impulse iterations per step (the solver stops
  // early once the residual falls below residual_threshold). Below about 30
  // the knee loops open by millimetres; see the fidelity study.
  int solver_iterations = 20;
  // Early-exit threshold on the solver's least-squares residual (pybullet: 1e-7).
  double residual_threshold = 1e-7;
  // Solver constants as pybullet's physics server sets them.
  double erp2 = 0.08;  // contact/joint error reduction
  double friction_erp = 0.2;
  double linear_slop = 1e-5;  // m
  double warmstarting_factor = 0.1;
  bool warmstarting = true;
  // Warm starting of multibody contact impulses (Bullet 3's
  // SOLVER_USE_ARTICULATED_WARMSTARTING), 0 = off as in pybullet. It lets the
  // solver converge in fewer iterations.
  double articulated_warmstarting_factor = 0.85;
  double gravity_mps2 = 10.0;  // magnitude, along -z (pybullet env uses 10)
  // Multibody velocity damping (pybullet's default 0.04; the reactive
  // Minitaur environment removes it).
  double body_damping = 0.0;
  // Friction anchors on the feet: the friction rows also correct the drift of
  // the contact point (pybullet's changeDynamics(frictionAnchor=1); off by default).
  bool friction_anchors = true;
  // Error reduction of the non-contact constraints, i.e. the knee loop
  // closures (Bullet's m_erp; pybullet leaves Bullet's 0.2).
  double loop_erp = 0.2;
  // Passes over the loop-closure constraints per solver iteration (Bullet's
  // m_numNonContactInnerIterations; pybullet: 1). They are cheap next to the
  // contacts, and more passes keep the loops closed with fewer iterations.
  int loop_inner_iterations = 1;
  // Close each knee loop with two in-plane rows instead of pybullet's
  // three-row point-to-point constraint: the legs' joints all turn about
  // parallel axes, so the third row is redundant (zero Jacobian) and costs
  // solver time only.
  bool planar_loops = true;
  // Maximum impulse of each knee loop-closure constraint (pybullet: 500).
  double loop_max_impulse = 500.0;
  // Ground.
  double ground_friction = 1.0;     // combined with the feet's 1.0 by product
  double ground_restitution = 0.0;  // combined with the robot's by product
  // Use the URDF's soft contact (stiffness 1e4 N/m, damping 10 N s/m on the
  // lower legs) rather than rigid contact.
  bool soft_contact = true;
  // Ground shape. pybullet's plane.urdf is a box, on which a lower leg's end
  // gets its contact points at once (on the plane, one a step): with
  // pybullet's numerics the trajectories stay with the public simulator's
  // longer on the box; with the defaults' they do not (bench/studies/turning_fidelity.md,
  // turning fidelity).
  GroundShape ground_shape = PhysicsV1::kGroundShape;
  // Collisions between the robot's own bodies, as pybullet's
  // URDF_USE_SELF_COLLISION (which the public Minitaur environment turns on by
  // default): every pair collides except a body and its parent body, and the
  // two lower legs of a leg, which the knee loop joins at the toe (pybullet
  // checks that pair; 5 mm apart, they never touch). With the URDF's 26 links
  // this is pybullet's rule. Merged fixed links exempt more: a merged body and
  // its parent hold URDF links that pybullet lets touch, e.g. an upper leg
  // (in its motor's body) and its chassis plate (in the base's). pybullet's
  // contact there shapes several gaits; checked between a body and its
  // parent, Bullet's contact on one multibody answers differently and the
  // gaits fall apart (bench/studies/turning_fidelity.md), so it is left out.
  // Costs narrow-phase tests of nearby pairs.
  bool self_collision = PhysicsV1::kSelfCollision;
  // Bullet's implicit friction cone: the two friction rows of a contact solved
  // together and clipped to a circle of radius mu N. Off, each row is clipped
  // to +-mu N on its own (a square), as in the public Minitaur environment
  // (enableConeFriction=0). It is the main difference between our gaits and
  // the public simulator's (bench/studies/turning_fidelity.md); v1: on.
  bool cone_friction = false;

  bool IsValid(std::string* error) const;
};

// The public environment's "accurate" DC motor model, in position mode.
struct MotorOptions {
  double kp = 1.0;          // PWM per rad
  double kd = 0.015;        // PWM per rad/s
  double voltage_v = 16.0;  // supply
  double resistance_ohm = 0.186;
  double torque_constant_nm_per_a = 0.0954;  // also the back-EMF constant, V s/rad
  double viscous_damping = 0.0;              // V s/rad, added to the back-EMF term
  double voltage_clip_v = 50.0;              // net voltage clipped by the controller's diodes
  double observed_torque_limit_nm = 5.7;
  // Empirical current -> torque magnitude table (linear interpolation, held
  // at the last value).
  std::vector<double> current_table_a = {0, 10, 20, 30, 40, 50, 60};
  std::vector<double> torque_table_nm = {0, 1, 1.9, 2.45, 3.0, 3.25, 3.5};
  double strength_ratio = 1.0;  // scales the actual torque (motor weakness)

  bool IsValid(std::string* error) const;
};

struct SensorOptions {
  // Latency of the angles and velocities the motor's PD loop sees, s.
  double pd_latency_s = 0.003;
  // Latency of everything the policy sees (IMU, motor angles), s.
  double control_latency_s = 0.020;
  // Gaussian noise standard deviations, added to the policy's observations.
  double noise_motor_angle_rad = 0.0;
  double noise_motor_velocity_radps = 0.0;
  double noise_rpy_rad = 0.0;
  double noise_rate_radps = 0.0;

  bool IsValid(std::string* error) const;
};

struct SimOptions {
  ModelOptions model;
  PhysicsOptions physics;
  MotorOptions motor;
  SensorOptions sensors;
  // Low-level control period, s (the paper: 6 ms). Must be a whole number of
  // physics steps.
  double control_period_s = 0.006;
  // Time spent holding the reset pose before t = 0, s, so that the robot has
  // landed and settled when a rollout starts.
  double settle_s = 0.5;

  // Number of physics steps per control step; valid only when IsValid().
  int substeps() const;
  bool IsValid(std::string* error) const;

  // Named settings:
  //  "default"       the project's defaults (fast; standing and loops within 5% of high_fidelity, open-loop gaits 4-9%:
  //  bench/studies/fidelity.md) "high_fidelity" 1 ms step, 300 iterations, residual 1e-9, links as in the
  //                  URDF, solver as pybullet sets it (no contact warm start, no
  //                  friction anchors)
  //  "pybullet"      as the public pybullet environment builds it: 26 links,
  //                  2 ms step, 60 iterations, 10 ms control step, no friction
  //                  cone, self-collision, damping 0.04, its ground box and
  //                  inertia rule, 0.2 s of settling (bench/studies/turning_fidelity.md, turning
  //                  fidelity)
  //  "v1"            the defaults before the turning fidelity study (friction
  //                  cone, plane ground): what the committed results ran with
  static SimOptions Preset(const std::string& name);
  // `o` with what v1 had of the settings the turning fidelity study changed
  // (friction cone on, no self-collision, the plane ground, no body damping,
  // inertia from the collision shapes, 0.5 s of settling), the rest kept:
  // Preset("v1") is the defaults so, and the fidelity study's "pybullet
  // preset before this study" the pybullet preset so.
  static SimOptions WithV1Contact(SimOptions o);
  static std::vector<std::string> PresetNames();
};

// The options' one field list (a simulation config's sections model,
// physics, motor, sensors, and control_period_s and settle_s at the top
// level), for every reader and writer: io/sim_config reads and writes it as
// YAML through YamlFields. A visitor has Field(key, T*) for each field type,
// Enum(key, E*, names) and Section(key, visit).
template <class Fields>
void VisitSimOptions(Fields& f, SimOptions* o) {
  // A physics section read without a preset starts from v1's values of the
  // fields added since (see PhysicsV1).
  const bool physics_is_v1 = f.reading() && f.Has("physics") && !f.Has("preset");
  // Such a field is read when present (absent: v1's value, above) and
  // always written.
  auto since_v1 = [](Fields& p, const char* key, auto* v, auto /*v1*/, auto visit) {
    if (!p.reading() || p.Has(key)) visit(p, key, v);
  };
  f.Section("model", [&](Fields& m) {
    m.Field("merge_fixed_links", &o->model.merge_fixed_links);
    m.Enum("inertia", &o->model.inertia,
           {{"collision_shapes", InertiaSource::kCollisionShapes},
            {"file", InertiaSource::kFile},
            {"pybullet", InertiaSource::kPybullet}});
    m.Enum("ground_contact", &o->model.ground_contact,
           {{"all", GroundContact::kAll},
            {"legs_and_body", GroundContact::kLegsAndBody},
            {"lower_legs", GroundContact::kLowerLegs}});
    m.Field("urdf_file", &o->model.urdf_file);
    m.Field("payload_kg", &o->model.payload_kg);
    m.Field("payload_position_m", &o->model.payload_position_m);
  });
  f.Section("physics", [&](Fields& p) {
    PhysicsOptions& x = o->physics;
    p.Field("time_step_s", &x.time_step_s);
    p.Field("solver_iterations", &x.solver_iterations);
    p.Field("residual_threshold", &x.residual_threshold);
    p.Field("erp2", &x.erp2);
    p.Field("friction_erp", &x.friction_erp);
    p.Field("linear_slop", &x.linear_slop);
    p.Field("warmstarting_factor", &x.warmstarting_factor);
    p.Field("warmstarting", &x.warmstarting);
    p.Field("articulated_warmstarting_factor", &x.articulated_warmstarting_factor);
    p.Field("friction_anchors", &x.friction_anchors);
    p.Field("loop_erp", &x.loop_erp);
    p.Field("loop_inner_iterations", &x.loop_inner_iterations);
    p.Field("gravity_mps2", &x.gravity_mps2);
    p.Field("body_damping", &x.body_damping);
    p.Field("planar_loops", &x.planar_loops);
    p.Field("loop_max_impulse", &x.loop_max_impulse);
    p.Field("ground_friction", &x.ground_friction);
    p.Field("ground_restitution", &x.ground_restitution);
    p.Field("soft_contact", &x.soft_contact);
    if (physics_is_v1) {
      x.ground_shape = PhysicsV1::kGroundShape;
      x.self_collision = PhysicsV1::kSelfCollision;
      x.cone_friction = PhysicsV1::kConeFriction;
    }
    since_v1(p, "ground_shape", &x.ground_shape, PhysicsV1::kGroundShape, [](Fields& q, const char* k, GroundShape* v) {
      q.Enum(k, v, {{"plane", GroundShape::kPlane}, {"box", GroundShape::kBox}});
    });
    auto field = [](Fields& q, const char* k, bool* v) { q.Field(k, v); };
    since_v1(p, "self_collision", &x.self_collision, PhysicsV1::kSelfCollision, field);
    since_v1(p, "cone_friction", &x.cone_friction, PhysicsV1::kConeFriction, field);
  });
  f.Section("motor", [&](Fields& m) {
    MotorOptions& x = o->motor;
    m.Field("kp", &x.kp);
    m.Field("kd", &x.kd);
    m.Field("voltage_v", &x.voltage_v);
    m.Field("resistance_ohm", &x.resistance_ohm);
    m.Field("torque_constant_nm_per_a", &x.torque_constant_nm_per_a);
    m.Field("viscous_damping", &x.viscous_damping);
    m.Field("voltage_clip_v", &x.voltage_clip_v);
    m.Field("observed_torque_limit_nm", &x.observed_torque_limit_nm);
    m.Field("current_table_a", &x.current_table_a);
    m.Field("torque_table_nm", &x.torque_table_nm);
    m.Field("strength_ratio", &x.strength_ratio);
  });
  f.Section("sensors", [&](Fields& s) {
    SensorOptions& x = o->sensors;
    s.Field("pd_latency_s", &x.pd_latency_s);
    s.Field("control_latency_s", &x.control_latency_s);
    s.Field("noise_motor_angle_rad", &x.noise_motor_angle_rad);
    s.Field("noise_motor_velocity_radps", &x.noise_motor_velocity_radps);
    s.Field("noise_rpy_rad", &x.noise_rpy_rad);
    s.Field("noise_rate_radps", &x.noise_rate_radps);
  });
  f.Field("control_period_s", &o->control_period_s);
  f.Field("settle_s", &o->settle_s);
}

}  // namespace hrlq
