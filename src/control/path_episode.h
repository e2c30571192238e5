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
  PmtgOptions pmtg;  // its control_period_s is the sim's
  PathTaskOptions task;
  HighLevelInput input = HighLevelInput::kPose;
};

// What a step of either episode reports.
struct PathEpisodeStep {
  double reward = 0;        // m along the path (the task's reward), summed over the step
  bool terminated = false;  // goal, fall, left the path, no progress
  bool truncated = false;   // the time limit
  Termination termination = Termination::kRunning;
  int low_level_steps = 0;  // simulated in this step
};

// The simulation and the path task that both episodes step: reset at the
// path's start, one low-level step of motor angles (RunPathEpisode's
// simulation-then-task order), the state the caller reads.
class PathTaskEpisode {
 public:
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
  double control_period_s() const { return sim_->options().control_period_s; }

 protected:
  // Throws InputError naming the sim's field at fault.
  PathTaskEpisode(std::shared_ptr<const Path> path, const SimOptions& sim, const PathTaskOptions& task);
  void ResetTask(uint64_t noise_seed);
  // One low-level step: the reward; *r gets the step counted and the ending.
  double StepTask(const Vec8& motor_angles);
  void Finish(PathEpisodeStep* r) const;
  // The robot as a policy of `view`'s high_level_input sees it.
  PolicyObservation View(const PolicySpec& view) const;
  const MinitaurSim& sim() const { return *sim_; }

 private:
  std::shared_ptr<const Path> path_;
  std::unique_ptr<MinitaurSim> sim_;
  std::unique_ptr<PathTask> task_;
  int64_t steps_ = 0;
};

class PathEpisode : public PathTaskEpisode {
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

 private:
  void Observe(Eigen::Ref<Eigen::VectorXd> obs) const;

  PolicySpec view_;  // what the observation's pose is (high_level_input)
  Pmtg pmtg_;
  PmtgState pmtg_state_;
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
class HighLevelEpisode : public PathTaskEpisode {
 public:
  static constexpr int kObsDim = kHighLevelObsDim;

  // Throws InputError if the policy has no high level or its PMTG's period
  // differs from the simulation's.
  HighLevelEpisode(std::shared_ptr<const Path> path, const HierarchicalPolicy& policy, const SimOptions& sim,
                   const PathTaskOptions& task);
  int action_dim() const { return policy_.spec().CommandDim() + 1; }
  const HierarchicalPolicy& policy() const { return policy_; }

  void Reset(uint64_t noise_seed, Eigen::Ref<Eigen::VectorXd> obs);
  PathEpisodeStep Step(const Eigen::Ref<const Eigen::VectorXd>& action, Eigen::Ref<Eigen::VectorXd> obs);

 private:
  void Observe(Eigen::Ref<Eigen::VectorXd> obs) const;

  HierarchicalPolicy policy_;
  PolicyState state_;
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
