#include "replay/align.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "replay/emulator.h"
#include "task/path_io.h"

namespace hrlq::replay {
namespace {

struct Emulated {
  EmulatedRun run;
  HardwareEmulatorOptions options;
};

// A wide straight path, so that the zero policy's drifting gait stays on
// it for the whole episode.
std::shared_ptr<const Path> WidePath() {
  PathSpec spec;
  spec.kind = CentrelineKind::kPolyline;
  spec.points = {{-1, 0}, {8, 0}};
  spec.width_m = 6;
  spec.time_limit_s = 60;
  return Path::Create(spec);
}

Emulated Emulate(bool log_position, uint64_t seed, double time_limit_s = 4) {
  Emulated e;
  e.options.time_limit_s = time_limit_s;
  e.options.log_position = log_position;
  e.options.seed = seed;
  const auto path = WidePath();
  const HierarchicalPolicy policy{PolicySpec{}};  // zero weights: the TGs' own gait
  // On v1 physics: under the defaults (no friction cone) the zero policy's
  // gait with the emulator's perturbations falls after 2.8 s (seen
  // 2026-12-23), and the 10 s test needs the whole episode.
  e.run = EmulateHardware(policy, path, SimOptions::Preset("v1"), e.options);
  return e;
}

void ExpectRecovered(const Emulated& e, const AlignmentResult& a) {
  const auto& o = e.options;
  // Tolerances: 2 ms of clock (a quarter of a capture period), 0.01 rad of
  // frame yaw, 2 cm of shift; drift, when fitted, within 4 reported standard
  // deviations; offset and yaw errors within 5 reported standard deviations
  // (plus, for the offset, what an unfitted drift shifts it by: drift times
  // the log's mid time).
  EXPECT_NEAR(a.clock_offset_s, o.clock_offset_s, 0.002) << FormatAlignment(a);
  if (a.drift_fitted) {
    EXPECT_LT(std::abs(a.clock_drift - o.clock_drift), 4 * a.clock_drift_std) << FormatAlignment(a);
  } else {
    EXPECT_EQ(a.clock_drift, 0);
  }
  EXPECT_NEAR(a.frame_yaw_rad, o.frame_yaw_rad, 0.01) << FormatAlignment(a);
  EXPECT_NEAR(a.frame_shift_m.x(), o.frame_shift_m.x(), 0.02) << FormatAlignment(a);
  EXPECT_NEAR(a.frame_shift_m.y(), o.frame_shift_m.y(), 0.02) << FormatAlignment(a);
  const double unfitted = a.drift_fitted ? 0 : std::abs(o.clock_drift) * e.run.truth.back().t_s / 2;
  EXPECT_LT(std::abs(a.clock_offset_s - o.clock_offset_s), 5 * a.clock_offset_std_s + unfitted) << FormatAlignment(a);
  EXPECT_LT(std::abs(a.frame_yaw_rad - o.frame_yaw_rad), 5 * a.frame_yaw_std_rad) << FormatAlignment(a);
  EXPECT_TRUE(std::isfinite(a.clock_offset_std_s) && a.clock_offset_std_s > 0);
}

TEST(Align, RecoversEmulatorClockAndFrameWithDeadReckonedPosition) {
  const Emulated e = Emulate(true, 11, 10);
  MarkerPoseSummary ms;
  const auto poses = SolveMarkerPoses(e.run.mocap, &e.run.layout, MarkerPoseOptions{}, &ms);
  EXPECT_GT(ms.solved, 0.9 * ms.frames);
  ASSERT_NEAR(e.run.truth.back().t_s, 10, 0.01);  // the whole episode on the path
  AlignmentOptions ao;
  const AlignmentResult a = AlignClocksAndFrames(e.run.robot, poses, "mocap", ao);
  EXPECT_TRUE(a.used_position);
  ExpectRecovered(e, a);
  // Over 10 s the drift is fitted and resolved to under 100 ppm (1 sigma;
  // 77 ppm here), and found within 3 sigma of the true 200 ppm.
  EXPECT_TRUE(a.drift_fitted);
  EXPECT_LT(a.clock_drift_std, 1e-4) << FormatAlignment(a);
  EXPECT_LT(std::abs(a.clock_drift - e.options.clock_drift), 3 * a.clock_drift_std) << FormatAlignment(a);
}

TEST(Align, RecoversEmulatorClockAndFrameFromTheStartPoseAlone) {
  const Emulated e = Emulate(false, 12);
  const auto poses = SolveMarkerPoses(e.run.mocap, &e.run.layout, MarkerPoseOptions{});
  AlignmentOptions ao;
  const AlignmentResult a = AlignClocksAndFrames(e.run.robot, poses, "mocap", ao);
  EXPECT_FALSE(a.used_position);
  EXPECT_FALSE(a.drift_fitted);  // 4 s
  ExpectRecovered(e, a);
}

TEST(Align, NoOverlapIsAnInputError) {
  const Emulated e = Emulate(true, 13);
  auto poses = SolveMarkerPoses(e.run.mocap, &e.run.layout, MarkerPoseOptions{});
  AlignmentOptions ao;
  ao.offset_min_s = 1000;
  ao.offset_max_s = 1001;
  EXPECT_THROW(AlignClocksAndFrames(e.run.robot, poses, "mocap", ao), InputError);
}

}  // namespace
}  // namespace hrlq::replay
