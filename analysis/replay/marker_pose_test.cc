#include "replay/marker_pose.h"

#include <gtest/gtest.h>

#include "core/random.h"
#include "replay/emulator.h"

namespace hrlq::replay {
namespace {

logs::MocapFrame FrameAt(const logs::MarkerLayout& l, const Eigen::Quaterniond& q, const Eigen::Vector3d& t,
                         double noise_m, Rng* rng) {
  logs::MocapFrame f;
  for (size_t i = 0; i < l.ids.size(); ++i) {
    logs::MarkerObservation m;
    m.id = l.ids[i];
    m.position = q * l.body_positions[i] + t;
    for (int k = 0; k < 3; ++k) m.position[k] += noise_m * rng->Normal();
    f.markers.push_back(m);
  }
  return f;
}

TEST(MarkerPose, RecoversPoseFromNoisyMarkers) {
  const logs::MarkerLayout l = SyntheticMarkerLayout();
  Rng rng(3);
  MarkerPoseOptions o;
  std::string err;
  ASSERT_TRUE(o.IsValid(&err)) << err;
  double worst_pos = 0, worst_yaw = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Quaterniond q = Eigen::AngleAxisd(rng.Uniform(-3, 3), Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(rng.Uniform(-0.2, 0.2), Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(rng.Uniform(-0.2, 0.2), Eigen::Vector3d::UnitX());
    const Eigen::Vector3d t(rng.Uniform(-3, 3), rng.Uniform(-3, 3), 0.2);
    const MarkerPose p = SolveMarkerPose(FrameAt(l, q, t, 0.0015, &rng), l, o);
    ASSERT_TRUE(p.valid);
    EXPECT_EQ(p.markers, 8);
    worst_pos = std::max(worst_pos, (p.position - t).norm());
    worst_yaw = std::max(worst_yaw, p.orientation.angularDistance(q));
  }
  // 1.5 mm marker noise over 8 markers spread over 0.35 m.
  EXPECT_LT(worst_pos, 0.003);
  EXPECT_LT(worst_yaw, 0.02);
}

TEST(MarkerPose, RobustToAWrongMarkerAndFlagsIt) {
  const logs::MarkerLayout l = SyntheticMarkerLayout();
  Rng rng(4);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d t(1, 2, 0.2);
  logs::MocapFrame f = FrameAt(l, q, t, 0.0005, &rng);
  f.markers[2].position += Eigen::Vector3d(0.08, -0.05, 0.0);  // a reflection
  MarkerPoseOptions robust;
  const MarkerPose p = SolveMarkerPose(f, l, robust);
  EXPECT_EQ(p.outliers, 1);
  EXPECT_LT((p.position - t).norm(), 0.004);
  MarkerPoseOptions plain;
  plain.max_iterations = 0;  // the least-squares start alone
  const MarkerPose ls = SolveMarkerPose(f, l, plain);
  EXPECT_GT((ls.position - t).norm(), 2 * (p.position - t).norm());
}

TEST(MarkerPose, TooFewMarkersIsNoPose) {
  const logs::MarkerLayout l = SyntheticMarkerLayout();
  Rng rng(5);
  logs::MocapFrame f = FrameAt(l, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), 0, &rng);
  f.markers.resize(2);
  const MarkerPose p = SolveMarkerPose(f, l, MarkerPoseOptions{});
  EXPECT_FALSE(p.valid);
  EXPECT_EQ(p.markers, 2);
}

}  // namespace
}  // namespace hrlq::replay
