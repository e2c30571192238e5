#include "render/scene_renderer.h"

#include <gtest/gtest.h>

#include "testing/temp_dir.h"

#include <filesystem>

#include "core/error.h"
#include "render/frame_output.h"
#include "sim/minitaur_sim.h"
#include "task/path_io.h"
#include "testing/image_probe.h"

namespace hrlq::render {
namespace {

namespace fs = std::filesystem;

std::shared_ptr<const RobotModel> Model() {
  static const auto m = RobotModel::Create(SimOptions{}.model);
  return m;
}

RobotPose ResetPose(double x, double y, double yaw) {
  World w(Model(), SimOptions{}.physics);
  w.SetResetPose(x, y, yaw);
  RobotPose p;
  for (size_t b = 0; b < Model()->bodies().size(); ++b) p.bodies.push_back(w.BodyPose(static_cast<int>(b)));
  p.base = w.Base().position;
  p.yaw_rad = yaw;
  return p;
}

double Luma(const plot::Color& c) { return 0.299 * c.r + 0.587 * c.g + 0.114 * c.b; }

TEST(SceneRenderer, RobotStandsOutFromTheGroundAndCastsAShadow) {
  RenderOptions o;
  o.width_px = 160, o.height_px = 120;
  SceneRenderer r(Model(), nullptr, o);
  const auto& empty = r.Render({});
  const std::vector<uint8_t> ground(empty);
  const auto& with = r.Render({ResetPose(0, 0, 0)});
  const fs::path a = hrlq::testing::TempDir() / "hrlq_render_empty.png",
                 b = hrlq::testing::TempDir() / "hrlq_render_robot.png";
  SavePng(ground, 160, 120, a);
  SavePng(with, 160, 120, b);
  hrlq::testing::ImageProbe e(a), w(b);
  // The follow camera looks at the robot: the centre of the image changes,
  // and many pixels differ strongly from the bare ground.
  int changed = 0, darker = 0;
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 160; ++x) {
      const double d = Luma(w.At(x, y)) - Luma(e.At(x, y));
      if (std::abs(d) > 40) ++changed;
      if (d < -25 && y > 60) ++darker;  // shadow and dark housings low in the image
    }
  EXPECT_GT(changed, 300);
  EXPECT_GT(darker, 100);
  EXPECT_GT(std::abs(Luma(w.At(80, 70)) - Luma(e.At(80, 70))) + std::abs(Luma(w.At(80, 60)) - Luma(e.At(80, 60))), 40);
  // The orange lower legs are visible.
  EXPECT_GT(w.Count(plot::Color{242, 140, 38}, 70, 0, 0, 160, 120), 10);
}

TEST(SceneRenderer, OverheadShowsTheRegionWhereThePathIs) {
  const auto path = LoadPathFile(std::string(HRLQ_SOURCE_DIR) + "/paths/path1.yaml");
  RenderOptions o;
  o.width_px = 200, o.height_px = 150;
  o.camera = CameraMode::kOverhead;
  SceneRenderer r(Model(), path, o);
  const auto& img = r.Render({});
  const fs::path f = hrlq::testing::TempDir() / "hrlq_render_overhead.png";
  SavePng(img, 200, 150, f);
  hrlq::testing::ImageProbe p(f);
  const int dark = p.Count(plot::Color{56, 56, 61}, 30, 0, 0, 200, 150);
  EXPECT_GT(dark, 200);            // the region
  EXPECT_LT(dark, 200 * 150 / 2);  // not everything
}

TEST(SceneRenderer, CompositeDrawsEveryPoseWhereItIs) {
  const auto path = LoadPathFile(std::string(HRLQ_SOURCE_DIR) + "/paths/path1.yaml");
  RenderOptions o;
  o.width_px = 240, o.height_px = 180;
  o.camera = CameraMode::kOverhead;
  o.shadows = false;
  SceneRenderer r(Model(), path, o);
  const std::vector<uint8_t> empty = r.Render({});
  const std::vector<uint8_t> one = r.Render({ResetPose(0, 0, 0)});
  const std::vector<uint8_t> two = r.Render({ResetPose(0, 0, 0), ResetPose(path->goal().x(), path->goal().y(), 1.57)});
  // Pixels changed by the robots: the second pose adds as many again, far
  // from the first (the composite is not one robot drawn twice in place).
  auto changed = [&](const std::vector<uint8_t>& a, const std::vector<uint8_t>& b, int* row_sum) {
    int n = 0;
    *row_sum = 0;
    for (size_t i = 0; i < a.size(); i += 3)
      if (std::abs(a[i] - b[i]) + std::abs(a[i + 1] - b[i + 1]) + std::abs(a[i + 2] - b[i + 2]) > 60) {
        ++n;
        *row_sum += static_cast<int>(i / 3 / 240);
      }
    return n;
  };
  int rows1 = 0, rows2 = 0;
  const int n1 = changed(empty, one, &rows1), n2 = changed(one, two, &rows2);
  EXPECT_GT(n1, 30);
  EXPECT_GT(n2, 30);
  // The goal is up in the overhead image, the start down.
  EXPECT_LT(rows2 / n2 + 20, rows1 / n1);
}

TEST(SceneRenderer, PosesNeedJointAngles) {
  TrajectoryCsv t;
  t.source = "old.csv";
  t.samples.resize(2);
  EXPECT_THROW(PosesFromTrajectory(Model(), t, 1), InputError);
}

TEST(SceneRenderer, VideoHasItsFrames) {
  RenderOptions o;
  o.width_px = 96, o.height_px = 64;
  SceneRenderer r(Model(), nullptr, o);
  const fs::path out = hrlq::testing::TempDir() / "hrlq_render_test.mp4";
  fs::remove(out);
  VideoFile v(out, 30, 96, 64);
  for (int i = 0; i < 5; ++i) v.Add(r.Render({ResetPose(0.05 * i, 0, 0)}));
  v.Finish();
  EXPECT_TRUE(v.codec() == "avc1" || v.codec() == "mp4v");
  EXPECT_GT(fs::file_size(out), 100u);
  EXPECT_THROW(VideoFile(hrlq::testing::TempDir() / "x.gif", 30, 96, 64), InputError);
}

}  // namespace
}  // namespace hrlq::render

namespace hrlq::render {
namespace {

// The composite still's poses: spread along the track, never closer than the
// spacing (no pose covers another), the first always; a robot that stood
// still gives one.
TEST(CompositePoses, SpreadAlongTheTrackAndNeverOverlapping) {
  std::vector<RobotPose> poses;
  for (int i = 0; i <= 200; ++i) {
    RobotPose p;
    p.t_s = 0.03 * i;
    p.base = Eigen::Vector3d(0.01 * i, 0, 0.2);  // 2 m along x
    poses.push_back(p);
  }
  const std::vector<RobotPose> six = CompositePoses(poses, 6, 0.45);
  ASSERT_GE(six.size(), 4u);
  EXPECT_LE(six.size(), 6u);
  EXPECT_EQ(six.front().t_s, 0.0);
  for (size_t i = 1; i < six.size(); ++i) EXPECT_GE(six[i].base.x() - six[i - 1].base.x(), 0.45 - 1e-9) << i;
  // Far more track than poses: evenly spread, the last near the end.
  const std::vector<RobotPose> three = CompositePoses(poses, 3, 0.45);
  ASSERT_EQ(three.size(), 3u);
  EXPECT_NEAR(three[1].base.x(), 1.0, 0.011);
  EXPECT_NEAR(three[2].base.x(), 2.0, 0.011);
  std::vector<RobotPose> still(50, poses.front());
  EXPECT_EQ(CompositePoses(still, 6, 0.45).size(), 1u);
  EXPECT_TRUE(CompositePoses({}, 6, 0.45).empty());
}

}  // namespace
}  // namespace hrlq::render

namespace hrlq::render {
namespace {

// Labels and a scale bar over an image: text dark on a light box where it
// is, nothing else changed; a label partly or wholly outside is clipped or
// left out, never an error.
TEST(DrawOverlay, LabelsAndBarsWhereTheyAreAndNothingOutside) {
  const int w = 200, h = 100;
  std::vector<uint8_t> rgb(static_cast<size_t>(w) * h * 3, 60);  // dark grey
  DrawOverlay(&rgb, w, h, {{50, 30, "1.3 s"}, {-500, -500, "far away"}, {198, 98, "edge"}}, {{20, 80, 120, 80}});
  auto at = [&](int col, int row) { return rgb[(static_cast<size_t>(row) * w + col) * 3]; };
  int light = 0, dark = 0;
  for (int row = 20; row < 40; ++row)
    for (int col = 30; col < 70; ++col) {
      light += at(col, row) > 180;
      dark += at(col, row) < 40;
    }
  EXPECT_GT(light, 50);        // the box
  EXPECT_GT(dark, 10);         // the text
  EXPECT_LT(at(70, 80), 40);   // the bar, dark on its white outline
  EXPECT_EQ(at(150, 10), 60);  // elsewhere untouched
}

}  // namespace
}  // namespace hrlq::render
