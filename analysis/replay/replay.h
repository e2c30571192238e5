#pragma once
// Replay of real runs through the high level, and their comparison with
// simulated runs of the same policy (the paper's hardware validation).
//
// Per real run (a robot log, with or without motion capture):
//  1. the pose track: with a capture, the marker poses solved per frame
//     (marker_pose.h), the clocks and frames aligned (align.h), and each pose
//     mapped to the path frame and the robot's clock; without one, the robot
//     log's own base pose (simulated logs, e.g. `hrl eval --log-proto`);
//     then shifted by the segment's offset (the paper's "virtually moved down
//     the path": runs recorded from the origin, the offset added to the
//     capture's position);
//  2. the high level's decisions, reconstructed: the high level runs when its
//     duration has elapsed (control steps of the policy's period), seeing the
//     latest pose delivered at `high_level_rate_hz` (0: every sample) and
//     `latency_s` old; each decision (latent command, duration) is what the
//     robot received, given the pose stream;
// Per segment, `sim_runs` simulated runs of the same policy from the
// segment's start, each with its own seed of the simulation's sensor noise,
// for the spread; then the metrics. The start is the measured one (the real
// runs' mean pose at the robot's t = 0, the offset included) or, with
// `sim_start: path`, the path's start pose plus the offset. With an
// identified simulation (`identified_sim`, e.g. hrl sysid --sim-out), a
// second set of simulated runs under it: every metric is then reported real
// against both, the gap before and after identification.
//
// Positions compared are the base's (what the capture tracks), projected on
// the path's centreline (task/path.h): lateral deviation, arc length.
#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "control/hierarchical_policy.h"
#include "control/rollout.h"
#include "io/yaml_fields.h"
#include "logs/mocap.h"
#include "logs/robot_log.h"
#include "replay/align.h"
#include "replay/marker_pose.h"
#include "replay/pose_track.h"
#include "sim/sim_options.h"
#include "task/path.h"

namespace hrlq::replay {

struct ReplayOptions {
  // Rate at which capture poses reach the high level, Hz (the paper: far
  // below the 6 ms low level); 0: every sample.
  double high_level_rate_hz = 10;
  double latency_s = 0.05;  // age of the pose the high level sees, s
  int sim_runs = 5;
  uint64_t seed = 0;  // root of the simulated runs' noise seeds
  SimOptions sim;     // of the simulated runs (noise included): the nominal simulation
  // A second simulation (its noise as `sim`'s), e.g. the identified one.
  std::optional<SimOptions> identified_sim;
  enum class SimStart { kMeasured, kPath } sim_start = SimStart::kMeasured;
  // The simulated runs last as long as the longest real run, stopped only by
  // a fall, the goal or leaving the arena: the region widened by this much
  // per side (arena.h; the emulator's default), m.
  double arena_margin_m = 0.3;
  MarkerPoseOptions marker;
  AlignmentOptions align;  // `start` is set from the path

  bool IsValid(std::string* error) const;
};

// Every option a replay file sets, through one visitor (reading, and
// writing the resolved options): the top-level fields and the sections
// `marker:` (MarkerPoseOptions) and `align:` (AlignmentOptions; its start
// is the path's, not a field). The simulation is the command's (--sim).
void VisitReplayOptions(YamlFields& f, ReplayOptions* o);

struct RealRunInput {
  std::string name;
  logs::RobotLog robot;
  std::optional<logs::MocapLog> mocap;
  std::optional<logs::MarkerLayout> layout;  // needed for marker captures
};

struct SegmentInput {
  std::string name;
  Eigen::Vector2d offset_m = Eigen::Vector2d::Zero();
  // Where offset_m was read (replay file, line, field), named by its errors;
  // empty source: "segment <name>".
  std::string source;
  int offset_line = 0;
  std::string offset_field = "offset_m";
  std::optional<double> end_m;  // arc length of the segment's end; unset: the real runs' least reach
  std::vector<RealRunInput> runs;
};

struct RealRun {
  std::string name;
  logs::RobotLog robot;  // as read (motor angles for the figures)
  PoseTrack track;       // path frame (offset applied), robot clock
  bool from_mocap = false;
  std::string synthetic;                   // the capture's SYNTHETIC label; empty for real data
  AlignmentResult alignment;               // when from_mocap
  MarkerPoseSummary markers;               // when from_mocap
  std::vector<HighLevelRecord> decisions;  // reconstructed
};

struct RunMetrics {
  bool simulated = false;
  bool identified = false;  // a simulated run under the identified simulation
  int run = 0;
  double duration_s = 0;
  double along_path_m = 0;  // largest arc length reached minus the start's
  double progress = 0;      // largest arc length reached / path length
  double mean_abs_lateral_m = 0, max_abs_lateral_m = 0;
  double time_to_end_s = NAN;   // first time at the segment's end; NaN if never
  double time_to_goal_s = NAN;  // first time within the path's goal radius; NaN if never
  // Cross-track error (mean_abs_lateral_m) has a heading counterpart: the
  // mean |yaw - the centreline's heading at the projection|, wrapped.
  double mean_abs_heading_error_rad = 0;
  // The high level's decisions (real: reconstructed) and their mean interval.
  int decisions = 0;
  double mean_decision_interval_s = NAN;
  double real_to_sim_m = NAN;  // mean distance to the other kind's runs at equal times
  Eigen::Vector2d final_xy = Eigen::Vector2d::Zero();
};

struct SegmentSpread {
  int real_runs = 0, sim_runs = 0;
  double common_time_s = 0;                                  // the shortest run's duration: positions compared there
  double real_spread_m = NAN, sim_spread_m = NAN;            // RMS distance to the centroid at common_time_s
  double real_lateral_std_m = NAN, sim_lateral_std_m = NAN;  // of the lateral offset at common_time_s
  double mean_real_to_sim_m = NAN;
};

// A metric over some runs: mean, standard deviation (NaN with fewer than 2),
// least and largest over the runs where it is finite (`reached` of `runs`:
// a time that some runs never reach is averaged over those that reach it).
struct MetricMoments {
  double mean = NAN, std = NAN, min = NAN, max = NAN;
  int reached = 0, runs = 0;
};

// One metric real against one simulation's runs; `z` is (real mean - sim
// mean) / sim std, the gap in units of the simulated spread.
struct MetricComparison {
  std::string metric;
  std::string simulation;  // "nominal" or "identified"
  MetricMoments real, sim;
  double z = NAN;
};

struct SegmentResult {
  std::string name;
  Eigen::Vector2d offset_m = Eigen::Vector2d::Zero();
  double end_m = 0;
  Pose2 sim_start;  // where the simulated runs started
  std::vector<RealRun> real;
  std::vector<RolloutResult> sims;             // trajectories recorded
  std::vector<RolloutResult> identified_sims;  // under identified_sim; empty without
  // Real runs first, then the simulated ones, then the identified ones.
  std::vector<RunMetrics> metrics;
  SegmentSpread spread;             // against the nominal simulation
  SegmentSpread identified_spread;  // against the identified one (sim_runs 0 without)
  std::vector<MetricComparison> comparison;
  bool Synthetic() const;  // some real run's capture is labelled SYNTHETIC
};

// Step 1 and 2 for one run. Throws InputError naming the run's files for a
// capture without valid frames in the robot's time span, a marker capture
// without a layout, a log without position and without capture.
RealRun ReconstructRealRun(const HierarchicalPolicy& policy, const Path& path, const RealRunInput& input,
                           const Eigen::Vector2d& offset_m, const ReplayOptions& options,
                           const std::string& segment_name);

// The high level's decisions over [0, end_s] given a pose track (in the path
// file's coordinates), each pose handed over as a rollout does (PolicyView:
// the pose, or for a path-frame policy its frame on `path`).
std::vector<HighLevelRecord> ReconstructDecisions(const HierarchicalPolicy& policy, const Path& path,
                                                  const PoseTrack& track, double end_s, double rate_hz,
                                                  double latency_s);

SegmentResult ReplaySegment(const HierarchicalPolicy& policy, std::shared_ptr<const Path> path,
                            const SegmentInput& segment, int segment_index, const ReplayOptions& options);

// Writes alignment.yaml, decisions.csv, real_trajectories.csv,
// sim_trajectories.csv, metrics.csv, spread.csv, summary.txt into `dir`
// (each atomically; documented in analysis/replay/README.md).
void WriteReplay(const std::vector<SegmentResult>& segments, const Path& path, int command_dim,
                 const std::filesystem::path& dir);

// A replay file (YAML; README): policy, path, options and segments. Relative
// file names are relative to the replay file.
struct ReplayFile {
  std::filesystem::path policy, path;
  ReplayOptions options;
  std::vector<SegmentInput> segments;
};
ReplayFile ReadReplayFile(const std::filesystem::path& file, const SimOptions& sim);

}  // namespace hrlq::replay
