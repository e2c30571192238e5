#include "replay/replay.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/atomic_file.h"
#include "core/checks.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/random.h"
#include "io/yaml_fields.h"
#include "io/yaml_tree.h"
#include "logs/log_kind.h"
#include "sim/minitaur_sim.h"

namespace hrlq::replay {

bool ReplayOptions::IsValid(std::string* error) const {
  if (!(high_level_rate_hz >= 0 && std::isfinite(high_level_rate_hz))) {
    *error = fmt::format("high_level_rate_hz must be >= 0 (0: every sample), got {}", high_level_rate_hz);
    return false;
  }
  if (!(latency_s >= 0 && latency_s < 10)) {
    *error = fmt::format("latency_s must be in [0, 10) s, got {}", latency_s);
    return false;
  }
  if (sim_runs < 0 || sim_runs > 1000) {
    *error = fmt::format("sim_runs must be in [0, 1000], got {}", sim_runs);
    return false;
  }
  return marker.IsValid(error) && align.IsValid(error) && sim.IsValid(error);
}

void VisitReplayOptions(YamlFields& f, ReplayOptions* o) {
  f.Field("high_level_rate_hz", &o->high_level_rate_hz);
  f.Field("latency_s", &o->latency_s);
  f.Field("sim_runs", &o->sim_runs);
  f.Field("seed", &o->seed);
  f.Section("marker", [&](YamlFields& m) {
    m.Field("huber_m", &o->marker.huber_m);
    m.Field("max_iterations", &o->marker.max_iterations);
    m.Field("outlier_m", &o->marker.outlier_m);
  });
  f.Section("align", [&](YamlFields& a) {
    AlignmentOptions& x = o->align;
    for (auto [key, v] : {std::pair{"offset_min_s", &x.offset_min_s}, std::pair{"offset_max_s", &x.offset_max_s}}) {
      if (a.reading() ? !a.Has(key) : !v->has_value()) continue;
      double d = v->value_or(0);
      a.Field(key, &d);
      *v = d;
    }
    a.Field("offset_grid_s", &x.offset_grid_s);
    a.Field("fit_drift", &x.fit_drift);
    a.Field("min_span_for_drift_s", &x.min_span_for_drift_s);
    a.Field("tilt_sigma_rad", &x.tilt_sigma_rad);
    a.Field("yaw_sigma_rad", &x.yaw_sigma_rad);
    a.Field("start_sigma_m", &x.start_sigma_m);
    a.Field("huber", &x.huber);
    a.Field("max_gap_s", &x.max_gap_s);
    a.Field("sample_stride", &x.sample_stride);
    a.Field("kernel_periods", &x.kernel_periods);
  });
}

std::vector<HighLevelRecord> ReconstructDecisions(const HierarchicalPolicy& policy, const Path& path,
                                                  const PoseTrack& track, double end_s, double rate_hz,
                                                  double latency_s) {
  std::vector<HighLevelRecord> out;
  if (!policy.HasHighLevel() || track.empty()) return out;
  const double dt = policy.spec().pmtg.control_period_s;
  PolicyState s = policy.NewState();
  for (int64_t step = 0; step * dt <= end_s + 1e-9;) {
    const double t = step * dt;
    double t_pose = t - latency_s;
    if (rate_hz > 0) t_pose = std::floor(t_pose * rate_hz + 1e-9) / rate_hz;
    int i = track.LastAtOrBefore(t_pose + 1e-9);
    if (i < 0) i = 0;  // nothing delivered yet: the first pose
    const Pose3& p = track.poses[i];
    const PolicyObservation o = PolicyView(policy.spec(), path, p.position.head<2>(), p.Yaw());
    const HighLevelDecision d = policy.Decide(o, &s);
    HighLevelRecord r;
    r.step = step;
    r.t_s = t;
    r.x_m = p.position.x();
    r.y_m = p.position.y();
    r.yaw_rad = p.Yaw();
    r.command = d.command;
    r.duration_steps = d.duration_steps;
    out.push_back(r);
    step += std::max(1, d.duration_steps);
  }
  return out;
}

RealRun ReconstructRealRun(const HierarchicalPolicy& policy, const Path& path, const RealRunInput& in,
                           const Eigen::Vector2d& offset, const ReplayOptions& o, const std::string& segment) {
  RealRun run;
  run.name = in.name;
  run.robot = in.robot;
  double t_end = -INFINITY;
  for (const auto& s : in.robot.steps)
    if (s.valid) t_end = std::max(t_end, s.t_s);
  const double t_begin = 0;
  if (in.mocap) {
    const logs::MocapLog& m = *in.mocap;
    if (m.kind == logs::MocapKind::kMarkers && !in.layout)
      throw InputError(m.source, 0, "",
                       "a marker capture needs a marker layout (--layout, or layout: in the replay file)");
    const std::vector<MarkerPose> poses =
        SolveMarkerPoses(m, in.layout ? &*in.layout : nullptr, o.marker, &run.markers);
    AlignmentOptions ao = o.align;
    ao.start = path.start();
    run.alignment = AlignClocksAndFrames(in.robot, poses, m.source, ao);
    run.from_mocap = true;
    for (const MarkerPose& p : poses) {
      if (!p.valid) continue;
      const double t = run.alignment.RobotTime(p.t_s);
      if (t < t_begin - 1e-9 || t > t_end + 1e-9) continue;
      if (!run.track.empty() && !(t > run.track.t_s.back())) continue;
      Pose3 q;
      q.position.head<2>() = run.alignment.ToPath(p.position.head<2>()) + offset;
      q.position.z() = p.position.z();
      q.orientation = Eigen::AngleAxisd(run.alignment.frame_yaw_rad, Eigen::Vector3d::UnitZ()) * p.orientation;
      run.track.t_s.push_back(t);
      run.track.poses.push_back(q);
    }
    if (run.track.empty())
      throw InputError(m.source, 0, "",
                       fmt::format("segment {}: no valid capture frame within the robot log's time span", segment));
  } else {
    if (!in.robot.position_measured)
      throw InputError(in.robot.source, 0, "",
                       fmt::format("segment {}: the log has no base position and no capture was given", segment));
    for (const auto& s : in.robot.steps) {
      if (!s.valid) continue;
      Pose3 q;
      q.position = s.base_position;
      q.position.head<2>() += offset;
      q.orientation = FromRollPitchYaw(s.base_rpy);
      run.track.t_s.push_back(s.t_s);
      run.track.poses.push_back(q);
    }
  }
  run.decisions =
      ReconstructDecisions(policy, path, run.track, run.track.t_s.back(), o.high_level_rate_hz, o.latency_s);
  return run;
}

namespace {

struct XyTrack {
  std::vector<double> t;
  std::vector<Eigen::Vector2d> xy;
  Eigen::Vector2d At(double time) const {
    if (time <= t.front()) return xy.front();
    if (time >= t.back()) return xy.back();
    const size_t i = std::upper_bound(t.begin(), t.end(), time) - t.begin() - 1;
    const double a = (time - t[i]) / (t[i + 1] - t[i]);
    return (1 - a) * xy[i] + a * xy[i + 1];
  }
};

XyTrack FromPoses(const PoseTrack& p) {
  XyTrack x;
  x.t = p.t_s;
  for (const auto& q : p.poses) x.xy.push_back(q.position.head<2>());
  return x;
}

XyTrack FromTrajectory(const std::vector<TrajectorySample>& traj) {
  XyTrack x;
  for (const auto& s : traj) {
    if (!x.t.empty() && !(s.t_s > x.t.back())) continue;
    x.t.push_back(s.t_s);
    x.xy.push_back(s.base.head<2>());
  }
  return x;
}

RunMetrics Measure(const XyTrack& tr, const Path& path, double end_m) {
  RunMetrics m;
  m.duration_s = tr.t.back() - tr.t.front();
  const double s0 = path.Project(tr.xy.front()).s_m;
  double best = s0, sum_lat = 0;
  for (size_t i = 0; i < tr.t.size(); ++i) {
    const PathProjection p = path.Project(tr.xy[i]);
    if (path.Inside(p)) best = std::max(best, p.s_m);
    sum_lat += std::abs(p.lateral_m);
    m.max_abs_lateral_m = std::max(m.max_abs_lateral_m, std::abs(p.lateral_m));
    if (std::isnan(m.time_to_end_s) && p.s_m >= end_m && path.Inside(p)) m.time_to_end_s = tr.t[i] - tr.t.front();
  }
  m.mean_abs_lateral_m = sum_lat / static_cast<double>(tr.t.size());
  m.along_path_m = best - s0;
  m.progress = best / path.Length();
  m.final_xy = tr.xy.back();
  return m;
}

double MeanDistance(const XyTrack& a, const XyTrack& b) {
  const double t0 = std::max(a.t.front(), b.t.front()), t1 = std::min(a.t.back(), b.t.back());
  double sum = 0;
  int n = 0;
  for (size_t i = 0; i < a.t.size(); ++i) {
    if (a.t[i] < t0 || a.t[i] > t1) continue;
    sum += (a.xy[i] - b.At(a.t[i])).norm();
    ++n;
  }
  return n ? sum / n : NAN;
}

// RMS distance to the centroid, and the std of the lateral offset.
void Spread(const std::vector<Eigen::Vector2d>& pts, const Path& path, double* spread, double* lateral_std) {
  if (pts.size() < 2) return;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  double ml = 0;
  std::vector<double> lat;
  for (const auto& p : pts) {
    c += p;
    lat.push_back(path.Project(p).lateral_m);
    ml += lat.back();
  }
  c /= static_cast<double>(pts.size());
  ml /= static_cast<double>(pts.size());
  double s2 = 0, l2 = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    s2 += (pts[i] - c).squaredNorm();
    l2 += (lat[i] - ml) * (lat[i] - ml);
  }
  *spread = std::sqrt(s2 / static_cast<double>(pts.size()));
  *lateral_std = std::sqrt(l2 / static_cast<double>(pts.size() - 1));
}

}  // namespace

SegmentResult ReplaySegment(const HierarchicalPolicy& policy, std::shared_ptr<const Path> path, const SegmentInput& seg,
                            int segment_index, const ReplayOptions& o) {
  std::string err;
  if (!o.IsValid(&err)) throw InputError("replay options", 0, "", err);
  if (seg.runs.empty()) throw InputError("segment " + seg.name, 0, "runs", "no runs");
  SegmentResult r;
  r.name = seg.name;
  r.offset_m = seg.offset_m;
  for (const auto& in : seg.runs) r.real.push_back(ReconstructRealRun(policy, *path, in, seg.offset_m, o, seg.name));

  std::vector<XyTrack> real_xy, sim_xy;
  double end_m = INFINITY, duration = 0;
  for (const auto& rr : r.real) {
    real_xy.push_back(FromPoses(rr.track));
    double reach = 0;
    for (const auto& xy : real_xy.back().xy) {
      const PathProjection p = path->Project(xy);
      if (path->Inside(p)) reach = std::max(reach, p.s_m);
    }
    end_m = std::min(end_m, reach);
    duration = std::max(duration, rr.track.t_s.back());
  }
  r.end_m = seg.end_m.value_or(end_m);

  // Simulated runs from the segment's start: the path's start pose shifted.
  PathSpec spec = path->spec();
  spec.start.xy += seg.offset_m;
  spec.time_limit_s = std::max(duration, o.sim.control_period_s);
  PathSpecProblem problem;
  const auto sim_path = Path::TryCreate(spec, &problem);
  if (!sim_path)
    throw InputError(seg.source.empty() ? "segment " + seg.name : seg.source, seg.offset_line, seg.offset_field,
                     fmt::format("the shifted start ({:.3f}, {:.3f}) is not a valid start: {}", spec.start.xy.x(),
                                 spec.start.xy.y(), problem.message));
  // Independent runs on the available threads (one simulation each); each
  // run's seed depends only on its index, so results do not depend on the
  // number of threads.
  const auto model = RobotModel::Create(o.sim.model);
  r.sims.resize(o.sim_runs);
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < o.sim_runs; ++k) {
    MinitaurSim sim(model, o.sim);
    RolloutOptions ro;
    ro.record_trajectory = true;
    ro.task.time_limit_s = spec.time_limit_s;
    ro.noise_seed = DeriveSeed(o.seed, {static_cast<uint64_t>(segment_index), static_cast<uint64_t>(k)});
    r.sims[k] = RunPathEpisode(policy, policy.normalisation(), sim_path, sim, ro);
  }
  for (const auto& sr : r.sims) sim_xy.push_back(FromTrajectory(sr.trajectory));

  // Metrics.
  double common = INFINITY;
  for (const auto& x : real_xy) common = std::min(common, x.t.back());
  for (const auto& x : sim_xy) common = std::min(common, x.t.back());
  r.spread.common_time_s = common;
  r.spread.real_runs = static_cast<int>(real_xy.size());
  r.spread.sim_runs = static_cast<int>(sim_xy.size());
  double r2s_sum = 0;
  int r2s_n = 0;
  for (size_t i = 0; i < real_xy.size(); ++i) {
    RunMetrics m = Measure(real_xy[i], *path, r.end_m);
    m.run = static_cast<int>(i);
    double sum = 0;
    for (const auto& s : sim_xy) sum += MeanDistance(real_xy[i], s);
    if (!sim_xy.empty()) m.real_to_sim_m = sum / static_cast<double>(sim_xy.size());
    if (std::isfinite(m.real_to_sim_m)) {
      r2s_sum += m.real_to_sim_m;
      ++r2s_n;
    }
    r.metrics.push_back(m);
  }
  for (size_t k = 0; k < sim_xy.size(); ++k) {
    RunMetrics m = Measure(sim_xy[k], *path, r.end_m);
    m.simulated = true;
    m.run = static_cast<int>(k);
    double sum = 0;
    for (const auto& x : real_xy) sum += MeanDistance(sim_xy[k], x);
    m.real_to_sim_m = sum / static_cast<double>(real_xy.size());
    r.metrics.push_back(m);
  }
  if (r2s_n) r.spread.mean_real_to_sim_m = r2s_sum / r2s_n;
  std::vector<Eigen::Vector2d> rp, sp;
  for (const auto& x : real_xy) rp.push_back(x.At(common));
  for (const auto& x : sim_xy) sp.push_back(x.At(common));
  Spread(rp, *path, &r.spread.real_spread_m, &r.spread.real_lateral_std_m);
  Spread(sp, *path, &r.spread.sim_spread_m, &r.spread.sim_lateral_std_m);
  return r;
}

namespace {

// alignment.yaml: the clock and frame alignment and the marker fit per real run.
void WriteAlignmentYaml(const std::vector<SegmentResult>& segments, const std::filesystem::path& dir) {
  std::string y = "# Clock and frame alignment per real run (analysis/replay/align.h)\n";
  for (size_t s = 0; s < segments.size(); ++s)
    for (const auto& rr : segments[s].real) {
      y += fmt::format("- segment: {}\n  run: {}\n  pose_source: {}\n", segments[s].name, rr.name,
                       rr.from_mocap ? "motion capture" : "robot log");
      if (!rr.from_mocap) continue;
      std::string a = FormatAlignment(rr.alignment);
      std::string ind;
      for (size_t i = 0; i < a.size(); ++i) {
        if (i == 0 || a[i - 1] == '\n') ind += "  ";
        ind += a[i];
      }
      y += ind;
      y += fmt::format(
          "  marker_frames: {{frames: {}, solved: {}, too_few_markers: {}, outlier_markers: {}, "
          "mean_rms_m: {:.5f}}}\n",
          rr.markers.frames, rr.markers.solved, rr.markers.too_few_markers, rr.markers.outlier_markers,
          rr.markers.mean_rms_m);
    }
  WriteFileAtomic(dir / "alignment.yaml", y);
}

// decisions.csv: the reconstructed high-level decisions of the real runs.
void WriteDecisionsCsv(const std::vector<SegmentResult>& segments, int command_dim, const std::filesystem::path& dir) {
  AtomicOutputFile f(dir / "decisions.csv");
  std::vector<std::string> h = {"segment", "run", "step", "t_s", "x_m", "y_m", "yaw_rad"};
  for (int i = 0; i < command_dim; ++i) h.push_back(fmt::format("cmd_{}", i));
  h.push_back("duration_steps");
  CsvWriter w(f.stream(), h);
  std::vector<double> row;
  for (size_t s = 0; s < segments.size(); ++s)
    for (size_t r = 0; r < segments[s].real.size(); ++r)
      for (const auto& d : segments[s].real[r].decisions) {
        row = {static_cast<double>(s),
               static_cast<double>(r),
               static_cast<double>(d.step),
               d.t_s,
               d.x_m,
               d.y_m,
               d.yaw_rad};
        for (int i = 0; i < command_dim; ++i) row.push_back(d.command[i]);
        row.push_back(d.duration_steps);
        w.Row(row);
      }
  f.Commit();
}

// real_trajectories.csv: the real runs' base poses, in the path frame too.
void WriteRealTrajectoriesCsv(const std::vector<SegmentResult>& segments, const Path& path,
                              const std::filesystem::path& dir) {
  const std::vector<std::string> th = {"segment", "run", "t_s", "x_m", "y_m", "yaw_rad", "s_m", "lateral_m"};
  AtomicOutputFile f(dir / "real_trajectories.csv");
  CsvWriter w(f.stream(), th);
  for (size_t s = 0; s < segments.size(); ++s)
    for (size_t r = 0; r < segments[s].real.size(); ++r) {
      const PoseTrack& tr = segments[s].real[r].track;
      for (size_t i = 0; i < tr.size(); ++i) {
        const Eigen::Vector2d xy = tr.poses[i].position.head<2>();
        const PathProjection p = path.Project(xy);
        const double row[] = {static_cast<double>(s),
                              static_cast<double>(r),
                              tr.t_s[i],
                              xy.x(),
                              xy.y(),
                              tr.poses[i].Yaw(),
                              p.s_m,
                              p.lateral_m};
        w.Row(row);
      }
    }
  f.Commit();
}

// sim_trajectories.csv: the simulated runs' base poses, in the path frame too.
void WriteSimTrajectoriesCsv(const std::vector<SegmentResult>& segments, const Path& path,
                             const std::filesystem::path& dir) {
  const std::vector<std::string> th = {"segment", "run", "t_s", "x_m", "y_m", "yaw_rad", "s_m", "lateral_m"};
  AtomicOutputFile f(dir / "sim_trajectories.csv");
  CsvWriter w(f.stream(), th);
  for (size_t s = 0; s < segments.size(); ++s)
    for (size_t k = 0; k < segments[s].sims.size(); ++k)
      for (const auto& ts : segments[s].sims[k].trajectory) {
        const PathProjection p = path.Project(ts.base.head<2>());
        const double row[] = {static_cast<double>(s),
                              static_cast<double>(k),
                              ts.t_s,
                              ts.base.x(),
                              ts.base.y(),
                              ts.rpy[2],
                              p.s_m,
                              p.lateral_m};
        w.Row(row);
      }
  f.Commit();
}

// metrics.csv: one row per run, real and simulated.
void WriteMetricsCsv(const std::vector<SegmentResult>& segments, const std::filesystem::path& dir) {
  AtomicOutputFile f(dir / "metrics.csv");
  CsvWriter w(f.stream(),
              {"segment", "simulated", "run", "duration_s", "along_path_m", "progress", "mean_abs_lateral_m",
               "max_abs_lateral_m", "segment_end_m", "time_to_end_s", "real_to_sim_m", "final_x_m", "final_y_m"});
  for (size_t s = 0; s < segments.size(); ++s)
    for (const auto& m : segments[s].metrics) {
      const double row[] = {static_cast<double>(s), m.simulated ? 1.0 : 0.0, static_cast<double>(m.run),
                            m.duration_s,           m.along_path_m,          m.progress,
                            m.mean_abs_lateral_m,   m.max_abs_lateral_m,     segments[s].end_m,
                            m.time_to_end_s,        m.real_to_sim_m,         m.final_xy.x(),
                            m.final_xy.y()};
      w.Row(row);
    }
  f.Commit();
}

// spread.csv: one row per segment.
void WriteSpreadCsv(const std::vector<SegmentResult>& segments, const std::filesystem::path& dir) {
  AtomicOutputFile f(dir / "spread.csv");
  CsvWriter w(f.stream(), {"segment", "real_runs", "sim_runs", "common_time_s", "real_spread_m", "sim_spread_m",
                           "real_lateral_std_m", "sim_lateral_std_m", "mean_real_to_sim_m"});
  for (size_t s = 0; s < segments.size(); ++s) {
    const SegmentSpread& p = segments[s].spread;
    const double row[] = {static_cast<double>(s),
                          static_cast<double>(p.real_runs),
                          static_cast<double>(p.sim_runs),
                          p.common_time_s,
                          p.real_spread_m,
                          p.sim_spread_m,
                          p.real_lateral_std_m,
                          p.sim_lateral_std_m,
                          p.mean_real_to_sim_m};
    w.Row(row);
  }
  f.Commit();
}

// summary.txt: the above, for a reader.
void WriteSummaryText(const std::vector<SegmentResult>& segments, const std::filesystem::path& dir) {
  std::string t;
  for (size_t s = 0; s < segments.size(); ++s) {
    const auto& g = segments[s];
    t += fmt::format("segment {} ({}): offset ({:.3f}, {:.3f}) m, end at {:.3f} m along the path\n", s, g.name,
                     g.offset_m.x(), g.offset_m.y(), g.end_m);
    for (const auto& m : g.metrics)
      t += fmt::format(
          "  {} run {}: {:.2f} s, along path {:.3f} m, mean |lateral| {:.3f} m, time to end {}, "
          "real-to-sim {:.3f} m\n",
          m.simulated ? "sim " : "real", m.run, m.duration_s, m.along_path_m, m.mean_abs_lateral_m,
          std::isnan(m.time_to_end_s) ? "never" : fmt::format("{:.2f} s", m.time_to_end_s), m.real_to_sim_m);
    t += fmt::format("  spread at {:.2f} s: real {:.3f} m ({} runs), sim {:.3f} m ({} runs)\n", g.spread.common_time_s,
                     g.spread.real_spread_m, g.spread.real_runs, g.spread.sim_spread_m, g.spread.sim_runs);
  }
  WriteFileAtomic(dir / "summary.txt", t);
}

}  // namespace

void WriteReplay(const std::vector<SegmentResult>& segments, const Path& path, int command_dim,
                 const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  WriteAlignmentYaml(segments, dir);
  WriteDecisionsCsv(segments, command_dim, dir);
  WriteRealTrajectoriesCsv(segments, path, dir);
  WriteSimTrajectoriesCsv(segments, path, dir);
  WriteMetricsCsv(segments, dir);
  WriteSpreadCsv(segments, dir);
  WriteSummaryText(segments, dir);
}

ReplayFile ReadReplayFile(const std::filesystem::path& file, const SimOptions& sim) {
  const std::string src = file.string();
  const YAML::Node root = LoadYamlFile(src);
  const std::filesystem::path base = file.parent_path();
  auto rel = [&](const std::string& p) {
    return std::filesystem::path(p).is_absolute() ? std::filesystem::path(p) : base / p;
  };
  ReplayFile rf;
  rf.options.sim = sim;
  YamlFields f(root, src, "");
  std::string policy, path;
  f.Field("policy", &policy);
  f.Field("path", &path);
  VisitReplayOptions(f, &rf.options);
  const YAML::Node segs = f.Raw("segments");
  f.Finish();
  if (policy.empty()) f.Fail("policy", "missing required field");
  if (path.empty()) f.Fail("path", "missing required field");
  rf.policy = rel(policy);
  rf.path = rel(path);
  if (!segs || !segs.IsSequence() || segs.size() == 0)
    throw InputError(src, segs ? segs.Mark().line + 1 : 0, "segments", "expected a non-empty list");
  for (size_t i = 0; i < segs.size(); ++i) {
    const std::string prefix = fmt::format("segments[{}]", i);
    YamlFields sf(segs[i], src, prefix);
    SegmentInput seg;
    seg.name = fmt::format("{}", i);
    sf.Field("name", &seg.name);
    std::vector<double> offset;
    sf.Field("offset_m", &offset);
    double end_m = NAN;
    if (segs[i]["end_m"]) {
      sf.Field("end_m", &end_m);
      // Arc length along the path, m: the path's own bound on coordinates.
      if (!FiniteInRange(end_m, 0, 1e6)) sf.Fail("end_m", fmt::format("must be in [0, 1e6] m, got {}", end_m));
      seg.end_m = end_m;
    }
    const YAML::Node runs = sf.Raw("runs");
    sf.Finish();
    if (!offset.empty()) {
      if (offset.size() != 2) sf.Fail("offset_m", "expected [x, y] in m");
      seg.offset_m = {offset[0], offset[1]};
      seg.source = src;
      seg.offset_line = KeyLine(segs[i], "offset_m");
      seg.offset_field = prefix + ".offset_m";
    }
    if (!runs || !runs.IsSequence() || runs.size() == 0)
      throw InputError(src, segs[i].Mark().line + 1, prefix + ".runs", "expected a non-empty list");
    for (size_t k = 0; k < runs.size(); ++k) {
      YamlFields rf2(runs[k], src, fmt::format("{}.runs[{}]", prefix, k));
      std::string log, mocap, layout;
      rf2.Field("robot_log", &log);
      rf2.Field("mocap", &mocap);
      rf2.Field("layout", &layout);
      rf2.Finish();
      if (log.empty()) rf2.Fail("robot_log", "missing required field");
      RealRunInput in;
      in.name = log;
      in.robot = logs::ReadRobotLog(rel(log));
      if (!layout.empty()) in.layout = logs::ReadMarkerLayout(rel(layout));
      if (!mocap.empty()) in.mocap = logs::ReadMocap(rel(mocap), {}, in.layout ? &*in.layout : nullptr);
      seg.runs.push_back(std::move(in));
    }
    rf.segments.push_back(std::move(seg));
  }
  std::string err;
  if (!rf.options.IsValid(&err)) throw InputError(src, 0, "", err);
  return rf;
}

}  // namespace hrlq::replay
