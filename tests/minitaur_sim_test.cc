#include "sim/minitaur_sim.h"

#include <gtest/gtest.h>

#include <sstream>
#include <thread>

#include "core/error.h"
#include "sim/motor_commands.h"
#include "sim/open_loop_gait.h"

namespace hrlq {
namespace {

std::shared_ptr<const RobotModel> Model(const SimOptions& o = SimOptions()) { return RobotModel::Create(o.model); }

TEST(SimOptions, DefaultsAndPresetsAreValid) {
  std::string err;
  for (const auto& name : SimOptions::PresetNames())
    EXPECT_TRUE(SimOptions::Preset(name).IsValid(&err)) << name << ": " << err;
  EXPECT_EQ(SimOptions().substeps(), 3);  // 6 ms control period of 2 ms physics steps
}

TEST(SimOptions, ControlPeriodMustBeWholePhysicsSteps) {
  SimOptions o;
  o.control_period_s = 0.005;  // 2.5 steps of 2 ms
  std::string err;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_NE(err.find("control_period_s"), std::string::npos) << err;
  EXPECT_THROW(MinitaurSim(Model(o), o), InputError);
}

// Standing at the reset pose for 5 s: base height 0.156 m (0.1564 m with the
// URDF's soft contact, as pybullet; 0.1575 m with rigid contact) and no drift.
TEST(MinitaurSim, StandsStillAtTheResetPose) {
  SimOptions o;
  MinitaurSim sim(Model(o), o);
  sim.Reset();
  const Eigen::Vector3d start = sim.TrueBase().position;
  double max_gap = 0;
  while (sim.time_s() < 5.0) {
    sim.Step(Vec8::Constant(MinitaurLayout::kResetMotorAngle));
    max_gap = std::max(max_gap, sim.world().LoopClosureError());
    ASSERT_FALSE(sim.HasFallen()) << "t = " << sim.time_s();
  }
  const BaseState b = sim.TrueBase();
  EXPECT_GT(b.position.z(), 0.150);
  EXPECT_LT(b.position.z(), 0.163);
  EXPECT_LT((b.position - start).head<2>().norm(), 0.01);
  EXPECT_LT(std::abs(sim.TrueRollPitchYaw()[0]), 0.02);
  EXPECT_LT(std::abs(sim.TrueRollPitchYaw()[1]), 0.02);
  EXPECT_LT(max_gap, 1e-3);  // knee loops stay closed within a millimetre
}

TEST(MinitaurSim, SineGaitWalksForward) {
  SimOptions o;
  MinitaurSim sim(Model(o), o);
  sim.Reset();
  SineGaitOptions g;
  while (sim.time_s() < 5.0) {
    sim.Step(SineGaitCommand(g, sim.time_s()));
    ASSERT_FALSE(sim.HasFallen()) << "t = " << sim.time_s();
  }
  const BaseState b = sim.TrueBase();
  EXPECT_GT(b.position.x(), 1.0);  // about 0.4 m/s at 2 Hz
  EXPECT_LT(std::abs(b.position.y()), 0.3 * b.position.x());
}

std::string RunGait(const SimOptions& o, std::shared_ptr<const RobotModel> model, double duration) {
  MinitaurSim sim(model, o);
  sim.Reset();
  SineGaitOptions g;
  std::ostringstream out;
  RunOpenLoop(
      sim, [&](double t) { return SineGaitCommand(g, t); }, duration, out);
  return out.str();
}

TEST(MinitaurSim, SameInputsGiveBitIdenticalTrajectories) {
  SimOptions o;
  auto model = Model(o);
  const std::string a = RunGait(o, model, 1.5);
  const std::string b = RunGait(o, model, 1.5);
  EXPECT_EQ(a, b);
  EXPECT_GT(a.size(), 10000u);
  // Also when two rollouts run at the same time on two threads, sharing the model.
  std::string c, d;
  std::thread t1([&] { c = RunGait(o, model, 1.5); });
  std::thread t2([&] { d = RunGait(o, model, 1.5); });
  t1.join();
  t2.join();
  EXPECT_EQ(a, c);
  EXPECT_EQ(a, d);
}

TEST(MinitaurSim, ResetStartsAFreshEpisode) {
  SimOptions o;
  MinitaurSim sim(Model(o), o);
  sim.Reset();
  SineGaitOptions g;
  auto run = [&] {
    std::ostringstream out;
    RunOpenLoop(
        sim, [&](double t) { return SineGaitCommand(g, t); }, 0.6, out);
    return out.str();
  };
  sim.Reset();
  const std::string first = run();
  sim.Reset();
  EXPECT_EQ(run(), first);
}

TEST(MinitaurSim, ObservationsAreDelayedByTheControlLatency) {
  SimOptions o;
  o.sensors.control_latency_s = 0.012;  // exactly 6 physics steps, 2 control steps
  o.sensors.pd_latency_s = 0;
  MinitaurSim sim(Model(o), o);
  sim.Reset();
  SineGaitOptions g;
  std::vector<Vec8> truth;
  for (int i = 0; i < 100; ++i) {
    sim.Step(SineGaitCommand(g, sim.time_s()));
    truth.push_back(sim.TrueMotorAngles());
    if (i >= 2) {
      const Vec8 seen = sim.Observe().motor_angles;
      EXPECT_LT((seen - truth[i - 2]).cwiseAbs().maxCoeff(), 1e-12) << i;
    }
  }
  // Half a physics step of latency blends the two neighbouring samples.
  o.sensors.control_latency_s = 0.001;
  MinitaurSim half(Model(o), o);
  half.Reset();
  half.Step(Vec8::Constant(M_PI / 2));
  EXPECT_TRUE(half.Observe().motor_angles.allFinite());
}

TEST(MinitaurSim, NoiseIsSeededAndOnlyInTheObservation) {
  SimOptions o;
  o.sensors.noise_rpy_rad = 0.01;
  o.sensors.noise_motor_angle_rad = 0.01;
  auto model = Model(o);
  MinitaurSim a(model, o, 1), b(model, o, 1), c(model, o, 2);
  a.Reset();
  b.Reset();
  c.Reset();
  for (int i = 0; i < 10; ++i) {
    const Vec8 cmd = Vec8::Constant(M_PI / 2);
    a.Step(cmd);
    b.Step(cmd);
    c.Step(cmd);
  }
  EXPECT_EQ(a.Observe().roll, b.Observe().roll);
  EXPECT_NE(a.Observe().roll, c.Observe().roll);
  // Truth does not depend on the noise.
  EXPECT_EQ(a.TrueBase().position, c.TrueBase().position);
}

TEST(MinitaurSim, MergingFixedLinksKeepsMassAndCentreOfMass) {
  SimOptions merged, split;
  split.model.merge_fixed_links = false;
  auto m1 = Model(merged), m2 = Model(split);
  EXPECT_EQ(m1->num_links(), 16);
  EXPECT_EQ(m2->num_links(), 26);
  EXPECT_NEAR(m1->total_mass(), m2->total_mass(), 1e-12);
  World w1(m1, merged.physics), w2(m2, split.physics);
  EXPECT_LT((w1.CenterOfMass() - w2.CenterOfMass()).norm(), 1e-12);
  // Every URDF link frame is where it should be in both.
  for (const auto& l : m2->description().links)
    EXPECT_TRUE(w1.LinkPose(l.name).isApprox(w2.LinkPose(l.name), 1e-9)) << l.name;
  // And the dynamics agree: after 1 s of standing the heights match closely.
  MinitaurSim s1(m1, merged), s2(m2, split);
  s1.Reset();
  s2.Reset();
  for (int i = 0; i < 166; ++i) {
    s1.Step(Vec8::Constant(M_PI / 2));
    s2.Step(Vec8::Constant(M_PI / 2));
  }
  EXPECT_NEAR(s1.TrueBase().position.z(), s2.TrueBase().position.z(), 5e-4);
}

TEST(MinitaurSim, ResetPoseMatchesThePublicEnvironment) {
  SimOptions o;
  o.settle_s = 0;
  MinitaurSim sim(Model(o), o);
  sim.Reset();
  const Vec8 q = sim.TrueMotorAngles();
  for (int k = 0; k < 8; ++k) EXPECT_NEAR(q[k], M_PI / 2, 1e-12);
  const Vec8 knees = sim.world().KneeJointAngles();
  for (int k = 0; k < 8; ++k) EXPECT_NEAR(knees[k], MinitaurLayout::kMotorDirection[k] * -2.1834, 1e-12);
  EXPECT_NEAR(sim.TrueBase().position.z(), 0.2, 1e-12);
  // The loops are nearly closed in that pose (the public numbers are rounded).
  EXPECT_LT(sim.world().LoopClosureError(), 2e-3);
}

TEST(MinitaurSim, FallsWhenTheLegsGiveWay) {
  SimOptions o;
  o.motor.strength_ratio = 0.0;  // limp motors
  MinitaurSim sim(Model(o), o);
  sim.Reset();
  bool fell = false;
  for (int i = 0; i < 300 && !fell; ++i) {
    sim.Step(Vec8::Constant(M_PI / 2));
    fell = sim.HasFallen();
  }
  EXPECT_TRUE(fell);
}

// Sweeps the front-left leg backwards (its two motors turned in opposite
// joint directions, under a PD torque, no gravity, the robot in the air)
// through where the base's left side box is, and returns the deepest a point
// of its lower legs got inside that box, m, and the most self-contact points
// seen.
std::pair<double, int> SweepLegThroughTheBody(bool self_collision, bool merge_fixed_links) {
  ModelOptions mo;
  mo.merge_fixed_links = merge_fixed_links;
  auto model = RobotModel::Create(mo);
  PhysicsOptions po;
  po.gravity_mps2 = 0;
  po.self_collision = self_collision;
  World w(model, po);
  w.SetResetPose();
  // The base's side box on the left (+y) from the description, in the base link frame.
  const LinkDescription& base = model->description().links[0];
  const CollisionShape* box = nullptr;
  for (const auto& c : base.collisions)
    if (c.kind == CollisionShape::Kind::kBox && c.origin.translation().y() > 0.05) box = &c;
  EXPECT_NE(box, nullptr);
  if (!box) return {0, 0};
  const Vec8 q0 = w.MotorJointAngles();
  double deepest = 0;
  int contacts = 0;
  for (int i = 0; i < 750; ++i) {  // 1.5 s at 2 rad/s
    Vec8 target = q0;
    target[0] += 2.0 * w.time_s();
    target[1] -= 2.0 * w.time_s();
    const Vec8 tau = (2.0 * (target - w.MotorJointAngles()) - 0.05 * w.MotorJointVelocities()).cwiseMax(-3).cwiseMin(3);
    w.SetMotorTorques(tau);
    w.Step();
    const Eigen::Isometry3d in_box = (w.LinkPose(base.name) * box->origin).inverse();
    for (const char* leg : {"lower_leg_front_leftL_link", "lower_leg_front_leftR_link"})
      for (int k = 0; k <= 20; ++k) {
        const Eigen::Vector3d p = in_box * (w.LinkPose(leg) * Eigen::Vector3d(0, 0, 0.01 * k));
        deepest = std::max(deepest, (0.5 * box->box_size - p.cwiseAbs()).minCoeff());
      }
    contacts = std::max(contacts, w.SelfContacts());
  }
  return {deepest, contacts};
}

// Without self-collision the lower legs pass through the body; with it they
// are stopped at its surface, with pybullet's 26 links and with merged ones.
TEST(World, SelfCollisionStopsALegThatWouldPassThroughTheBody) {
  for (bool merged : {true, false}) {
    const auto [through, none] = SweepLegThroughTheBody(false, merged);
    EXPECT_GT(through, 0.02) << "merged " << merged;  // the box is 0.05 m high: through its middle
    EXPECT_EQ(none, 0);
    const auto [deepest, contacts] = SweepLegThroughTheBody(true, merged);
    EXPECT_LT(deepest, 0.002) << "merged " << merged;
    EXPECT_GT(contacts, 0);
  }
}

// Standing with self-collision on: the upper legs rest against the chassis
// plates (as in pybullet) but nothing is pushed apart: the same height as
// without, within a millimetre, and no fall.
TEST(World, SelfCollisionStandsAsWithout) {
  double height[2] = {0, 0};
  for (bool sc : {false, true}) {
    SimOptions o;
    o.physics.self_collision = sc;
    MinitaurSim sim(Model(o), o);
    sim.Reset();
    for (int i = 0; i < 300; ++i) {
      sim.Step(Vec8::Constant(MinitaurLayout::kResetMotorAngle));
      ASSERT_FALSE(sim.HasFallen()) << "self_collision " << sc << ", step " << i;
    }
    EXPECT_GT(sim.world().GroundContacts(), 0);
    if (!sc) {
      EXPECT_EQ(sim.world().SelfContacts(), 0);
    }
    height[sc] = sim.TrueBase().position.z();
  }
  EXPECT_NEAR(height[1], height[0], 1e-3);
}

// Bullet's friction cone, the ground box and pybullet's inertia rule each
// change a walk (the options reach the simulation).
TEST(World, ContactOptionsChangeTheGait) {
  auto walk = [](const SimOptions& o) {
    MinitaurSim sim(Model(o), o);
    sim.Reset();
    SineGaitOptions g;
    while (sim.time_s() < 1.0) sim.Step(SineGaitCommand(g, sim.time_s()));
    return sim.TrueBase().position;
  };
  const SimOptions base;
  const Eigen::Vector3d p = walk(base);
  SimOptions cone = base;
  cone.physics.cone_friction = !base.physics.cone_friction;
  SimOptions ground = base;
  ground.physics.ground_shape =
      base.physics.ground_shape == GroundShape::kBox ? GroundShape::kPlane : GroundShape::kBox;
  SimOptions inertia = base;
  inertia.model.inertia =
      base.model.inertia == InertiaSource::kPybullet ? InertiaSource::kCollisionShapes : InertiaSource::kPybullet;
  for (const SimOptions* o : {&cone, &ground, &inertia}) EXPECT_GT((walk(*o) - p).norm(), 1e-6);
}

}  // namespace
}  // namespace hrlq
