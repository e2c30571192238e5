// The shipped SYNTHETIC sample run (samples/synthetic_run) stays readable
// and alignable, and the emulator that made it is deterministic.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "core/atomic_file.h"
#include "replay/align.h"
#include "replay/emulator.h"
#include "task/path_io.h"

namespace hrlq::replay {
namespace {

const std::string kDir = std::string(HRLQ_SOURCE_DIR) + "/analysis/replay/samples/synthetic_run/";

TEST(Samples, ShippedRunAlignsToItsTruth) {
  const logs::MarkerLayout layout = logs::ReadMarkerLayout(kDir + "layout.yaml");
  const logs::MocapLog mocap = logs::ReadMocapCsv(kDir + "mocap.csv", {}, &layout);
  EXPECT_NE(mocap.format.synthetic.find("SYNTHETIC"), std::string::npos);
  EXPECT_EQ(*mocap.format.units, logs::LengthUnit::kMillimetre);
  EXPECT_EQ(*mocap.format.up, logs::UpAxis::kY);
  const logs::RobotLog robot = logs::ReadRobotLog(kDir + "robot_log.pb");
  const logs::RobotLogSummary s = logs::Summarise(robot);
  EXPECT_GT(s.gaps.size(), 0u);             // communication drops
  EXPECT_GT(robot.preallocated_unused, 0);  // trailing unused steps
  const YAML::Node truth = YAML::LoadFile(kDir + "truth.yaml");
  AlignmentOptions ao;
  ao.start = LoadPathFile(std::string(HRLQ_SOURCE_DIR) + "/paths/bend_left.yaml")->start();
  const AlignmentResult a = AlignClocksAndFrames(robot, SolveMarkerPoses(mocap, &layout, {}), "mocap.csv", ao);
  // 3 s: drift held, which moves the offset by drift x mid time (0.3 ms).
  EXPECT_NEAR(a.clock_offset_s, truth["clock_offset_s"].as<double>(), 0.002) << FormatAlignment(a);
  EXPECT_NEAR(a.frame_yaw_rad, truth["frame_yaw_rad"].as<double>(), 0.01) << FormatAlignment(a);
  EXPECT_NEAR(a.frame_shift_m.x(), truth["frame_shift_m"][0].as<double>(), 0.02) << FormatAlignment(a);
  EXPECT_NEAR(a.frame_shift_m.y(), truth["frame_shift_m"][1].as<double>(), 0.02) << FormatAlignment(a);
}

TEST(Samples, EmulatorIsDeterministic) {
  const auto path = LoadPathFile(std::string(HRLQ_SOURCE_DIR) + "/paths/bend_left.yaml");
  const HierarchicalPolicy policy{PolicySpec{}};
  HardwareEmulatorOptions o;
  o.time_limit_s = 0.5;
  const EmulatedRun a = EmulateHardware(policy, path, SimOptions::Preset("default"), o);
  const EmulatedRun b = EmulateHardware(policy, path, SimOptions::Preset("default"), o);
  EXPECT_EQ(logs::SerialiseRobotLog(a.robot), logs::SerialiseRobotLog(b.robot));
  EXPECT_EQ(logs::FormatMocapCsv(a.mocap, a.mocap.format), logs::FormatMocapCsv(b.mocap, b.mocap.format));
  o.seed = 2;
  const EmulatedRun c = EmulateHardware(policy, path, SimOptions::Preset("default"), o);
  EXPECT_NE(logs::FormatMocapCsv(a.mocap, a.mocap.format), logs::FormatMocapCsv(c.mocap, c.mocap.format));
}

}  // namespace
}  // namespace hrlq::replay
