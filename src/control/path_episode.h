#pragma once
// A path episode stepped by its caller, one low-level step at a time: what
// the Python environments (python/) run. The simulation, the path task and a
// PMTG, with the PMTG's 16 inputs (a low level's outputs) given at each step.
// The step is RunPathEpisode's (control/rollout.h): PMTG, simulation, task,
// in that order, so that a flat policy acting through it (FlatLowLevelOutputs)
// drives the trajectory `hrl eval` records, bit for bit.
//
// Observation (kObsDim = 16, the flat policy's raw inputs, in
// HierarchicalPolicy's order): base x, y (world, m; or the path frame's
// lateral offset and arc length under HighLevelInput::kPathFrame), cos and
// sin of yaw (or of the heading error), the PMTG's 8 phase values, the 4 IMU
// values (roll, pitch, roll rate, pitch rate; delayed and noisy as the
// simulation's sensors).
#include <Eigen/Core>
#include <cstdint>
#include <memory>

#include "control/hierarchical_policy.h"
#include "control/pmtg.h"
#include "sim/minitaur_sim.h"
#include "sim/sim_options.h"
#include "task/path.h"
#include "task/path_task.h"

namespace hrlq {

struct PathEpisodeOptions {
  SimOptions sim;
  PmtgOptions pmtg;  // its control_period_s is set from sim
  PathTaskOptions task;
  HighLevelInput input = HighLevelInput::kPose;
};

struct PathEpisodeStep {
  double reward = 0;        // m along the path (the task's reward)
  bool terminated = false;  // goal, fall, left the path, no progress
  bool truncated = false;   // the time limit
  Termination termination = Termination::kRunning;
};

class PathEpisode {
 public:
  static constexpr int kObsDim = 16;
  static constexpr int kActionDim = kPmtgActionDim;

  // Throws InputError naming the field of `options` at fault.
  PathEpisode(std::shared_ptr<const Path> path, const PathEpisodeOptions& options);

  // Starts an episode at the path's start with sensor-noise seed `noise_seed`.
  void Reset(uint64_t noise_seed, Eigen::Ref<Eigen::VectorXd> obs);
  // One low-level step; `obs` receives the next observation. Must not be
  // called once the episode is over (done()).
  PathEpisodeStep Step(const Eigen::Ref<const Vec16>& action, Eigen::Ref<Eigen::VectorXd> obs);

  bool done() const { return task_->done(); }
  double progress() const { return task_->termination() == Termination::kGoal ? 1.0 : task_->progress(); }
  double episode_return() const { return task_->episode_return(); }
  double along_path_m() const { return task_->along_path_m(); }
  Termination termination() const { return task_->termination(); }
  bool fell() const { return sim_->HasFallen(); }
  double time_s() const { return sim_->time_s(); }
  int64_t steps() const { return steps_; }
  Eigen::Vector3d base_position() const { return sim_->TrueBase().position; }
  Eigen::Vector3d base_rpy() const { return sim_->TrueRollPitchYaw(); }
  const Path& path() const { return *path_; }
  const PathEpisodeOptions& options() const { return options_; }

 private:
  void Observe(Eigen::Ref<Eigen::VectorXd> obs) const;

  std::shared_ptr<const Path> path_;
  PathEpisodeOptions options_;
  Pmtg pmtg_;
  PmtgState pmtg_state_;
  std::unique_ptr<MinitaurSim> sim_;
  std::unique_ptr<PathTask> task_;
  int64_t steps_ = 0;
};

// The path task at the high-level step, over a policy's low level (latent or
// expert; its high level is the caller's): an action is the high level's k + 1
// raw outputs, the command (k values, each clipped to [-1, 1]) and the
// duration output (DurationFromOutput onto [min_duration_steps,
// max_duration_steps]), exactly what HierarchicalPolicy::Decide makes of its
// own outputs; the step runs the low level (and its PMTG) for that many
// low-level steps, or until the episode ends. So a policy's high level acting
// through it (HighLevelOutputs) drives the trajectory `hrl eval` records.
// Observation (4): the high level's raw inputs, x, y, cos and sin of yaw (or
// the path frame under the policy's high_level_input).
struct HighLevelStep {
  double reward = 0;  // summed over the low-level steps
  bool terminated = false, truncated = false;
  Termination termination = Termination::kRunning;
  int low_level_steps = 0;  // run in this step
};

class HighLevelEpisode {
 public:
  static constexpr int kObsDim = kHighLevelObsDim;

  // Throws InputError if the policy has no high level or its PMTG's period
  // differs from the simulation's.
  HighLevelEpisode(std::shared_ptr<const Path> path, const HierarchicalPolicy& policy, const SimOptions& sim,
                   const PathTaskOptions& task);
  int action_dim() const { return policy_.spec().CommandDim() + 1; }

  void Reset(uint64_t noise_seed, Eigen::Ref<Eigen::VectorXd> obs);
  HighLevelStep Step(const Eigen::Ref<const Eigen::VectorXd>& action, Eigen::Ref<Eigen::VectorXd> obs);

  bool done() const { return task_->done(); }
  double progress() const { return task_->termination() == Termination::kGoal ? 1.0 : task_->progress(); }
  double episode_return() const { return task_->episode_return(); }
  double along_path_m() const { return task_->along_path_m(); }
  Termination termination() const { return task_->termination(); }
  bool fell() const { return sim_->HasFallen(); }
  double time_s() const { return sim_->time_s(); }
  int64_t steps() const { return steps_; }
  Eigen::Vector3d base_position() const { return sim_->TrueBase().position; }
  Eigen::Vector3d base_rpy() const { return sim_->TrueRollPitchYaw(); }
  const HierarchicalPolicy& policy() const { return policy_; }

 private:
  PolicyObservation View() const;
  void Observe(Eigen::Ref<Eigen::VectorXd> obs) const;

  std::shared_ptr<const Path> path_;
  HierarchicalPolicy policy_;
  std::unique_ptr<MinitaurSim> sim_;
  std::unique_ptr<PathTask> task_;
  PolicyState state_;
  int64_t steps_ = 0;
};

// A policy's k + 1 raw high-level outputs for a HighLevelEpisode observation,
// normalised with `norm`, as HierarchicalPolicy::Decide computes them.
Eigen::VectorXd HighLevelOutputs(const HierarchicalPolicy& policy, const ObsNormalisation& norm,
                                 const Eigen::Ref<const Eigen::VectorXd>& obs);

// A flat policy's 16 outputs (the PMTG's inputs) for a PathEpisode
// observation: normalised with `norm` and through its low level, as
// HierarchicalPolicy::Act computes them. Throws InputError if the policy is
// not flat.
Vec16 FlatLowLevelOutputs(const HierarchicalPolicy& policy, const ObsNormalisation& norm,
                          const Eigen::Ref<const Eigen::VectorXd>& obs);

}  // namespace hrlq
