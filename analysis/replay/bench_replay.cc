// Speed of the hardware-log tools (bench/README.md, "Hardware logs"):
//  1. marker pose solving, frames/s on one core (target: 5,000);
//  2. a 60 s replay with its comparison (align, reconstruct, 5 simulated
//     runs, metrics), wall time on the available threads (target: 30 s on 2).
// The logs are the emulator's (SYNTHETIC), made before timing starts.
// Run: build/analysis/replay/bench_replay [--seconds 60] [--sim-runs 5]
#include <fmt/format.h>
#include <omp.h>
#include <CLI/CLI.hpp>

#include <chrono>
#include <ctime>

#include "replay/emulator.h"
#include "replay/replay.h"

using namespace hrlq;
using namespace hrlq::replay;

int main(int argc, char** argv) {
  CLI::App app("bench_replay");
  double seconds = 60;
  int sim_runs = 5;
  app.add_option("--seconds", seconds, "length of the emulated run, s");
  app.add_option("--sim-runs", sim_runs, "simulated runs in the replay");
  CLI11_PARSE(app, argc, argv);
  // A wide straight path: the zero policy's gait stays on it for the whole
  // run. On the v1 physics: on the default physics (no friction cone) the
  // zero policy's gait falls within seconds (seen 2026-12-24: 1.4 s with the
  // emulator's payload, 2.8 s without), which would leave nothing to time.
  PathSpec spec;
  spec.name = "wide";
  spec.kind = CentrelineKind::kPolyline;
  spec.points = {{-1, 0}, {30, 0}};
  spec.width_m = 12;
  spec.time_limit_s = seconds + 1;
  const auto path = Path::Create(spec);
  const HierarchicalPolicy policy{PolicySpec{}};
  HardwareEmulatorOptions eo;
  eo.time_limit_s = seconds;
  fmt::print("emulating {:.0f} s (SYNTHETIC logs)...\n", seconds);
  const SimOptions physics = SimOptions::Preset("v1");
  const EmulatedRun run = EmulateHardware(policy, path, physics, eo);
  fmt::print("robot log {} steps, capture {} frames, {:.2f} markers per frame\n", run.robot.steps.size(),
             run.mocap.frames.size(), logs::Summarise(run.mocap).mean_markers);

  using Clock = std::chrono::steady_clock;
  // 1. Marker poses, one thread, repeated to at least 20,000 frames.
  int frames = 0;
  const auto t0 = Clock::now();
  while (frames < 20000) {
    MarkerPoseSummary s;
    SolveMarkerPoses(run.mocap, &run.layout, MarkerPoseOptions{}, &s);
    frames += s.frames;
  }
  const double pose_s = std::chrono::duration<double>(Clock::now() - t0).count();
  fmt::print("marker pose: {} frames in {:.3f} s: {:.0f} frames/s (one core; target 5,000)\n", frames, pose_s,
             frames / pose_s);

  // 2. The replay.
  SegmentInput seg;
  seg.name = "bench";
  seg.runs.push_back(AsRealRun(run, "emulated"));
  ReplayOptions ro;
  ro.sim_runs = sim_runs;
  ro.sim = physics;
  ro.sim.sensors.noise_rpy_rad = 0.005;
  ro.sim.sensors.noise_rate_radps = 0.05;
  const auto t1 = Clock::now();
  const std::clock_t c1 = std::clock();
  const SegmentResult r = ReplaySegment(policy, path, seg, 0, ro);
  const double replay_s = std::chrono::duration<double>(Clock::now() - t1).count();
  // CPU time of the process (all threads): on a shared machine the wall
  // time also counts other sessions' load.
  const double replay_cpu_s = static_cast<double>(std::clock() - c1) / CLOCKS_PER_SEC;
  fmt::print(
      "replay of {:.0f} s with {} simulated runs on {} threads: {:.2f} s wall, {:.2f} s CPU "
      "(target 30 s wall on 2 cores)\n",
      seconds, sim_runs, omp_get_max_threads(), replay_s, replay_cpu_s);
  fmt::print(
      "  alignment: offset error {:.2f} ms, drift {:.0f} +- {:.0f} ppm (true {:.0f}), frame yaw error {:.2f} mrad\n",
      1e3 * (r.real[0].alignment.clock_offset_s - eo.clock_offset_s), 1e6 * r.real[0].alignment.clock_drift,
      1e6 * r.real[0].alignment.clock_drift_std, 1e6 * eo.clock_drift,
      1e3 * (r.real[0].alignment.frame_yaw_rad - eo.frame_yaw_rad));
  return 0;
}
