#pragma once
// The paper's high level over an ideal steering low level, as an ARS problem:
// how hard a path is for the policy class itself, apart from any gait.
//
// The high level is the hierarchical policies' (control/hierarchical_policy.h):
// linear, no bias, over the normalised o_h = [x, y, cos yaw, sin yaw] (or
// the path frame's four numbers, UnicycleOptions::input) (ARS V2
// normalises it from the perturbed episodes), outputs a steering command
// clip(y_0, -1, 1) (-1 far left, +1 far right, as the expert's) and a
// duration DurationFromOutput(y_1, 100, 700) low-level steps, decided when
// the previous duration runs out. The "low level" is a unicycle: it moves at
// speed_mps along its heading and turns at -command * max_turn_rate_radps,
// integrated at the control period (6 ms). The task is the path task
// (task/path_task.h) as a rollout runs it: the same reward, termination,
// goal, time limit and no-progress rule. So an ARS run on this problem asks
// how many updates the paper's high level needs on a path when its low level
// steers both ways at once, at a fixed speed, with no transients and no
// falls: a lower bound on what a learnt low level makes possible.
//
// Parameters: 8, row-major (2 outputs x 4 inputs). Deterministic: the
// episode seed is unused (no noise).
#include <memory>

#include "control/hierarchical_policy.h"
#include "learn/ars.h"
#include "learn/executor.h"
#include "learn/problem.h"
#include "task/path.h"
#include "task/path_task.h"

namespace hrlq {

struct UnicycleOptions {
  double speed_mps = 0.3;            // (0, 10]
  double max_turn_rate_radps = 0.2;  // turn rate at command +-1, (0, 10]
  double control_period_s = 0.006;   // integration step and duration unit, s
  int min_duration_steps = 100;      // the paper's [100, 700]
  int max_duration_steps = 700;
  PathTaskOptions task;  // e.g. the no-progress rule
  // What the high level observes, as the robot's policies
  // (control/hierarchical_policy.h): kPose is the paper's o_h, [x, y, cos
  // yaw, sin yaw] in the world; kPathFrame (not the paper's) the same four
  // numbers in the path's frame. A linear map of the path frame is a feedback
  // on the offset and the heading error plus a schedule along the path; a
  // linear map of the pose can be one only while the path heads roughly one
  // way.
  HighLevelInput input = HighLevelInput::kPose;

  bool IsValid(std::string* error) const;
};

struct UnicycleEpisode {
  EpisodeOutcome outcome;
  int decisions = 0;
  Termination termination = Termination::kRunning;
};

class UnicycleProblem : public Problem {
 public:
  // Throws InputError naming the option if `options` is invalid.
  UnicycleProblem(std::shared_ptr<const Path> path, UnicycleOptions options);

  static constexpr int kInputs = 4, kOutputs = 2;
  int Dim() const override { return kInputs * kOutputs; }
  int ObsStatsDim() const override { return kInputs; }
  EpisodeOutcome Evaluate(const Eigen::VectorXd& params, const ObsNormalisation& norm, uint64_t episode_seed,
                          bool collect_obs_stats) const override;
  // The same episode with its decisions and termination.
  UnicycleEpisode Run(const Eigen::VectorXd& params, const ObsNormalisation& norm, bool collect_obs_stats) const;

 private:
  std::shared_ptr<const Path> path_;
  UnicycleOptions options_;
  HierarchicalPolicy high_level_;  // an expert policy: its high level decides, its low level is unused
};

// ARS on the problem from zero weights until the first evaluation that
// reaches the goal (the rule of steps_to_success) or max_iterations.
struct UnicycleTraining {
  int64_t goal_iteration = -1;  // 1-based; -1: never
  int64_t goal_env_steps = -1;  // training env steps until then; -1: never
  int64_t iterations = 0;
  double best_progress = 0;  // over the evaluations
};
UnicycleTraining TrainUnicycle(const UnicycleProblem& problem, const ArsOptions& ars, int64_t max_iterations,
                               Executor& executor);

}  // namespace hrlq
