#include "figures/expert_figure.h"

#include <gtest/gtest.h>

#include "testing/temp_dir.h"

#include <filesystem>

#include "core/error.h"
#include "testing/image_probe.h"

namespace hrlq::figures {
namespace {

HierarchicalPolicy Policy(PolicyMethod m) {
  PolicySpec spec;
  spec.method = m;
  if (m == PolicyMethod::kLatent) spec.latent_dim = 2;
  return HierarchicalPolicy(spec);
}

TEST(ExpertFigure, TracksForEverySteeringInput) {
  const auto t = RunSteeringTracks(Policy(PolicyMethod::kExpert), 3, 30, SimOptions{}, 0);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].steering, -1.0);
  EXPECT_EQ(t[1].steering, 0.0);
  EXPECT_EQ(t[2].steering, 1.0);
  EXPECT_EQ(t[0].com_xy.size(), 31u);
  EXPECT_THROW(RunSteeringTracks(Policy(PolicyMethod::kLatent), 3, 30, SimOptions{}, 0), InputError);
}

TEST(ExpertFigure, ColoursRunBlueGreyRedAndTracksAreDrawn) {
  EXPECT_GT(SteeringColor(-1).b, SteeringColor(-1).r + 100);
  EXPECT_GT(SteeringColor(1).r, SteeringColor(1).b + 100);
  std::vector<SteeringTrack> tracks(2);
  tracks[0].steering = -1, tracks[0].com_xy = {{0, 0}, {1, -0.5}};
  tracks[1].steering = 1, tracks[1].com_xy = {{0, 0}, {1, 0.5}};
  plot::Figure f;
  f.width_px = 420, f.height_px = 300;
  f.panels = {SteeringPanel(tracks, "")};
  const auto out = hrlq::testing::TempDir() / "hrlq_expert_figure_test.png";
  const auto pl = plot::SaveFigure(f, out)[0];
  hrlq::testing::ImageProbe img(out);
  auto count = [&](const plot::Color& c, double x, double y) {
    return img.Count(c, 40, pl.ColumnOf(x) - 2, pl.RowOf(y) - 2, pl.ColumnOf(x) + 3, pl.RowOf(y) + 3);
  };
  EXPECT_GT(count(SteeringColor(1), 0.6, 0.3), 2);
  EXPECT_GT(count(SteeringColor(-1), 0.6, -0.3), 2);
  EXPECT_EQ(count(SteeringColor(1), 0.6, -0.3), 0);
}

}  // namespace
}  // namespace hrlq::figures
