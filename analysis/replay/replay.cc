#include "replay/replay.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/atomic_file.h"
#include "core/checks.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/random.h"
#include "io/yaml_fields.h"
#include "io/yaml_tree.h"
#include "logs/log_kind.h"
#include "replay/arena.h"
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
  if (!(arena_margin_m >= 0 && arena_margin_m <= 100)) {
    *error = fmt::format("arena_margin_m must be in [0, 100] m, got {}", arena_margin_m);
    return false;
  }
  if (sim_runs < 0 || sim_runs > 1000) {
    *error = fmt::format("sim_runs must be in [0, 1000], got {}", sim_runs);
    return false;
  }
  if (identified_sim && !identified_sim->IsValid(error)) {
    *error = "identified simulation: " + *error;
    return false;
  }
  return marker.IsValid(error) && align.IsValid(error) && sim.IsValid(error);
}

void VisitReplayOptions(YamlFields& f, ReplayOptions* o) {
  f.Field("high_level_rate_hz", &o->high_level_rate_hz);
  f.Enum("sim_start", &o->sim_start,
         {{"measured", ReplayOptions::SimStart::kMeasured}, {"path", ReplayOptions::SimStart::kPath}});
  f.Field("latency_s", &o->latency_s);
  f.Field("sim_runs", &o->sim_runs);
  f.Field("arena_margin_m", &o->arena_margin_m);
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
    run.synthetic = m.format.synthetic;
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
  std::vector<double> yaw;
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
  for (const auto& q : p.poses) {
    x.xy.push_back(q.position.head<2>());
    x.yaw.push_back(q.Yaw());
  }
  return x;
}

XyTrack FromTrajectory(const std::vector<TrajectorySample>& traj) {
  XyTrack x;
  for (const auto& s : traj) {
    if (!x.t.empty() && !(s.t_s > x.t.back())) continue;
    x.t.push_back(s.t_s);
    x.xy.push_back(s.base.head<2>());
    x.yaw.push_back(s.rpy[2]);
  }
  return x;
}

RunMetrics Measure(const XyTrack& tr, const std::vector<HighLevelRecord>& decisions, double control_period_s,
                   const Path& path, double end_m) {
  RunMetrics m;
  m.duration_s = tr.t.back() - tr.t.front();
  const double s0 = path.Project(tr.xy.front()).s_m;
  double best = s0, sum_lat = 0, sum_heading = 0;
  for (size_t i = 0; i < tr.t.size(); ++i) {
    const PathProjection p = path.Project(tr.xy[i]);
    if (path.Inside(p)) best = std::max(best, p.s_m);
    sum_lat += std::abs(p.lateral_m);
    sum_heading += std::abs(std::remainder(tr.yaw[i] - path.HeadingAt(p.s_m), 2 * std::numbers::pi));
    if (std::isnan(m.time_to_goal_s) && (tr.xy[i] - path.goal()).norm() <= path.goal_radius_m())
      m.time_to_goal_s = tr.t[i] - tr.t.front();
    m.max_abs_lateral_m = std::max(m.max_abs_lateral_m, std::abs(p.lateral_m));
    if (std::isnan(m.time_to_end_s) && p.s_m >= end_m && path.Inside(p)) m.time_to_end_s = tr.t[i] - tr.t.front();
  }
  m.mean_abs_lateral_m = sum_lat / static_cast<double>(tr.t.size());
  m.mean_abs_heading_error_rad = sum_heading / static_cast<double>(tr.t.size());
  m.decisions = static_cast<int>(decisions.size());
  if (!decisions.empty()) {
    double steps = 0;
    for (const auto& d : decisions) steps += std::max(1, d.duration_steps);
    m.mean_decision_interval_s = steps * control_period_s / static_cast<double>(decisions.size());
  }
  m.along_path_m = best - s0;
  m.progress = best / path.Length();
  m.final_xy = tr.xy.back();
  return m;
}

// The mean distance at equal times over the longer run's span, the shorter
// one held where it ended (a fallen robot stays where it fell; a run that
// ends early does not shorten its gap), at the longer one's samples.
double MeanDistance(const XyTrack& a, const XyTrack& b) {
  const XyTrack& longer = a.t.back() >= b.t.back() ? a : b;
  const XyTrack& other = &longer == &a ? b : a;
  const double t0 = std::max(a.t.front(), b.t.front());
  double sum = 0;
  int n = 0;
  for (size_t i = 0; i < longer.t.size(); ++i) {
    if (longer.t[i] < t0) continue;
    sum += (longer.xy[i] - other.At(longer.t[i])).norm();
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

// Where the simulated runs start: the real runs' mean pose at their first
// sample (the robot's t = 0; the offset is in the track), or the path's
// start plus the offset.
Pose2 SimStart(const SegmentResult& r, const Path& path, const ReplayOptions& o) {
  Pose2 start = path.spec().start;
  if (o.sim_start == ReplayOptions::SimStart::kPath) {
    start.xy += r.offset_m;
    return start;
  }
  Eigen::Vector2d xy = Eigen::Vector2d::Zero(), heading = Eigen::Vector2d::Zero();
  for (const auto& rr : r.real) {
    const Pose3& p = rr.track.poses.front();
    xy += p.position.head<2>();
    heading += Eigen::Vector2d(std::cos(p.Yaw()), std::sin(p.Yaw()));
  }
  start.xy = xy / static_cast<double>(r.real.size());
  start.yaw_rad = std::atan2(heading.y(), heading.x());
  // A simulated run starts when its robot has settled (settle_s after the
  // reset), and settling moves it by millimetres: reset where that settling
  // ends at the measured pose (the drift of one settling there).
  MinitaurSim sim(RobotModel::Create(o.sim.model), o.sim);
  sim.Reset(start.xy.x(), start.xy.y(), start.yaw_rad, 0);
  const Eigen::Vector2d drift = sim.TrueBase().position.head<2>() - start.xy;
  const double yaw_drift = std::remainder(sim.TrueRollPitchYaw()[2] - start.yaw_rad, 2 * std::numbers::pi);
  start.xy -= drift;
  start.yaw_rad -= yaw_drift;
  return start;
}

// The metrics of one simulation's runs against the real ones, and the spread.
void MeasureSims(const std::vector<RolloutResult>& sims, bool identified, const std::vector<XyTrack>& real_xy,
                 const Path& path, double control_period_s, SegmentResult* r, SegmentSpread* spread) {
  std::vector<XyTrack> sim_xy;
  for (const auto& sr : sims) sim_xy.push_back(FromTrajectory(sr.trajectory));
  double common = INFINITY;
  for (const auto& x : real_xy) common = std::min(common, x.t.back());
  for (const auto& x : sim_xy) common = std::min(common, x.t.back());
  spread->common_time_s = common;
  spread->real_runs = static_cast<int>(real_xy.size());
  spread->sim_runs = static_cast<int>(sim_xy.size());
  double r2s_sum = 0;
  int r2s_n = 0;
  for (size_t i = 0; i < real_xy.size(); ++i) {
    double sum = 0;
    for (const auto& x : sim_xy) sum += MeanDistance(real_xy[i], x);
    const double d = sim_xy.empty() ? NAN : sum / static_cast<double>(sim_xy.size());
    if (!identified) r->metrics[i].real_to_sim_m = d;  // metrics[i] is real run i (measured first)
    if (std::isfinite(d)) {
      r2s_sum += d;
      ++r2s_n;
    }
  }
  for (size_t k = 0; k < sim_xy.size(); ++k) {
    RunMetrics m = Measure(sim_xy[k], sims[k].decisions, control_period_s, path, r->end_m);
    m.simulated = true;
    m.identified = identified;
    m.run = static_cast<int>(k);
    double sum = 0;
    for (const auto& x : real_xy) sum += MeanDistance(sim_xy[k], x);
    m.real_to_sim_m = sum / static_cast<double>(real_xy.size());
    r->metrics.push_back(m);
  }
  if (r2s_n) spread->mean_real_to_sim_m = r2s_sum / r2s_n;
  std::vector<Eigen::Vector2d> rp, sp;
  for (const auto& x : real_xy) rp.push_back(x.At(common));
  for (const auto& x : sim_xy) sp.push_back(x.At(common));
  Spread(rp, path, &spread->real_spread_m, &spread->real_lateral_std_m);
  Spread(sp, path, &spread->sim_spread_m, &spread->sim_lateral_std_m);
}

// The compared metrics, by name.
const std::vector<std::pair<const char*, double RunMetrics::*>> kComparedMetrics = {
    {"duration_s", &RunMetrics::duration_s},
    {"progress", &RunMetrics::progress},
    {"along_path_m", &RunMetrics::along_path_m},
    {"mean_abs_lateral_m", &RunMetrics::mean_abs_lateral_m},
    {"max_abs_lateral_m", &RunMetrics::max_abs_lateral_m},
    {"mean_abs_heading_error_rad", &RunMetrics::mean_abs_heading_error_rad},
    {"time_to_end_s", &RunMetrics::time_to_end_s},
    {"time_to_goal_s", &RunMetrics::time_to_goal_s},
    {"mean_decision_interval_s", &RunMetrics::mean_decision_interval_s},
};

MetricMoments MomentsOf(const std::vector<double>& v) {
  MetricMoments m;
  m.runs = static_cast<int>(v.size());
  std::vector<double> f;
  for (double x : v)
    if (std::isfinite(x)) f.push_back(x);
  m.reached = static_cast<int>(f.size());
  if (f.empty()) return m;
  double sum = 0;
  for (double x : f) sum += x;
  m.mean = sum / static_cast<double>(f.size());
  m.min = *std::min_element(f.begin(), f.end());
  m.max = *std::max_element(f.begin(), f.end());
  if (f.size() >= 2) {
    double s2 = 0;
    for (double x : f) s2 += (x - m.mean) * (x - m.mean);
    m.std = std::sqrt(s2 / static_cast<double>(f.size() - 1));
  }
  return m;
}

void Compare(SegmentResult* r) {
  auto values = [&](auto pick, double RunMetrics::*field) {
    std::vector<double> v;
    for (const auto& m : r->metrics)
      if (pick(m)) v.push_back(m.*field);
    return v;
  };
  auto is_real = [](const RunMetrics& m) { return !m.simulated; };
  auto add = [&](const char* name, const MetricMoments& real, const MetricMoments& sim, const char* label) {
    r->comparison.push_back({name, label, real, sim, sim.std > 0 ? (real.mean - sim.mean) / sim.std : NAN});
  };
  for (const bool identified : {false, true}) {
    if (identified && r->identified_sims.empty()) continue;
    auto is_sim = [identified](const RunMetrics& m) { return m.simulated && m.identified == identified; };
    const char* label = identified ? "identified" : "nominal";
    for (const auto& [name, field] : kComparedMetrics)
      add(name, MomentsOf(values(is_real, field)), MomentsOf(values(is_sim, field)), label);
    std::vector<double> real_d, sim_d;
    for (const auto& m : r->metrics) {
      if (is_real(m)) real_d.push_back(m.decisions);
      if (is_sim(m)) sim_d.push_back(m.decisions);
    }
    add("decisions", MomentsOf(real_d), MomentsOf(sim_d), label);
    // The gap itself: the real runs' mean distance to this simulation's runs
    // at equal times, and each simulated run's to the real ones.
    MetricMoments gap;
    gap.mean = identified ? r->identified_spread.mean_real_to_sim_m : r->spread.mean_real_to_sim_m;
    gap.runs = static_cast<int>(real_d.size());
    gap.reached = std::isfinite(gap.mean) ? gap.runs : 0;
    add("real_to_sim_m", gap, MomentsOf(values(is_sim, &RunMetrics::real_to_sim_m)), label);
  }
}

std::vector<RolloutResult> RunSims(const HierarchicalPolicy& policy, std::shared_ptr<const Path> sim_path,
                                   const SimOptions& sim_options, int runs, uint64_t seed, int segment_index) {
  // Independent runs on the available threads (one simulation each); each
  // run's seed depends only on its index, so results do not depend on the
  // number of threads. The same seeds under either simulation.
  const auto model = RobotModel::Create(sim_options.model);
  std::vector<RolloutResult> out(runs);
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < runs; ++k) {
    MinitaurSim sim(model, sim_options);
    RolloutOptions ro;
    ro.record_trajectory = true;
    ro.task.time_limit_s = sim_path->spec().time_limit_s;
    ro.noise_seed = DeriveSeed(seed, {static_cast<uint64_t>(segment_index), static_cast<uint64_t>(k)});
    out[k] = RunPathEpisode(policy, policy.normalisation(), sim_path, sim, ro);
  }
  return out;
}

}  // namespace

bool SegmentResult::Synthetic() const {
  return std::any_of(real.begin(), real.end(), [](const RealRun& r) { return !r.synthetic.empty(); });
}

SegmentResult ReplaySegment(const HierarchicalPolicy& policy, std::shared_ptr<const Path> path, const SegmentInput& seg,
                            int segment_index, const ReplayOptions& o) {
  std::string err;
  if (!o.IsValid(&err)) throw InputError("replay options", 0, "", err);
  if (seg.runs.empty()) throw InputError("segment " + seg.name, 0, "runs", "no runs");
  SegmentResult r;
  r.name = seg.name;
  r.offset_m = seg.offset_m;
  for (const auto& in : seg.runs) r.real.push_back(ReconstructRealRun(policy, *path, in, seg.offset_m, o, seg.name));

  std::vector<XyTrack> real_xy;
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

  // The simulated runs' path: the arena, from the segment's start, for as
  // long as the longest real run.
  r.sim_start = SimStart(r, *path, o);
  const bool shifted = !seg.source.empty();
  PathSpecProblem problem;
  const auto sim_path =
      ArenaPath(*path, r.sim_start, o.arena_margin_m, std::max(duration, o.sim.control_period_s), &problem);
  if (!sim_path) {
    // A segment's offset moves the start, measured or not: name where it was set.
    throw InputError(shifted ? seg.source : "segment " + seg.name, shifted ? seg.offset_line : 0,
                     shifted ? seg.offset_field : "",
                     fmt::format("the {} start ({:.3f}, {:.3f}) is not a valid start on the arena (the region "
                                 "widened by {} m per side): {}",
                                 shifted ? "shifted" : "measured", r.sim_start.xy.x(), r.sim_start.xy.y(),
                                 o.arena_margin_m, problem.message));
  }
  // Decisions' durations are in the policy's control steps (its PMTG period).
  const double dt = policy.spec().pmtg.control_period_s;
  for (size_t i = 0; i < real_xy.size(); ++i) {
    RunMetrics m = Measure(real_xy[i], r.real[i].decisions, dt, *path, r.end_m);
    m.run = static_cast<int>(i);
    r.metrics.push_back(m);
  }
  r.sims = RunSims(policy, sim_path, o.sim, o.sim_runs, o.seed, segment_index);
  MeasureSims(r.sims, false, real_xy, *path, dt, &r, &r.spread);
  if (o.identified_sim) {
    r.identified_sims = RunSims(policy, sim_path, *o.identified_sim, o.sim_runs, o.seed, segment_index);
    MeasureSims(r.identified_sims, true, real_xy, *path, dt, &r, &r.identified_spread);
  }
  Compare(&r);
  return r;
}

namespace {

// alignment.yaml: the clock and frame alignment and the marker fit per real run.
void WriteAlignmentYaml(const std::vector<SegmentResult>& segments, const std::filesystem::path& dir) {
  std::string y = "# Clock and frame alignment per real run (analysis/replay/align.h)\n";
  for (const auto& g : segments)
    for (const auto& rr : g.real)
      if (!rr.synthetic.empty()) y += fmt::format("# {}: {}\n", rr.name, rr.synthetic);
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
  const std::vector<std::string> th = {"segment", "run", "t_s",       "x_m",       "y_m",
                                       "yaw_rad", "s_m", "lateral_m", "identified"};
  AtomicOutputFile f(dir / "sim_trajectories.csv");
  CsvWriter w(f.stream(), th);
  for (size_t s = 0; s < segments.size(); ++s)
    for (const bool identified : {false, true}) {
      const auto& sims = identified ? segments[s].identified_sims : segments[s].sims;
      for (size_t k = 0; k < sims.size(); ++k)
        for (const auto& ts : sims[k].trajectory) {
          const PathProjection p = path.Project(ts.base.head<2>());
          const double row[] = {static_cast<double>(s),
                                static_cast<double>(k),
                                ts.t_s,
                                ts.base.x(),
                                ts.base.y(),
                                ts.rpy[2],
                                p.s_m,
                                p.lateral_m,
                                identified ? 1.0 : 0.0};
          w.Row(row);
        }
    }
  f.Commit();
}

// metrics.csv: one row per run, real and simulated.
void WriteMetricsCsv(const std::vector<SegmentResult>& segments, const std::filesystem::path& dir) {
  AtomicOutputFile f(dir / "metrics.csv");
  CsvWriter w(f.stream(),
              {"segment", "simulated", "run", "duration_s", "along_path_m", "progress", "mean_abs_lateral_m",
               "max_abs_lateral_m", "segment_end_m", "time_to_end_s", "real_to_sim_m", "final_x_m", "final_y_m",
               "time_to_goal_s", "mean_abs_heading_error_rad", "decisions", "mean_decision_interval_s", "identified"});
  for (size_t s = 0; s < segments.size(); ++s)
    for (const auto& m : segments[s].metrics) {
      const double row[] = {static_cast<double>(s),
                            m.simulated ? 1.0 : 0.0,
                            static_cast<double>(m.run),
                            m.duration_s,
                            m.along_path_m,
                            m.progress,
                            m.mean_abs_lateral_m,
                            m.max_abs_lateral_m,
                            segments[s].end_m,
                            m.time_to_end_s,
                            m.real_to_sim_m,
                            m.final_xy.x(),
                            m.final_xy.y(),
                            m.time_to_goal_s,
                            m.mean_abs_heading_error_rad,
                            static_cast<double>(m.decisions),
                            m.mean_decision_interval_s,
                            m.identified ? 1.0 : 0.0};
      w.Row(row);
    }
  f.Commit();
}

// comparison.csv: every metric real against each simulation's runs.
void WriteComparisonCsv(const std::vector<SegmentResult>& segments, const std::filesystem::path& dir) {
  AtomicOutputFile f(dir / "comparison.csv");
  CsvWriter w(f.stream(), {"segment", "metric", "sim", "real_mean", "real_std", "real_reached", "real_runs", "sim_mean",
                           "sim_std", "sim_min", "sim_max", "sim_reached", "sim_runs", "z", "data"});
  for (size_t s = 0; s < segments.size(); ++s)
    for (const auto& c : segments[s].comparison)
      w.Row({static_cast<int>(s), c.metric, c.simulation, c.real.mean, c.real.std, c.real.reached, c.real.runs,
             c.sim.mean, c.sim.std, c.sim.min, c.sim.max, c.sim.reached, c.sim.runs, c.z,
             segments[s].Synthetic() ? "SYNTHETIC" : "real"});
  f.Commit();
}

// spread.csv: one row per segment.
void WriteSpreadCsv(const std::vector<SegmentResult>& segments, const std::filesystem::path& dir) {
  AtomicOutputFile f(dir / "spread.csv");
  CsvWriter w(f.stream(), {"segment", "real_runs", "sim_runs", "common_time_s", "real_spread_m", "sim_spread_m",
                           "real_lateral_std_m", "sim_lateral_std_m", "mean_real_to_sim_m", "identified"});
  for (size_t s = 0; s < segments.size(); ++s)
    for (const bool identified : {false, true}) {
      if (identified && segments[s].identified_sims.empty()) continue;
      const SegmentSpread& p = identified ? segments[s].identified_spread : segments[s].spread;
      const double row[] = {static_cast<double>(s),
                            static_cast<double>(p.real_runs),
                            static_cast<double>(p.sim_runs),
                            p.common_time_s,
                            p.real_spread_m,
                            p.sim_spread_m,
                            p.real_lateral_std_m,
                            p.sim_lateral_std_m,
                            p.mean_real_to_sim_m,
                            identified ? 1.0 : 0.0};
      w.Row(row);
    }
  f.Commit();
}

// summary.txt: the above, for a reader.
bool AnySynthetic(const std::vector<SegmentResult>& segments) {
  return std::any_of(segments.begin(), segments.end(), [](const SegmentResult& s) { return s.Synthetic(); });
}

void WriteSummaryText(const std::vector<SegmentResult>& segments, const std::filesystem::path& dir) {
  std::string t;
  if (AnySynthetic(segments)) t += "SYNTHETIC: the real runs are emulated (hrl emulate-hardware), not a real robot's\n";
  for (size_t s = 0; s < segments.size(); ++s) {
    const auto& g = segments[s];
    t += fmt::format("segment {} ({}): offset ({:.3f}, {:.3f}) m, end at {:.3f} m along the path\n", s, g.name,
                     g.offset_m.x(), g.offset_m.y(), g.end_m);
    for (const auto& m : g.metrics)
      t += fmt::format(
          "  {} run {}: {:.2f} s, along path {:.3f} m, mean |lateral| {:.3f} m, time to end {}, "
          "real-to-sim {:.3f} m\n",
          m.simulated ? (m.identified ? "sim (identified)" : "sim (nominal)") : "real", m.run, m.duration_s,
          m.along_path_m, m.mean_abs_lateral_m,
          std::isnan(m.time_to_end_s) ? "never" : fmt::format("{:.2f} s", m.time_to_end_s), m.real_to_sim_m);
    t += fmt::format("  spread at {:.2f} s: real {:.3f} m ({} runs), sim {:.3f} m ({} runs)\n", g.spread.common_time_s,
                     g.spread.real_spread_m, g.spread.real_runs, g.spread.sim_spread_m, g.spread.sim_runs);
    t += fmt::format("  simulated runs from ({:.3f}, {:.3f}) m, yaw {:.3f} rad\n", g.sim_start.xy.x(),
                     g.sim_start.xy.y(), g.sim_start.yaw_rad);
    t += "  real against sim (sim: mean +- std [min, max] over its runs; z: the gap in sim stds):\n";
    for (const auto& c : g.comparison)
      t += fmt::format("    {:<27} {:<10} real {:>9.4f}  sim {:>9.4f} +- {:<8.4f} [{:.4f}, {:.4f}]  z {:+.2f}{}\n",
                       c.metric, c.simulation, c.real.mean, c.sim.mean, c.sim.std, c.sim.min, c.sim.max, c.z,
                       c.sim.reached < c.sim.runs || c.real.reached < c.real.runs
                           ? fmt::format("  (reached: real {}/{}, sim {}/{})", c.real.reached, c.real.runs,
                                         c.sim.reached, c.sim.runs)
                           : "");
    if (!g.identified_sims.empty())
      t +=
          fmt::format("  gap before and after identification: mean real-to-sim {:.3f} m nominal, {:.3f} m identified\n",
                      g.spread.mean_real_to_sim_m, g.identified_spread.mean_real_to_sim_m);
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
  WriteComparisonCsv(segments, dir);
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
