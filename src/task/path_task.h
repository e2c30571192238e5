#pragma once
// The path-following task of one episode: the paper's reward and termination
// on a shared, immutable Path. A rollout owns one PathTask (or one per
// episode); the Path is shared by all of them.
//
// Reward (the paper, section IV): r(t) = d(x(t-1), goal) - d(x(t), goal),
// d Euclidean, goal the end point of the centreline, x the robot's centre of
// mass projected on the ground. Its sum over an episode telescopes to
// d(x(0), goal) - d(x(T), goal).
//
// Termination, checked after every step in this order (the first that holds
// is the reason):
//   kFell       the simulation says the robot fell (its rule, not ours)
//   kGoal       x within the goal radius of the goal
//   kLeftPath   x outside the allowed region (Path::Inside)
//   kTimeLimit  time_s >= the time limit (to within 1e-9 s)
//   kNoProgress (only with PathTaskOptions::no_progress_s > 0) the largest
//               arc length reached has not grown by no_progress_m in the
//               last no_progress_s seconds: the robot stands, circles or
//               creeps inside the region. Not the paper's rule: a training
//               economy (bench/studies/study_stall.md, "Learning budget"). It never
//               changes the steps an episode shares with the paper's rules,
//               only where it stops, so an episode that reaches the goal
//               under it reaches it under the paper's rules too.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "task/path.h"

namespace hrlq {

enum class Termination { kRunning, kLeftPath, kFell, kGoal, kTimeLimit, kNoProgress };
// "running", "left_path", "fell", "goal", "time_limit", "no_progress".
const char* ToString(Termination t);
// The inverse of ToString; nullopt for any other text.
std::optional<Termination> TerminationFromString(std::string_view s);

struct PathTaskOptions {
  // Goal radius, m (> 0). Unset: the path file's goal_radius_m.
  std::optional<double> goal_radius_m;
  // Episode length, s (> 0). Unset: the path file's time_limit_s. Training
  // may shorten episodes to save time; evaluation should use the file's.
  std::optional<double> time_limit_s;
  // End an episode whose progress along the path (the largest arc length
  // reached inside the region) has not grown by no_progress_m (m, > 0) for
  // no_progress_s seconds (0: never; the paper's rule).
  double no_progress_s = 0;
  double no_progress_m = 0.1;

  bool IsValid(std::string* error) const;
};

// Everything that changes during an episode. Plain data, so that a rollout
// can copy or log it.
struct PathTaskState {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // x at the last step, m
  double goal_distance_m = 0;                          // d(position, goal), m
  PathProjection projection;                           // of position
  bool inside = true;                                  // position in the allowed region
  double start_s_m = 0;                                // arc length of the projection at Reset, m
  double max_s_m = 0;                                  // largest arc length of a projection so far, m
  double episode_return = 0;                           // sum of rewards so far, m
  int64_t steps = 0;                                   // Step calls since Reset
  double time_s = 0;                                   // time of the last step, s
  double progress_mark_s_m = 0;                        // max_s_m when progress was last made, m
  double progress_mark_time_s = 0;                     // and when, s
  Termination termination = Termination::kRunning;
};

// What one step gives the rollout.
struct PathTaskStep {
  double reward = 0;  // m
  bool done = false;
  Termination termination = Termination::kRunning;
};

class PathTask {
 public:
  // Shares `path` (non-null). Starts an episode at the path's start. Throws
  // InputError naming the option if `options` is invalid.
  explicit PathTask(std::shared_ptr<const Path> path, const PathTaskOptions& options = {});

  const Path& path() const { return *path_; }
  double goal_radius_m() const { return goal_radius_m_; }
  double time_limit_s() const { return time_limit_s_; }
  double no_progress_s() const { return no_progress_s_; }
  double no_progress_m() const { return no_progress_m_; }

  // Starts an episode with the robot at xy (m), time 0. xy need not be
  // inside the region (then the first Step ends the episode with kLeftPath).
  void Reset(const Eigen::Vector2d& xy);
  // The robot is at xy (m) at time_s (s since Reset); `fallen` is the
  // simulation's fall rule. Must not be called once done().
  PathTaskStep Step(const Eigen::Vector2d& xy, bool fallen, double time_s);

  const PathTaskState& state() const { return state_; }
  bool done() const { return state_.termination != Termination::kRunning; }
  Termination termination() const { return state_.termination; }
  double episode_return() const { return state_.episode_return; }
  // Fraction of the path completed: the largest arc length reached so far
  // over the path length, in [0, 1].
  double progress() const { return state_.max_s_m / path_->Length(); }
  // Distance travelled along the path, m: the largest arc length reached
  // beyond the arc length at Reset (>= 0).
  double along_path_m() const { return state_.max_s_m - state_.start_s_m; }

 private:
  void Observe(const Eigen::Vector2d& xy);

  std::shared_ptr<const Path> path_;
  double goal_radius_m_;
  double time_limit_s_;
  double no_progress_s_ = 0;
  double no_progress_m_ = 0;
  PathTaskState state_;
};

}  // namespace hrlq
