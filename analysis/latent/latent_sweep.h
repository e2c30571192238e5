#pragma once
// The latent-space sweep (the paper's latent-space figure and its claim 3:
// steering behaviours emerge in the latent space). The low level of a latent
// policy runs alone under fixed latent commands from the reset pose for the
// paper's 1000 low-level steps (6 s), from several start headings (open-loop
// walking is chaotic; the headings average that out; the low level is
// yaw-invariant, so every heading should give the same motion in its own
// frame), and we measure where the robot went, in the start frame.
//
// Commands:
//   k = 2:  a grid x grid lattice of the whole square [-1, 1]^2;
//   k > 2:  a grid x grid lattice of the slice through axes (i, j), the other
//           latents at 0, and `cube_samples` uniform samples of the whole cube
//           [-1, 1]^k (and, with `corners`, its vertices). The cube samples are placed in the plane by their
//           projection on the two principal directions of displacement: the
//           right singular vectors of the least-squares linear map from latent
//           to displacement (the two latent directions that move the robot
//           most), so that the cube's arrow field reads like the square's.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "control/hierarchical_policy.h"
#include "sim/sim_options.h"

namespace hrlq::latent {

// Bounds of the sweep's size flags, checked before anything is allocated. A
// kept track point takes 16 bytes in memory and about 40 in tracks.csv (built
// in memory before it is written): at most kMaxSweepTrackPoints, 560 MB.
inline constexpr int kMaxSweepSteps = 100000;    // 100 s of low-level steps per episode
inline constexpr int kMaxSweepSamples = 100000;  // random commands over the cube
inline constexpr int64_t kMaxSweepTrackPoints = 10000000;

struct SweepOptions {
  int grid = 9;                   // points per axis of the lattice (>= 2)
  int steps = 1000;               // low-level steps per episode (the paper's 1000)
  std::array<int, 2> axes{0, 1};  // the slice's axes (k > 2), distinct, < k
  int starts = 4;                 // start headings per command, evenly spaced over 2 pi
  int cube_samples = 64;          // k > 2: random commands over the whole cube (0: none)
  // k > 2: also the cube's 2^k vertices (k <= 10), after the random samples.
  // A linear low level's outputs are extreme there, and a high level's
  // clipped commands often sit there: with 16 random samples alone, a path-1
  // low level's tightest-to-loosest curvature read 0.39-0.48 1/m; with its
  // vertices and 200 samples 0.15-0.53.
  bool corners = false;
  uint64_t seed = 0;                   // cube samples and sensor noise
  int threads = 1;                     // episodes in parallel; results do not depend on it
  int trajectory_every = 10;           // keep every n-th step of the trajectories
  double turn_threshold_radps = 0.05;  // |turning rate| below it: straight
  SimOptions sim;                      // default simulation
  // Empty if valid; else the flag at fault and the problem, one line.
  std::string Problem(int latent_dim) const;
};

enum class SweepSet { kSlice, kCube };
const char* ToString(SweepSet s);

// One command's outcome, averaged over the start headings.
struct SweepPoint {
  SweepSet set = SweepSet::kSlice;
  Eigen::VectorXd latent;         // the command (k)
  double u = 0, v = 0;            // its place in the figure: slice coordinates, or cube projection
  double forward_m = 0;           // displacement of the centre of mass in the start frame: ahead
  double left_m = 0;              //   and to the left, m
  double heading_change_rad = 0;  // yaw change (unwrapped), rad, + left
  double path_length_m = 0;       // distance walked along the track, m
  double mean_speed_mps = 0;      // path length / duration
  double turning_rate_radps = 0;  // heading change / duration, + left
  double fell_fraction = 0;       // share of the start headings that fell
  // Heading change / path length, 1/m, + left: the curvature of the track,
  // to set beside a path's turn demand (task/turn_demand.h).
  double curvature_per_m = 0;
  // Per start heading, the track in the start frame (forward, left), m,
  // every trajectory_every steps.
  std::vector<std::vector<Eigen::Vector2d>> tracks;
};

// Claim 3 as numbers, over the commands that did not fall (fell_fraction
// < 0.5) of one set.
struct SweepSummary {
  SweepSet set = SweepSet::kSlice;
  int commands = 0, fallen = 0;
  double turning_rate_min_radps = 0, turning_rate_max_radps = 0;
  double speed_min_mps = 0, speed_max_mps = 0;
  double curvature_min_per_m = 0, curvature_max_per_m = 0;     // + left
  double share_left = 0, share_right = 0, share_straight = 0;  // of all commands (falls count as neither)
  // The principal directions (cube only): k-vectors, and the share of the
  // displacement variance the linear map explains.
  Eigen::VectorXd direction_1, direction_2;
  double linear_r2 = 0;
};

struct SweepResult {
  int latent_dim = 0;
  int steps = 0;         // low-level steps per episode
  double episode_s = 0;  // their duration, s (steps x the control period)
  std::array<int, 2> axes{0, 1};
  std::vector<SweepPoint> points;  // slice first, then cube
  std::vector<SweepSummary> summaries;
};

// Throws InputError("--policy", ...) for a non-latent policy, (flag, ...) for
// bad options (an axis past k).
SweepResult RunLatentSweep(const HierarchicalPolicy& policy, const SweepOptions& options);

SweepSummary Summarise(const std::vector<SweepPoint>& points, SweepSet set, double turn_threshold_radps);

// sweep.csv: set, index, u, v, latent_0..k-1, forward_m, left_m,
// heading_change_rad, path_length_m, mean_speed_mps, turning_rate_radps,
// fell_fraction, curvature_per_m. tracks.csv: index, start, sample, forward_m, left_m.
// summary.csv: one row per set (columns as SweepSummary).
std::string SweepCsv(const SweepResult& r);
std::string TracksCsv(const SweepResult& r);
std::string SummaryCsv(const SweepResult& r);
std::string SummaryText(const SweepResult& r);

}  // namespace hrlq::latent
