// The project's Minitaur description against the facts of the public model
// (bulletphysics/bullet3 data/quadruped/minitaur.urdf; see src/sim/minitaur.urdf).
// The expected values below are those facts; when the public file itself is
// reachable (HRLQ_REFERENCE_URDF, or ../shared/reference/minitaur/ beside the
// repository), every mass, joint origin, axis and collision size is also
// compared with it one by one.
#include "sim/robot_description.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "sim/robot_model.h"

namespace hrlq {
namespace {

// Pose of a link in the root link frame with all joints at zero.
Eigen::Isometry3d PoseInRoot(const RobotDescription& d, int link) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  while (link != 0) {
    const JointDescription* j = nullptr;
    for (const auto& jd : d.joints)
      if (jd.child == link) j = &jd;
    if (!j) break;
    t = j->origin * t;
    link = j->parent;
  }
  return t;
}

const RobotDescription& Ours() {
  static const RobotDescription d = LoadMinitaurDescription();
  return d;
}

TEST(RobotDescription, MassesMatchThePublicModel) {
  const auto& d = Ours();
  EXPECT_EQ(d.links.size(), 27u);
  EXPECT_NEAR(d.TotalMass(), 6.0, 1e-12);
  for (const auto& l : d.links) {
    double expected = 0;
    if (l.name == "base_chassis_link")
      expected = 3.0;
    else if (l.name.rfind("chassis_", 0) == 0)
      expected = 0.1;
    else if (l.name.rfind("motor_", 0) == 0)
      expected = 0.25;
    else if (l.name.rfind("upper_leg_", 0) == 0 || l.name.rfind("lower_leg_", 0) == 0)
      expected = 0.05;
    EXPECT_DOUBLE_EQ(l.mass_kg, expected) << l.name;
  }
}

TEST(RobotDescription, LegSegmentLengths) {
  const auto& d = Ours();
  // Lower legs (collision bar lengths) differ per leg in the public model.
  const std::map<std::string, double> lower = {{"front_leftL", 0.198}, {"front_leftR", 0.2},    {"back_leftL", 0.2},
                                               {"back_leftR", 0.2032}, {"front_rightL", 0.198}, {"front_rightR", 0.2},
                                               {"back_rightL", 0.2},   {"back_rightR", 0.2032}};
  for (const auto& [leg, len] : lower) {
    const auto& ll = d.links[d.FindLink("lower_leg_" + leg + "_link")];
    ASSERT_EQ(ll.collisions.size(), 1u);
    EXPECT_DOUBLE_EQ(ll.collisions[0].box_size.z(), len) << leg;
    EXPECT_NEAR(ll.collisions[0].origin.translation().z(), 0.1, 1e-15) << leg;
    const auto& ul = d.links[d.FindLink("upper_leg_" + leg + "_link")];
    EXPECT_DOUBLE_EQ(ul.collisions.at(0).box_size.z(), 0.11) << leg;
    // Motor axis to knee axis: 0.115 m in the plane of the leg (hip offset
    // (0, 0.06, -0.015) then knee offset (0, 0.01, 0.055) rotated by -pi/2 about x).
    const int motor = d.FindLink("motor_" + leg + "_link");
    const int knee_child = d.FindLink("lower_leg_" + leg + "_link");
    const Eigen::Vector3d knee_in_motor = (PoseInRoot(d, motor).inverse() * PoseInRoot(d, knee_child)).translation();
    EXPECT_NEAR(knee_in_motor.head<2>().norm(), 0.115, 1e-4) << leg;  // rpy 1.57075 is not exactly pi/2
  }
}

TEST(RobotDescription, MotorPositionsAndAxes) {
  const auto& d = Ours();
  const double c = std::cos(0.0872665), s = std::sin(0.0872665);
  struct M {
    const char* name;
    double x, side, y_local;
    double axis_sign;  // +1: motor axis along +y of the side plate, -1: along -y
  };
  // y_local: offset in the side plate; side plate at y = +-0.1 rolled by +-5 degrees.
  const M motors[] = {{"front_leftL", 0.21, 1, 0.025, 1},  {"front_leftR", 0.21, 1, -0.04, -1},
                      {"back_leftL", -0.21, 1, 0.025, 1},  {"back_leftR", -0.21, 1, -0.04, -1},
                      {"front_rightL", 0.21, -1, 0.04, 1}, {"front_rightR", 0.21, -1, -0.025, -1},
                      {"back_rightL", -0.21, -1, 0.04, 1}, {"back_rightR", -0.21, -1, -0.025, -1}};
  for (const auto& m : motors) {
    const int link = d.FindLink(std::string("motor_") + m.name + "_link");
    ASSERT_GE(link, 0) << m.name;
    const Eigen::Isometry3d p = PoseInRoot(d, link);
    const double roll_sign = m.side;  // left plate rolled +5 deg, right -5 deg
    EXPECT_NEAR(p.translation().x(), m.x, 1e-12) << m.name;
    EXPECT_NEAR(p.translation().y(), 0.1 * m.side + m.y_local * c, 1e-12) << m.name;
    EXPECT_NEAR(p.translation().z(), m.y_local * s * roll_sign, 1e-12) << m.name;
    int j = d.FindJoint(std::string("motor_") + m.name + "_joint");
    ASSERT_GE(j, 0);
    EXPECT_EQ(d.joints[j].type, JointDescription::Type::kContinuous);
    const Eigen::Vector3d axis = p.linear() * d.joints[j].axis;
    // Axis along the plate's y (rolled 5 degrees): (0, cos, sin*roll) times the
    // sign. The file writes pi/2 as 1.57075 (4.6e-5 rad short), hence 1e-4.
    EXPECT_NEAR(axis.x(), 0.0, 1e-4) << m.name;
    EXPECT_NEAR(axis.y(), m.axis_sign * c, 1e-4) << m.name;
    EXPECT_NEAR(axis.z(), m.axis_sign * s * roll_sign, 1e-4) << m.name;
  }
  // Knee joints: revolute about the lower leg's y axis, no limits.
  for (const char* k : MinitaurLayout::kKneeJointNames) {
    const int j = d.FindJoint(k);
    ASSERT_GE(j, 0) << k;
    EXPECT_EQ(d.joints[j].type, JointDescription::Type::kRevolute);
    EXPECT_FALSE(d.joints[j].has_limits) << k;
    EXPECT_NEAR((d.joints[j].axis - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-15);
  }
}

TEST(RobotDescription, InertiaTagsEqualTheCollisionShapeRule) {
  const RobotDescription file = LoadMinitaurDescription("", InertiaSource::kFile);
  const RobotDescription computed = LoadMinitaurDescription("", InertiaSource::kCollisionShapes);
  ASSERT_EQ(file.links.size(), computed.links.size());
  for (size_t i = 0; i < file.links.size(); ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(file.links[i].inertia(k, k), computed.links[i].inertia(k, k),
                  1e-6 * computed.links[i].inertia(k, k) + 1e-15)
          << file.links[i].name;
  // The base as pybullet computes it (SIMULATION.md): 0.0241, 0.0289, 0.0504.
  const auto& base = computed.links[0];
  EXPECT_NEAR(base.inertia(0, 0), 0.0241, 5e-5);
  EXPECT_NEAR(base.inertia(1, 1), 0.0289, 5e-5);
  EXPECT_NEAR(base.inertia(2, 2), 0.0504, 5e-5);
  // A link without collision shape gets that of an empty 2 mm box.
  const auto& bare = computed.links[computed.FindLink("motor_front_leftR_link")];
  EXPECT_NEAR(bare.inertia(0, 0), 0.25 / 12 * 2 * 0.002 * 0.002, 1e-15);
}

// pybullet's own rule: a link whose one shape sits at its inertial frame gets
// the bare shape's inertia. These are the values pybullet reports for the
// Minitaur (getDynamicsInfo, pybullet 3.2.7): motors 2.00747e-4 / 3.58827e-4,
// upper legs 5.08333e-5 / 8.33333e-7; the lower legs (shape off the link's
// origin) and the base (three shapes) as the compound rule.
TEST(RobotDescription, PybulletInertiaRuleGivesPybulletsValues) {
  const RobotDescription py = LoadMinitaurDescription("", InertiaSource::kPybullet);
  const RobotDescription compound = LoadMinitaurDescription("", InertiaSource::kCollisionShapes);
  const auto& motor = py.links[py.FindLink("motor_front_rightR_link")];
  // (pybullet's values as it reports them, to 7 digits.)
  EXPECT_NEAR(motor.inertia(0, 0), 2.007466586368e-4, 2e-11);
  EXPECT_NEAR(motor.inertia(1, 1), 2.007466586368e-4, 2e-11);
  EXPECT_NEAR(motor.inertia(2, 2), 3.588266523136e-4, 2e-11);
  const auto& upper = py.links[py.FindLink("upper_leg_front_rightR_link")];
  EXPECT_NEAR(upper.inertia(0, 0), 5.0833333e-5, 1e-12);
  EXPECT_NEAR(upper.inertia(2, 2), 8.3333333e-7, 1e-12);
  for (const char* same :
       {"lower_leg_front_rightR_link", "base_chassis_link", "chassis_left", "motor_front_leftR_link"}) {
    const int i = py.FindLink(same);
    EXPECT_NEAR((py.links[i].inertia - compound.links[i].inertia).norm(), 0, 1e-15) << same;
  }
  EXPECT_GT((motor.inertia - compound.links[compound.FindLink("motor_front_rightR_link")].inertia).norm(), 1e-6);
}

TEST(RobotDescription, ContactTagsAreRead) {
  const auto& d = Ours();
  const auto& ll = d.links[d.FindLink("lower_leg_front_leftL_link")];
  EXPECT_TRUE(ll.contact.present);
  EXPECT_DOUBLE_EQ(ll.contact.lateral_friction, 1.0);
  EXPECT_DOUBLE_EQ(ll.contact.stiffness, 10000.0);
  EXPECT_DOUBLE_EQ(ll.contact.damping, 10.0);
  EXPECT_FALSE(d.links[0].contact.present);
}

std::string ReferenceUrdf() {
  if (const char* e = std::getenv("HRLQ_REFERENCE_URDF")) return e;
  const auto p = std::filesystem::path(HRLQ_SOURCE_DIR).parent_path() / "shared/reference/minitaur/minitaur.urdf";
  return std::filesystem::exists(p) ? p.string() : "";
}

TEST(RobotDescription, EqualsThePublicFileWhereItMatters) {
  const std::string ref_path = ReferenceUrdf();
  if (ref_path.empty()) GTEST_SKIP() << "public minitaur.urdf not reachable; set HRLQ_REFERENCE_URDF";
  std::ifstream in(ref_path);
  std::stringstream ss;
  ss << in.rdbuf();
  const RobotDescription ref = ParseUrdf(ss.str(), ref_path, InertiaSource::kCollisionShapes);
  const auto& ours = Ours();
  ASSERT_EQ(ref.links.size(), ours.links.size());
  ASSERT_EQ(ref.joints.size(), ours.joints.size());
  for (const auto& rl : ref.links) {
    const int i = ours.FindLink(rl.name);
    ASSERT_GE(i, 0) << rl.name;
    const auto& ol = ours.links[i];
    EXPECT_DOUBLE_EQ(ol.mass_kg, rl.mass_kg) << rl.name;
    EXPECT_NEAR((ol.com - rl.com).norm(), 0, 1e-15) << rl.name;
    ASSERT_EQ(ol.collisions.size(), rl.collisions.size()) << rl.name;
    for (size_t k = 0; k < rl.collisions.size(); ++k) {
      EXPECT_EQ(ol.collisions[k].kind, rl.collisions[k].kind) << rl.name;
      EXPECT_NEAR((ol.collisions[k].box_size - rl.collisions[k].box_size).norm(), 0, 1e-15) << rl.name;
      EXPECT_DOUBLE_EQ(ol.collisions[k].radius_m, rl.collisions[k].radius_m) << rl.name;
      EXPECT_DOUBLE_EQ(ol.collisions[k].length_m, rl.collisions[k].length_m) << rl.name;
      EXPECT_TRUE(ol.collisions[k].origin.isApprox(rl.collisions[k].origin, 1e-12)) << rl.name;
    }
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(ol.inertia(a, a), rl.inertia(a, a), 1e-12) << rl.name;  // same rule on both
    EXPECT_EQ(ol.contact.present, rl.contact.present) << rl.name;
  }
  for (const auto& rj : ref.joints) {
    const int j = ours.FindJoint(rj.name);
    ASSERT_GE(j, 0) << rj.name;
    const auto& oj = ours.joints[j];
    EXPECT_EQ(oj.type, rj.type) << rj.name;
    EXPECT_EQ(ours.links[oj.parent].name, ref.links[rj.parent].name) << rj.name;
    EXPECT_EQ(ours.links[oj.child].name, ref.links[rj.child].name) << rj.name;
    EXPECT_TRUE(oj.origin.isApprox(rj.origin, 1e-12)) << rj.name;
    if (rj.type != JointDescription::Type::kFixed) {
      EXPECT_NEAR((oj.axis - rj.axis).norm(), 0, 1e-15) << rj.name;
    }
  }
}

TEST(RobotDescription, MalformedUrdfIsAnInputError) {
  try {
    ParseUrdf("<robot name='x'><link name='a'>", "bad.urdf");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.urdf"), std::string::npos) << e.what();
  }
  // A valid URDF that is not a Minitaur is refused by the model.
  const RobotDescription tiny = ParseUrdf(
      "<robot name='x'><link name='a'><inertial><mass value='1'/>"
      "<inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/></inertial></link></robot>",
      "tiny.urdf");
  EXPECT_EQ(tiny.links.size(), 1u);
  try {
    RobotModel::FromDescription(tiny, ModelOptions{});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("motor_front_leftL_joint"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hrlq
