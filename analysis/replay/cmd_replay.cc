// hrl replay: real runs through the high level, against simulated runs.
#include <fmt/format.h>

#include <optional>

#include "cli/commands.h"
#include "cli/flag_checks.h"
#include "control/policy_io.h"
#include "core/error.h"
#include "core/folder_lock.h"
#include "core/staged_folder.h"
#include "io/sim_config.h"
#include "logs/log_kind.h"
#include "replay/replay.h"
#include "replay/replay_figures.h"
#include "task/path_io.h"

namespace hrlq::replay {
namespace {

void RegisterReplay(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "replay", "Replay robot logs (and motion capture) through the high level; compare with simulated runs");
  struct Args {
    std::string replay_file, robot_log, mocap, policy, path, out, preset = "default", sim_config, identified_config,
                                                                  sim_start;
    logs::MocapFlags flags;
    double rate = 10, latency = 0.05, imu_noise = 0.005, rate_noise = 0.05;
    int sim_runs = 5;
    std::optional<double> arena_margin;
    uint64_t seed = 0;
    bool no_figures = false, pdf = false;
  };
  auto a = std::make_shared<Args>();
  sub->add_option("--replay-file", a->replay_file, "replay file (YAML): policy, path, segments and their runs")
      ->check(CLI::ExistingFile);
  sub->add_option("--robot-log", a->robot_log, "one robot log (MinitaurEpisode protobuf)")->check(CLI::ExistingFile);
  sub->add_option("--mocap", a->mocap, "its motion capture (CSV); without: the log's own base pose")
      ->check(CLI::ExistingFile);
  sub->add_option("--layout", a->flags.layout, "marker layout (YAML), for marker captures")->check(CLI::ExistingFile);
  sub->add_option("--mocap-kind", a->flags.kind, "if the CSV does not declare it: markers|rigid_body");
  sub->add_option("--mocap-units", a->flags.units, "if the CSV does not declare it: m|mm");
  sub->add_option("--mocap-up", a->flags.up, "if the CSV does not declare it: y|z");
  sub->add_option("--mocap-quaternion", a->flags.quaternion, "if the CSV does not declare it: wxyz|xyzw");
  sub->add_option("--policy", a->policy, "policy file (JSON)")->check(CLI::ExistingFile);
  sub->add_option("--path", a->path, "path file (YAML)")->check(CLI::ExistingFile);
  sub->add_option("--out", a->out, "output folder")->required();
  sub->add_option("--rate", a->rate, "rate of poses to the high level, Hz (0: every sample)")
      ->check(cli::FiniteRange(0, 1000));
  sub->add_option("--latency", a->latency, "age of the pose the high level sees, s")->check(cli::FiniteRange(0, 10));
  sub->add_option("--sim-runs", a->sim_runs, "simulated runs per segment")->check(CLI::Range(0, 1000));
  sub->add_option("--seed", a->seed, "root seed of the simulated runs' noise")->check(hrlq::cli::SeedValue());
  sub->add_option("--sim-imu-noise", a->imu_noise, "simulated IMU angle noise, rad (1 sigma)")
      ->check(cli::FiniteRange(0, 1));
  sub->add_option("--sim-imu-rate-noise", a->rate_noise, "simulated IMU rate noise, rad/s (1 sigma)")
      ->check(cli::FiniteRange(0, 10));
  sub->add_option("--preset", a->preset, "simulation preset")->check(CLI::IsMember(SimOptions::PresetNames()));
  sub->add_option("--sim-config", a->sim_config, "YAML simulation config")->check(CLI::ExistingFile);
  sub->add_option("--identified-config", a->identified_config,
                  "a second simulation (YAML, e.g. hrl sysid --sim-out): its runs too, and every metric against both "
                  "(the gap before and after identification)")
      ->check(CLI::ExistingFile);
  sub->add_option("--arena-margin", a->arena_margin,
                  "simulated runs stop on leaving the path's region widened by this much per side, m (default 0.3)")
      ->check(cli::FiniteRange(0, 100));
  sub->add_option("--sim-start", a->sim_start,
                  "where the simulated runs start: measured (the real runs' pose at t = 0; default) or path (its "
                  "start, plus a segment's offset)")
      ->check(CLI::IsMember({"measured", "path"}));
  sub->add_flag("--no-figures", a->no_figures, "skip hardware.png, timeline.png, motors.png");
  sub->add_flag("--pdf", a->pdf, "also write the figures as PDF");
  cli::AddRunner(sub, [a] {
    // Both simulations with the simulated IMU noise of the flags.
    auto with_noise = [&a](SimOptions o) {
      o.sensors.noise_rpy_rad = a->imu_noise;
      o.sensors.noise_rate_radps = a->rate_noise;
      return o;
    };
    const SimOptions sim =
        with_noise(a->sim_config.empty() ? SimOptions::Preset(a->preset) : LoadSimOptions(a->sim_config));
    std::optional<SimOptions> identified;
    if (!a->identified_config.empty()) identified = with_noise(LoadSimOptions(a->identified_config));
    ReplayFile rf;
    if (!a->replay_file.empty()) {
      if (!a->robot_log.empty() || !a->mocap.empty())
        throw InputError("--replay-file", 0, "", "give either a replay file or --robot-log, not both");
      rf = ReadReplayFile(a->replay_file, sim);
      if (!a->policy.empty()) rf.policy = a->policy;
      if (!a->path.empty()) rf.path = a->path;
    } else {
      if (a->robot_log.empty()) throw InputError("--robot-log", 0, "", "required (or --replay-file)");
      if (a->policy.empty()) throw InputError("--policy", 0, "", "required with --robot-log");
      if (a->path.empty()) throw InputError("--path", 0, "", "required with --robot-log");
      rf.policy = a->policy;
      rf.path = a->path;
      rf.options.sim = sim;
      rf.options.high_level_rate_hz = a->rate;
      rf.options.latency_s = a->latency;
      rf.options.sim_runs = a->sim_runs;
      rf.options.seed = a->seed;
      SegmentInput seg;
      seg.name = "run";
      RealRunInput in;
      in.name = a->robot_log;
      in.robot = logs::ReadRobotLog(a->robot_log);
      if (!a->flags.layout.empty()) in.layout = logs::ReadMarkerLayout(a->flags.layout);
      if (!a->mocap.empty()) in.mocap = logs::ReadMocap(a->mocap, a->flags.Format(), in.layout ? &*in.layout : nullptr);
      seg.runs.push_back(std::move(in));
      rf.segments.push_back(std::move(seg));
      std::string err;
      if (!rf.options.IsValid(&err)) throw InputError("options", 0, "", err);
    }
    rf.options.identified_sim = identified;
    if (a->arena_margin) rf.options.arena_margin_m = *a->arena_margin;
    if (!a->sim_start.empty())
      rf.options.sim_start =
          a->sim_start == "path" ? ReplayOptions::SimStart::kPath : ReplayOptions::SimStart::kMeasured;
    const HierarchicalPolicy policy = LoadPolicy(rf.policy);
    const auto path = LoadPathFile(rf.path);
    std::vector<SegmentResult> results;
    for (size_t s = 0; s < rf.segments.size(); ++s) {
      fmt::print("segment {} ({}): {} real runs, {} simulated{}\n", s, rf.segments[s].name, rf.segments[s].runs.size(),
                 rf.options.sim_runs, identified ? " under each simulation" : "");
      results.push_back(ReplaySegment(policy, path, rf.segments[s], static_cast<int>(s), rf.options));
      for (const auto& rr : results.back().real)
        if (rr.from_mocap)
          fmt::print(
              "  {}: clock offset {:.4f} +- {:.4f} s, drift {:.1f} +- {:.1f} ppm, frame yaw {:.4f} +- {:.4f} rad, "
              "shift ({:.3f}, {:.3f}) m; {} decisions\n",
              rr.name, rr.alignment.clock_offset_s, rr.alignment.clock_offset_std_s, 1e6 * rr.alignment.clock_drift,
              1e6 * rr.alignment.clock_drift_std, rr.alignment.frame_yaw_rad, rr.alignment.frame_yaw_std_rad,
              rr.alignment.frame_shift_m.x(), rr.alignment.frame_shift_m.y(), rr.decisions.size());
        else
          fmt::print("  {}: pose from the robot log; {} decisions\n", rr.name, rr.decisions.size());
      const SegmentResult& g = results.back();
      fmt::print("  mean real-to-sim distance: {:.3f} m nominal", g.spread.mean_real_to_sim_m);
      if (identified) fmt::print(", {:.3f} m identified", g.identified_spread.mean_real_to_sim_m);
      fmt::print("\n");
    }
    // Every file into a staging folder, swapped in whole at the end: a replay
    // refused on its last file writes nothing.
    const FolderLock lock(a->out);
    StagedFolder staged(a->out);
    WriteReplay(results, *path, policy.spec().CommandDim(), staged.dir());
    if (!a->no_figures) WriteReplayFigures(results, *path, policy.spec().CommandDim(), staged.dir(), a->pdf);
    staged.Commit();
    fmt::print(
        "wrote {}/ (metrics.csv, comparison.csv, spread.csv, decisions.csv, trajectories, alignment.yaml, "
        "summary.txt, figures)\n",
        a->out);
    return 0;
  });
}

const cli::CommandRegistrar kReg{"replay", &RegisterReplay};

}  // namespace
}  // namespace hrlq::replay
