#include "replay/emulator.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>

#include "control/rollout.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/random.h"
#include "core/seed_tags.h"
#include "io/sim_config.h"
#include "logs/c3d.h"
#include "replay/arena.h"
#include "replay/pose_track.h"
#include "sim/minitaur_sim.h"

namespace hrlq::replay {

constexpr const char* kSyntheticLabel =
    "SYNTHETIC: made by hrl emulate-hardware (a perturbed simulation), not a real robot";

bool HardwareEmulatorOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* name, double v, const char* rule) {
    *error = fmt::format("{} = {}: {}", name, v, rule);
    return false;
  };
  if (!(ground_friction > 0)) return fail("ground_friction", ground_friction, "must be > 0");
  if (!(motor_strength_ratio > 0)) return fail("motor_strength_ratio", motor_strength_ratio, "must be > 0");
  if (!(extra_latency_s >= 0)) return fail("extra_latency_s", extra_latency_s, "must be >= 0");
  if (!(std::abs(payload_kg) <= 100)) return fail("payload_kg", payload_kg, "must be within +-100 kg");
  if (!(payload_position_m.allFinite() && payload_position_m.cwiseAbs().maxCoeff() <= 10))
    return fail("payload_position_m", payload_position_m.cwiseAbs().maxCoeff(), "must be within +-10 m");
  if (!(time_limit_s > 0)) return fail("time_limit_s", time_limit_s, "must be > 0");
  if (!(arena_margin_m >= 0 && arena_margin_m <= 100))
    return fail("arena_margin_m", arena_margin_m, "must be in [0, 100] m");
  if (!(drop_rate_per_s >= 0)) return fail("drop_rate_per_s", drop_rate_per_s, "must be >= 0");
  if (drop_max_steps < 1) return fail("drop_max_steps", drop_max_steps, "must be >= 1");
  if (preallocated_unused_steps < 0)
    return fail("preallocated_unused_steps", preallocated_unused_steps, "must be >= 0");
  if (!(capture_rate_hz > 0 && capture_rate_hz <= 2000))
    return fail("capture_rate_hz", capture_rate_hz, "must be in (0, 2000]");
  if (!(std::abs(clock_drift) < 0.01)) return fail("clock_drift", clock_drift, "must be below 1% in magnitude");
  if (!(marker_noise_m >= 0)) return fail("marker_noise_m", marker_noise_m, "must be >= 0");
  if (!(random_occlusion >= 0 && random_occlusion < 1))
    return fail("random_occlusion", random_occlusion, "must be in [0, 1)");
  if (!(frame_drop >= 0 && frame_drop < 1)) return fail("frame_drop", frame_drop, "must be in [0, 1)");
  return true;
}

logs::MarkerLayout SyntheticMarkerLayout() {
  logs::MarkerLayout l;
  l.source = "synthetic layout";
  l.min_markers = 3;
  const double p[8][3] = {{0.15, 0.05, 0.05}, {0.15, -0.05, 0.05}, {-0.15, 0.05, 0.05}, {-0.15, -0.05, 0.05},
                          {0.0, 0.0, 0.08},   {0.05, 0.1, 0.01},   {-0.05, -0.1, 0.01}, {0.2, 0.0, 0.02}};
  for (int i = 0; i < 8; ++i) {
    l.ids.push_back(101 + i);
    l.body_positions.emplace_back(p[i][0], p[i][1], p[i][2]);
  }
  return l;
}

EmulatedRun EmulateHardware(const HierarchicalPolicy& policy, std::shared_ptr<const Path> path,
                            const SimOptions& nominal, const HardwareEmulatorOptions& o) {
  std::string err;
  if (!o.IsValid(&err)) throw InputError("emulator options", 0, "", err);
  EmulatedRun run;
  run.layout = SyntheticMarkerLayout();
  SimOptions so = nominal;
  so.physics.ground_friction = o.ground_friction;
  so.motor.strength_ratio = o.motor_strength_ratio;
  so.sensors.pd_latency_s += o.extra_latency_s;
  so.sensors.control_latency_s += o.extra_latency_s;
  // The emulator's point mass and the nominal's (if any) as one: their sum
  // at their centre of mass.
  const double m0 = so.model.payload_kg, m1 = o.payload_kg;
  if (m0 + m1 != 0)
    for (int c = 0; c < 3; ++c)
      so.model.payload_position_m[c] = (m0 * so.model.payload_position_m[c] + m1 * o.payload_position_m[c]) / (m0 + m1);
  so.model.payload_kg = m0 + m1;
  if (!so.IsValid(&err)) throw InputError("emulator options", 0, "", err);
  run.sim = so;
  MinitaurSim sim(RobotModel::Create(so.model), so);
  RolloutOptions ro;
  ro.record_trajectory = true;
  ro.task.time_limit_s = o.time_limit_s;
  ro.noise_seed = DeriveSeed(o.seed, {seed_tags::kEmulatorEpisode});
  PathSpecProblem problem;
  const auto arena = ArenaPath(*path, path->spec().start, o.arena_margin_m, o.time_limit_s, &problem);
  if (!arena)
    throw InputError(path->name(), 0, "arena_margin_m",
                     fmt::format("the region widened by {} m per side is not a valid region: {}", o.arena_margin_m,
                                 problem.message));
  const RolloutResult r = RunPathEpisode(policy, policy.normalisation(), arena, sim, ro);
  run.truth = r.trajectory;
  run.decisions = r.decisions;

  // The robot's log.
  Rng rng(DeriveSeed(o.seed, {seed_tags::kEmulatorLog}));
  run.robot = logs::RobotLogFromTrajectory(run.truth);
  run.robot.source = "emulated robot log";
  Eigen::Vector2d drift = Eigen::Vector2d::Zero();
  const double dt = so.control_period_s;
  int drop_left = 0;
  for (size_t i = 0; i < run.robot.steps.size(); ++i) {
    logs::RobotLogStep& s = run.robot.steps[i];
    for (int k = 0; k < 3; ++k) s.base_rpy[k] += o.imu_noise_rad * rng.Normal();
    drift += o.odometry_drift_m_per_sqrt_s * std::sqrt(dt) * Eigen::Vector2d(rng.Normal(), rng.Normal());
    if (o.log_position)
      s.base_position.head<2>() += drift;
    else
      s.base_position.setZero();
    if (i > 0 && drop_left == 0 && rng.Uniform() < o.drop_rate_per_s * dt)
      drop_left = 1 + static_cast<int>(rng.Uniform() * o.drop_max_steps);
    if (drop_left > 0) {
      s.valid = false;
      --drop_left;
    }
  }
  run.robot.position_measured = o.log_position;
  run.robot.preallocated_unused = o.preallocated_unused_steps;

  // Motion capture.
  const PoseTrack truth = PoseTrackFromTrajectory(run.truth);
  const Eigen::Rotation2Dd to_path(o.frame_yaw_rad);
  const Eigen::Quaterniond to_mocap_q(Eigen::AngleAxisd(-o.frame_yaw_rad, Eigen::Vector3d::UnitZ()));
  run.mocap.source = "emulated mocap";
  run.mocap.kind = logs::MocapKind::kMarkers;
  const double t_end = run.truth.back().t_s;
  const double tm0 = o.clock_offset_s + (1 + o.clock_drift) * (-o.capture_lead_s);
  const double tm1 = o.clock_offset_s + (1 + o.clock_drift) * (t_end + o.capture_tail_s);
  // Frame n at n periods of the capture's own clock (to the microsecond).
  const int64_t n0 = static_cast<int64_t>(std::ceil(tm0 * o.capture_rate_hz));
  const int64_t n1 = static_cast<int64_t>(std::floor(tm1 * o.capture_rate_hz));
  if (o.mocap_format == HardwareEmulatorOptions::MocapFormat::kC3d && (n0 < 0 || n1 + 1 >= 65536))
    throw InputError("--clock-offset", 0, "",
                     fmt::format("the capture's frames {} .. {} (clock offset {} s at {} Hz) do not fit a C3D "
                                 "header's frame numbers (1 .. 65535)",
                                 n0, n1, o.clock_offset_s, o.capture_rate_hz));
  for (int64_t n = n0; n <= n1; ++n) {
    const double t_m = std::round(static_cast<double>(n) / o.capture_rate_hz * 1e6) / 1e6;
    if (rng.Uniform() < o.frame_drop) {
      // A C3D file has every frame: a dropped one has no marker.
      if (o.mocap_format == HardwareEmulatorOptions::MocapFormat::kC3d) {
        logs::MocapFrame empty;
        empty.t_s = t_m;
        run.mocap.frames.push_back(empty);
      }
      continue;
    }
    const double t_r = (t_m - o.clock_offset_s) / (1 + o.clock_drift);
    const Pose3 p = truth.At(t_r);
    const Eigen::Quaterniond q_m = to_mocap_q * p.orientation;
    const Eigen::Vector2d xy_m = to_path.inverse() * (p.position.head<2>() - o.frame_shift_m);
    const Eigen::Vector3d base_m(xy_m.x(), xy_m.y(), p.position.z());
    logs::MocapFrame f;
    f.t_s = t_m;
    for (size_t i = 0; i < run.layout.ids.size(); ++i) {
      const Eigen::Vector3d b = run.layout.body_positions[i];
      // Facing away from the cameras above: hidden by the body.
      const Eigen::Vector3d normal = (b + Eigen::Vector3d(0, 0, 0.1)).normalized();
      if ((q_m * normal).z() < 0.3) continue;
      if (rng.Uniform() < o.random_occlusion) continue;
      logs::MarkerObservation m;
      m.id = run.layout.ids[i];
      m.position = q_m * b + base_m;
      for (int c = 0; c < 3; ++c) m.position[c] += o.marker_noise_m * rng.Normal();
      m.confidence = 1;
      f.markers.push_back(m);
    }
    run.mocap.frames.push_back(std::move(f));
  }
  run.mocap.format.kind = logs::MocapKind::kMarkers;
  run.mocap.format.units = logs::LengthUnit::kMillimetre;
  run.mocap.format.up = logs::UpAxis::kY;
  run.mocap.format.synthetic = kSyntheticLabel;
  return run;
}

RealRunInput AsRealRun(const EmulatedRun& run, const std::string& name) {
  RealRunInput in;
  in.name = name;
  in.robot = run.robot;
  in.mocap = run.mocap;
  in.layout = run.layout;
  return in;
}

void WriteEmulatedRun(const EmulatedRun& run, const HardwareEmulatorOptions& o, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  logs::WriteRobotLog(run.robot, dir / "robot_log.pb");
  if (o.mocap_format == HardwareEmulatorOptions::MocapFormat::kC3d) {
    logs::C3dWriteOptions c;
    c.rate_hz = o.capture_rate_hz;
    c.units = run.mocap.format.units.value_or(logs::LengthUnit::kMillimetre);
    c.up = run.mocap.format.up.value_or(logs::UpAxis::kY);
    c.synthetic = kSyntheticLabel;
    WriteFileAtomic(dir / "mocap.c3d", logs::FormatMocapC3d(run.mocap, c));
  } else {
    WriteFileAtomic(dir / "mocap.csv", logs::FormatMocapCsv(run.mocap, run.mocap.format));
  }
  WriteFileAtomic(dir / "layout.yaml", fmt::format("# {}\nsynthetic: \"{}\"\n", kSyntheticLabel, kSyntheticLabel) +
                                           logs::FormatMarkerLayout(run.layout));
  YAML::Emitter y;
  y << YAML::Comment(kSyntheticLabel);
  y << YAML::BeginMap;
  y << YAML::Key << "synthetic" << YAML::Value << kSyntheticLabel;
  y << YAML::Key << "clock_offset_s" << YAML::Value << o.clock_offset_s;
  y << YAML::Key << "clock_drift" << YAML::Value << o.clock_drift;
  y << YAML::Key << "frame_yaw_rad" << YAML::Value << o.frame_yaw_rad;
  y << YAML::Key << "frame_shift_m" << YAML::Value << YAML::Flow << YAML::BeginSeq << o.frame_shift_m.x()
    << o.frame_shift_m.y() << YAML::EndSeq;
  y << YAML::Key << "ground_friction" << YAML::Value << o.ground_friction;
  y << YAML::Key << "motor_strength_ratio" << YAML::Value << o.motor_strength_ratio;
  y << YAML::Key << "extra_latency_s" << YAML::Value << o.extra_latency_s;
  y << YAML::Key << "pd_latency_s" << YAML::Value << run.sim.sensors.pd_latency_s;
  y << YAML::Key << "payload_kg" << YAML::Value << o.payload_kg;
  y << YAML::Key << "payload_position_m" << YAML::Value << YAML::Flow << YAML::BeginSeq << o.payload_position_m.x()
    << o.payload_position_m.y() << o.payload_position_m.z() << YAML::EndSeq;
  y << YAML::Key << "mocap_format" << YAML::Value
    << (o.mocap_format == HardwareEmulatorOptions::MocapFormat::kC3d ? "c3d" : "csv");
  y << YAML::Key << "arena_margin_m" << YAML::Value << o.arena_margin_m;
  y << YAML::Key << "capture_rate_hz" << YAML::Value << o.capture_rate_hz;
  y << YAML::Key << "marker_noise_m" << YAML::Value << o.marker_noise_m;
  y << YAML::Key << "seed" << YAML::Value << o.seed;
  y << YAML::EndMap;
  WriteFileAtomic(dir / "truth.yaml", std::string(y.c_str()) + "\n");
  YAML::Emitter sim;
  sim << SimOptionsToYaml(run.sim);
  WriteFileAtomic(
      dir / "truth_sim.yaml",
      fmt::format("# {}\n# The perturbed simulation the emulated robot ran.\n", kSyntheticLabel) + sim.c_str() + "\n");
  AtomicOutputFile traj(dir / "truth_trajectory.csv");
  const int k = run.truth.empty() ? 0 : static_cast<int>(run.truth.front().command.size());
  WriteTrajectoryCsv(run.truth, k, traj.stream());
  traj.Commit();
}

}  // namespace hrlq::replay
