#include "latent/latent_sweep.h"

#include <gtest/gtest.h>

#include "testing/temp_dir.h"

#include <cmath>
#include <filesystem>
#include <set>
#include <vector>

#include "control/policy_io.h"
#include "core/error.h"
#include "latent/stage_sweep.h"

namespace hrlq::latent {
namespace {

namespace fs = std::filesystem;

HierarchicalPolicy Latent(int k) {
  PolicySpec spec;
  spec.method = PolicyMethod::kLatent;
  spec.latent_dim = k;
  // The weights below are laid out for the per-leg TG's outputs (and keep the
  // robot on its feet for the test's 40 steps).
  spec.pmtg = PmtgOptions::PerLegDefaults();
  HierarchicalPolicy p(spec);
  // Latent 0 drives the left legs' outputs, latent 1 the right ones, so
  // that commands differ in how the robot moves.
  PolicyLevel ll = p.low_level();
  RowMatrixXd w = RowMatrixXd::Zero(16, ll.linear.inputs());
  for (int o = 0; o < 16; ++o) w(o, 12 + (o % 2)) = 0.3;
  ll.linear.SetWeights(w);
  p.SetLowLevel(ll);
  return p;
}

SweepOptions Small() {
  SweepOptions o;
  o.grid = 2;
  o.steps = 40;
  o.starts = 2;
  o.cube_samples = 0;
  return o;
}

TEST(LatentSweep, RefusesFlatPoliciesAndAxesPastK) {
  PolicySpec flat;
  flat.method = PolicyMethod::kFlat;
  EXPECT_THROW(RunLatentSweep(HierarchicalPolicy(flat), Small()), InputError);
  SweepOptions o = Small();
  o.axes = {0, 2};
  try {
    RunLatentSweep(Latent(2), o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "--axes");
    EXPECT_NE(std::string(e.what()).find("k = 2"), std::string::npos) << e.what();
  }
  o.axes = {1, 1};
  EXPECT_THROW(RunLatentSweep(Latent(2), o), InputError);
}

TEST(LatentSweep, SquareGridIsMeasuredAndThreadCountDoesNotMatter) {
  SweepOptions o = Small();
  const SweepResult a = RunLatentSweep(Latent(2), o);
  o.threads = 2;
  const SweepResult b = RunLatentSweep(Latent(2), o);
  ASSERT_EQ(a.points.size(), 4u);
  EXPECT_EQ(SweepCsv(a), SweepCsv(b));
  EXPECT_EQ(TracksCsv(a), TracksCsv(b));
  // Corners of the square, u across then v up.
  EXPECT_EQ(a.points[0].latent, Eigen::Vector2d(-1, -1));
  EXPECT_EQ(a.points[3].latent, Eigen::Vector2d(1, 1));
  for (const SweepPoint& p : a.points) {
    EXPECT_EQ(p.tracks.size(), 2u);
    EXPECT_GT(p.path_length_m, 0);
    EXPECT_GE(p.path_length_m + 1e-12, std::hypot(p.forward_m, p.left_m));
    EXPECT_NEAR(p.mean_speed_mps, p.path_length_m / (40 * 0.006), 0.05 * p.mean_speed_mps + 1e-9);
    EXPECT_TRUE(p.tracks[0].front().isZero());  // the start frame's origin
  }
  EXPECT_NE(a.points[0].path_length_m, a.points[3].path_length_m);  // commands matter
  ASSERT_EQ(a.summaries.size(), 1u);
  EXPECT_EQ(a.summaries[0].commands, 4);
}

TEST(LatentSweep, CubeSampleHasPrincipalDirections) {
  SweepOptions o = Small();
  o.starts = 1;
  o.steps = 30;
  o.cube_samples = 10;
  o.axes = {1, 3};
  const SweepResult r = RunLatentSweep(Latent(4), o);
  ASSERT_EQ(r.points.size(), 4u + 10u);
  EXPECT_EQ(r.points[1].latent, (Eigen::Vector4d(0, 1, 0, -1)).eval());  // axes 1 and 3 of the slice
  ASSERT_EQ(r.summaries.size(), 2u);
  const SweepSummary& cube = r.summaries[1];
  EXPECT_EQ(cube.set, SweepSet::kCube);
  EXPECT_NEAR(cube.direction_1.norm(), 1.0, 1e-9);
  EXPECT_NEAR(cube.direction_1.dot(cube.direction_2), 0.0, 1e-9);
  EXPECT_GE(cube.linear_r2, 0.0);
  EXPECT_LE(cube.linear_r2, 1.0 + 1e-12);
  for (const SweepPoint& p : r.points) {
    if (p.set == SweepSet::kCube) {
      EXPECT_LE(std::abs(p.u), std::sqrt(2.0) + 1e-9);
    }
  }
}

TEST(LatentSweep, CornersAddEveryVertexAfterTheRandomSample) {
  SweepOptions o = Small();
  o.starts = 1;
  o.steps = 20;
  o.cube_samples = 3;
  const SweepResult plain = RunLatentSweep(Latent(3), o);
  o.corners = true;
  const SweepResult r = RunLatentSweep(Latent(3), o);
  ASSERT_EQ(r.points.size(), plain.points.size() + 8u);
  for (size_t i = 0; i < plain.points.size(); ++i) EXPECT_EQ(r.points[i].latent, plain.points[i].latent);
  std::set<std::vector<double>> vertices;
  for (size_t i = plain.points.size(); i < r.points.size(); ++i) {
    EXPECT_EQ(r.points[i].set, SweepSet::kCube);
    EXPECT_EQ(r.points[i].latent.cwiseAbs(), Eigen::Vector3d::Ones());
    vertices.insert({r.points[i].latent[0], r.points[i].latent[1], r.points[i].latent[2]});
  }
  EXPECT_EQ(vertices.size(), 8u);
  EXPECT_EQ(r.summaries[1].commands, 3 + 8);
  o.cube_samples = 0;  // vertices alone still make a cube set
  EXPECT_EQ(RunLatentSweep(Latent(3), o).summaries.size(), 2u);
  EXPECT_NE(o.Problem(11), "");
  EXPECT_EQ(o.Problem(4), "");
}

TEST(LatentSweep, SummaryCountsTurnsAndLeavesFallsOut) {
  std::vector<SweepPoint> pts(4);
  pts[0].turning_rate_radps = 0.5, pts[0].mean_speed_mps = 0.2, pts[0].curvature_per_m = 2.5;
  pts[1].turning_rate_radps = -0.3, pts[1].mean_speed_mps = 0.1, pts[1].curvature_per_m = -3.0;
  pts[2].turning_rate_radps = 0.01, pts[2].mean_speed_mps = 0.3, pts[2].curvature_per_m = 0.03;
  pts[3].turning_rate_radps = 9.0, pts[3].fell_fraction = 1.0, pts[3].curvature_per_m = 50;
  const SweepSummary s = Summarise(pts, SweepSet::kSlice, 0.05);
  EXPECT_EQ(s.commands, 4);
  EXPECT_EQ(s.fallen, 1);
  EXPECT_DOUBLE_EQ(s.turning_rate_max_radps, 0.5);
  EXPECT_DOUBLE_EQ(s.turning_rate_min_radps, -0.3);
  EXPECT_DOUBLE_EQ(s.speed_min_mps, 0.1);
  EXPECT_DOUBLE_EQ(s.speed_max_mps, 0.3);
  EXPECT_DOUBLE_EQ(s.curvature_min_per_m, -3.0);
  EXPECT_DOUBLE_EQ(s.curvature_max_per_m, 2.5);
  EXPECT_DOUBLE_EQ(s.share_left, 0.25);
  EXPECT_DOUBLE_EQ(s.share_right, 0.25);
  EXPECT_DOUBLE_EQ(s.share_straight, 0.25);
}

TEST(StageSweep, FindsSeedsDirectlyOrInOneSettingFolder) {
  const fs::path d = hrlq::testing::TempDir() / "hrlq_stage_sweep_test";
  fs::remove_all(d);
  fs::create_directories(d / "N16_k4" / "seed2");
  fs::create_directories(d / "N16_k4" / "seed10");
  SavePolicy(Latent(2), d / "N16_k4" / "seed2" / "policy.json");
  SavePolicy(Latent(2), d / "N16_k4" / "seed10" / "policy.json");
  const auto p = StagePolicies(d);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].parent_path().filename(), "seed2");  // by seed number, not by name
  EXPECT_EQ(StagePolicies(d / "N16_k4").size(), 2u);
  fs::create_directories(d / "empty");
  EXPECT_THROW(StagePolicies(d / "empty"), InputError);
  std::vector<SeedSummary> seeds(2);
  seeds[0].summary.share_left = 0.2;
  seeds[1].summary.share_left = 0.4;
  const std::string csv = StageSummaryCsv(seeds);
  EXPECT_NE(csv.find("slice,mean,0,0,0,0,0,0.30000000000000004"), std::string::npos) << csv;
}

}  // namespace
}  // namespace hrlq::latent
