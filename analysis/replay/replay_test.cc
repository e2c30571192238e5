#include "replay/replay.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <omp.h>

#include <filesystem>
#include <fstream>

#include "cli_fixture.h"
#include "control/policy_io.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/random.h"
#include "replay/emulator.h"
#include "task/path_io.h"

namespace hrlq::replay {
namespace {

std::shared_ptr<const Path> Path1() { return LoadPathFile(std::string(HRLQ_SOURCE_DIR) + "/paths/bend_left.yaml"); }

// A latent policy with small random weights: the high level's commands and
// durations vary with the pose, and the low level reacts to the IMU.
HierarchicalPolicy RandomPolicy(uint64_t seed) {
  PolicySpec spec;
  spec.latent_dim = 2;
  // The TG of the episodes these tests were written for (seed 8's episode
  // makes two decisions within 4 s on it).
  spec.pmtg = PmtgOptions::PerLegDefaults();
  HierarchicalPolicy p(spec);
  Rng rng(seed);
  Eigen::VectorXd w(p.NumParameters());
  for (int i = 0; i < w.size(); ++i) w[i] = 0.05 * rng.Normal();
  p.SetParameters(w);
  return p;
}

ReplayOptions ExactOptions() {
  ReplayOptions o;
  o.high_level_rate_hz = 0;
  o.latency_s = 0;
  o.sim_runs = 1;
  o.sim = SimOptions::Preset("default");  // no sensor noise
  // The logs below were simulated from the path's start: re-simulated from
  // it, step for step.
  o.sim_start = ReplayOptions::SimStart::kPath;
  return o;
}

TEST(Replay, SimulatedLogReplaysToTheSameDecisionsAndTrajectory) {
  const HierarchicalPolicy policy = RandomPolicy(7);
  const auto path = Path1();
  const SimOptions so = SimOptions::Preset("default");
  MinitaurSim sim(RobotModel::Create(so.model), so);
  RolloutOptions ro;
  ro.record_trajectory = true;
  ro.task.time_limit_s = 4;
  const RolloutResult eval = RunPathEpisode(policy, policy.normalisation(), path, sim, ro);
  ASSERT_GE(eval.decisions.size(), 2u);
  // Through the protobuf format, as `hrl eval --log-proto` writes it.
  SegmentInput seg;
  seg.name = "sim";
  RealRunInput in;
  in.robot = logs::ParseRobotLog(logs::SerialiseRobotLog(logs::RobotLogFromTrajectory(eval.trajectory)), "sim.pb");
  seg.runs.push_back(in);
  const SegmentResult r = ReplaySegment(policy, path, seg, 0, ExactOptions());
  const auto& dec = r.real[0].decisions;
  ASSERT_GE(dec.size(), eval.decisions.size());
  for (size_t i = 0; i < eval.decisions.size(); ++i) {
    EXPECT_EQ(dec[i].step, eval.decisions[i].step);
    EXPECT_EQ(dec[i].duration_steps, eval.decisions[i].duration_steps);
    EXPECT_LT((dec[i].command - eval.decisions[i].command).norm(), 1e-9);
  }
  // The re-simulation: the same trajectory, step for step.
  ASSERT_EQ(r.sims[0].trajectory.size(), eval.trajectory.size());
  double worst = 0;
  for (size_t i = 0; i < eval.trajectory.size(); ++i)
    worst = std::max(worst, (r.sims[0].trajectory[i].base - eval.trajectory[i].base).norm());
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(r.metrics[0].real_to_sim_m, 1e-9);
  EXPECT_NEAR(r.metrics[0].along_path_m, r.metrics[1].along_path_m, 1e-9);
  // From the measured pose (the log's first, after settling): the reset
  // pose corrected by the settling's drift is the path's start again, and
  // the simulated run starts where the log does.
  ReplayOptions measured = ExactOptions();
  measured.sim_start = ReplayOptions::SimStart::kMeasured;
  const SegmentResult m = ReplaySegment(policy, path, seg, 0, measured);
  EXPECT_LT((m.sim_start.xy - path->spec().start.xy).norm(), 1e-6);
  EXPECT_LT((m.sims[0].trajectory[0].base - eval.trajectory[0].base).norm(), 1e-6);
}

TEST(Replay, EmulatedRunGivesTheRobotsDecisionsBackFromMotionCapture) {
  const HierarchicalPolicy policy = RandomPolicy(8);
  const auto path = Path1();
  HardwareEmulatorOptions eo;
  eo.time_limit_s = 4;
  eo.seed = 5;
  const EmulatedRun run = EmulateHardware(policy, path, SimOptions::Preset("default"), eo);
  ASSERT_GE(run.decisions.size(), 2u);
  SegmentInput seg;
  seg.runs.push_back(AsRealRun(run, ""));
  ReplayOptions o = ExactOptions();
  o.sim_runs = 2;
  const SegmentResult r = ReplaySegment(policy, path, seg, 0, o);
  // The capture (1.5 mm marker noise, aligned) gives the poses the robot's
  // high level saw to a few mm: the same decision times (durations can
  // round differently only at half steps), commands within 0.02.
  const auto& dec = r.real[0].decisions;
  ASSERT_GE(dec.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(dec[i].step, run.decisions[i].step);
    EXPECT_LT((dec[i].command - run.decisions[i].command).norm(), 0.02);
    EXPECT_NEAR(dec[i].x_m, run.decisions[i].x_m, 0.01);
    EXPECT_NEAR(dec[i].y_m, run.decisions[i].y_m, 0.01);
  }
  // Real (perturbed: slipping feet, weak motors) against nominal sim: the
  // runs differ measurably but stay within a path width.
  ASSERT_EQ(r.metrics.size(), 3u);
  EXPECT_GT(r.metrics[0].real_to_sim_m, 0.001);
  EXPECT_LT(r.metrics[0].real_to_sim_m, 0.55);
}

// The emulator's body-mass error and a nominal payload are one point mass:
// their sum at their centre of mass.
TEST(Emulator, PayloadAddsToTheNominalOnesAtTheirCentreOfMass) {
  SimOptions nominal = SimOptions::Preset("default");
  nominal.model.payload_kg = 0.5;
  nominal.model.payload_position_m = {0.1, 0, 0};
  HardwareEmulatorOptions eo;
  eo.time_limit_s = 0.05;
  eo.payload_kg = 0.25;
  eo.payload_position_m = {-0.2, 0.03, 0};
  const EmulatedRun run = EmulateHardware(HierarchicalPolicy{PolicySpec{}}, Path1(), nominal, eo);
  EXPECT_DOUBLE_EQ(run.sim.model.payload_kg, 0.75);
  EXPECT_NEAR(run.sim.model.payload_position_m[0], (0.5 * 0.1 - 0.25 * 0.2) / 0.75, 1e-15);
  EXPECT_NEAR(run.sim.model.payload_position_m[1], 0.25 * 0.03 / 0.75, 1e-15);
}

TEST(Replay, CaptureWithoutPosesIsAnErrorNamingTheFile) {
  const HierarchicalPolicy policy = RandomPolicy(9);
  HardwareEmulatorOptions eo;
  eo.time_limit_s = 1;
  const EmulatedRun run = EmulateHardware(policy, Path1(), SimOptions::Preset("default"), eo);
  SegmentInput seg;
  seg.name = "late";
  RealRunInput in = AsRealRun(run, "");
  in.mocap->source = "cap.csv";
  for (auto& f : in.mocap->frames) f.markers.resize(2);  // no frame has enough markers
  seg.runs.push_back(in);
  try {
    ReplaySegment(policy, Path1(), seg, 0, ExactOptions());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cap.csv"), std::string::npos) << e.what();
  }
}

TEST(Replay, SimulatedRunsDoNotDependOnTheNumberOfThreads) {
  const HierarchicalPolicy policy = RandomPolicy(10);
  HardwareEmulatorOptions eo;
  eo.time_limit_s = 1;
  const EmulatedRun run = EmulateHardware(policy, Path1(), SimOptions::Preset("default"), eo);
  SegmentInput seg;
  seg.runs.push_back(AsRealRun(run, ""));
  ReplayOptions o = ExactOptions();
  o.sim_runs = 3;
  o.sim.sensors.noise_rpy_rad = 0.01;
  omp_set_num_threads(1);
  const SegmentResult a = ReplaySegment(policy, Path1(), seg, 0, o);
  omp_set_num_threads(2);
  const SegmentResult b = ReplaySegment(policy, Path1(), seg, 0, o);
  ASSERT_EQ(a.sims.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(a.sims[k].trajectory.size(), b.sims[k].trajectory.size());
    for (size_t i = 0; i < a.sims[k].trajectory.size(); ++i)
      ASSERT_EQ(a.sims[k].trajectory[i].base, b.sims[k].trajectory[i].base);
  }
  // The noise seeds differ per run: the runs differ.
  EXPECT_NE(a.sims[0].trajectory.back().base, a.sims[1].trajectory.back().base);
}

class ReplayCli : public hrlq::testing::CliTest {};

TEST_F(ReplayCli, EmulateThenReplayAFileOfSegments) {
  ASSERT_EQ(Hrl("policy init --method latent --latent-dim 2 --out " + Path("p.json")).status, 0);
  const std::string path = Source("paths/bend_left.yaml");
  auto e =
      Hrl("emulate-hardware --policy " + Path("p.json") + " --path " + path + " --time-limit 2 --out " + Path("emu"));
  ASSERT_EQ(e.status, 0) << e.err;
  EXPECT_NE(Read(Path("emu/mocap.csv")).find("# synthetic: SYNTHETIC"), std::string::npos);
  EXPECT_NE(Read(Path("emu/truth.yaml")).find("SYNTHETIC: made by hrl emulate-hardware"), std::string::npos);
  Write("replay.yaml", "policy: p.json\npath: " + path +
                           "\nsim_runs: 2\nsegments:\n"
                           "  - name: first\n    runs:\n"
                           "      - {robot_log: emu/robot_log.pb, mocap: emu/mocap.csv, layout: emu/layout.yaml}\n"
                           "  - name: shifted\n    offset_m: [0.3, 0.0]\n    runs:\n"
                           "      - {robot_log: emu/robot_log.pb, mocap: emu/mocap.csv, layout: emu/layout.yaml}\n");
  auto r = Hrl("replay --replay-file " + Path("replay.yaml") + " --out " + Path("out"));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string metrics = Read(Path("out/metrics.csv"));
  EXPECT_EQ(Lines(metrics), 1 + 2 * 3);  // header, 2 segments x (1 real + 2 sim)
  EXPECT_EQ(Lines(Read(Path("out/spread.csv"))), 3);
  // The shifted segment's real run starts 0.3 m down the path.
  const CsvTable t = ParseNumericCsv(Read(Path("out/real_trajectories.csv")), "real");
  const size_t seg = t.Column("segment"), x = t.Column("x_m");
  double x0[2] = {NAN, NAN};
  for (const auto& row : t.rows)
    if (std::isnan(x0[static_cast<int>(row[seg])])) x0[static_cast<int>(row[seg])] = row[x];
  EXPECT_NEAR(x0[1] - x0[0], 0.3, 1e-9);
}

// The emulator's capture as C3D: the same markers as its CSV (same seed),
// read back by hrl replay to the same decisions, labelled SYNTHETIC.
TEST_F(ReplayCli, EmulatedC3dCaptureReplaysAsItsCsv) {
  ASSERT_EQ(Hrl("policy init --method latent --latent-dim 2 --out " + Path("p.json")).status, 0);
  const std::string path = Source("paths/path1.yaml");
  for (const char* format : {"csv", "c3d"}) {
    auto e = Hrl("emulate-hardware --policy " + Path("p.json") + " --path " + path + " --time-limit 2 --out " +
                 Path(std::string("emu_") + format) + " --mocap-format " + format);
    ASSERT_EQ(e.status, 0) << e.err;
    auto r = Hrl("replay --robot-log " + Path(std::string("emu_") + format + "/robot_log.pb") + " --mocap " +
                 Path(std::string("emu_") + format + "/mocap." + format) + " --layout " +
                 Path(std::string("emu_") + format + "/layout.yaml") + " --policy " + Path("p.json") + " --path " +
                 path + " --sim-runs 1 --no-figures --out " + Path(std::string("out_") + format));
    ASSERT_EQ(r.status, 0) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(Path("emu_c3d/mocap.csv")));
  auto show = Hrl("log show " + Path("emu_c3d/mocap.c3d"));
  ASSERT_EQ(show.status, 0) << show.err;
  EXPECT_NE(show.out.find("SYNTHETIC"), std::string::npos) << show.out;
  // The same decisions (C3D keeps float32 millimetres: poses within 1e-4 m).
  const CsvTable da = ParseNumericCsv(Read(Path("out_csv/decisions.csv")), "csv");
  const CsvTable db = ParseNumericCsv(Read(Path("out_c3d/decisions.csv")), "c3d");
  ASSERT_EQ(da.rows.size(), db.rows.size());
  for (size_t i = 0; i < da.rows.size(); ++i)
    for (size_t c = 0; c < da.header.size(); ++c) EXPECT_NEAR(da.rows[i][c], db.rows[i][c], 1e-4) << i << " " << c;
  EXPECT_NE(Read(Path("out_c3d/summary.txt")).find("SYNTHETIC"), std::string::npos);
  const CsvTable a = ParseNumericCsv(Read(Path("out_csv/real_trajectories.csv")), "csv");
  const CsvTable b = ParseNumericCsv(Read(Path("out_c3d/real_trajectories.csv")), "c3d");
  ASSERT_EQ(a.rows.size(), b.rows.size());
  const size_t x = a.Column("x_m");
  for (size_t i = 0; i < a.rows.size(); ++i) EXPECT_NEAR(a.rows[i][x], b.rows[i][x], 1e-4) << i;
}

TEST_F(ReplayCli, BadSegmentFileExitsTwoAndWritesNothing) {
  ASSERT_EQ(Hrl("policy init --method latent --latent-dim 2 --out " + Path("p.json")).status, 0);
  Write("replay.yaml", "policy: p.json\npath: " + Source("paths/bend_left.yaml") +
                           "\nsegments:\n  - name: a\n    runs:\n      - {robot_log: missing.pb}\n");
  auto r = Hrl("replay --replay-file " + Path("replay.yaml") + " --out " + Path("out"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("missing.pb"), std::string::npos) << r.err;
  EXPECT_EQ(Lines(r.err), 1);
  EXPECT_FALSE(std::filesystem::exists(Path("out")));
}

}  // namespace
}  // namespace hrlq::replay

namespace hrlq::replay {
namespace {

// Every option of a replay file goes through VisitReplayOptions: the fit's
// and the alignment's sections are read (they were not before), and a
// misspelt key in them is refused with its file and field.
TEST(Replay, FileSetsTheMarkerAndAlignmentOptions) {
  const std::filesystem::path sample = std::filesystem::path(HRLQ_SOURCE_DIR) / "analysis/replay/samples/synthetic_run";
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "hrlq_replay_options_test";
  std::filesystem::create_directories(dir);
  const std::string head = fmt::format(
      "policy: {0}/policy.json\npath: {1}/paths/bend_left.yaml\nsim_runs: 1\n"
      "segments:\n  - runs:\n      - {{robot_log: {0}/robot_log.pb, mocap: {0}/mocap.csv, layout: {0}/layout.yaml}}\n",
      sample.string(), HRLQ_SOURCE_DIR);
  auto write = [&](const std::string& extra) {
    std::ofstream(dir / "replay.yaml") << head << extra;
    return dir / "replay.yaml";
  };
  const ReplayFile plain = ReadReplayFile(write(""), SimOptions{});
  EXPECT_EQ(plain.options.marker.max_iterations, MarkerPoseOptions{}.max_iterations);
  EXPECT_FALSE(plain.options.align.offset_min_s.has_value());

  const ReplayFile set =
      ReadReplayFile(write("marker: {max_iterations: 25, huber_m: 0.02}\nalign: {offset_min_s: -0.5, fit_drift: false, "
                           "sample_stride: 3}\n"),
                     SimOptions{});
  EXPECT_EQ(set.options.marker.max_iterations, 25);
  EXPECT_EQ(set.options.marker.huber_m, 0.02);
  ASSERT_TRUE(set.options.align.offset_min_s.has_value());
  EXPECT_EQ(*set.options.align.offset_min_s, -0.5);
  EXPECT_FALSE(set.options.align.offset_max_s.has_value());
  EXPECT_FALSE(set.options.align.fit_drift);
  EXPECT_EQ(set.options.align.sample_stride, 3);

  try {
    ReadReplayFile(write("align: {sample_strid: 3}\n"), SimOptions{});
    FAIL() << "a misspelt alignment key was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), (dir / "replay.yaml").string());
    EXPECT_NE(std::string(e.what()).find("sample_strid"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace hrlq::replay
