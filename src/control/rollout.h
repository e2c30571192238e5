#pragma once
// Episodes: the paper's Algorithm 1 on the path task for all three methods
// (flat, expert, latent), and the expert's low-level pre-training episode
// (steering reward, no path). One function per kind of episode serves every
// caller: evaluation (`hrl eval`), training (ARS problems), analysis tools.
//
// Per low-level step of a path episode:
//   o = {base x, y, yaw (ground truth, as motion capture gives the robot),
//        IMU (on-board, delayed and noisy as the simulation's sensors)}
//       (under HighLevelInput::kPathFrame the pose in the path's frame: PolicyView)
//   [statistics: push the 16 raw values the policy normalises]
//   step = policy.Step(o)      -- the high level decides when d reaches 0
//   sim.Step(step motor angles)
//   r = task.Step(centre of mass (x, y), fallen, t)
// The episode ends when the task says so (left the path, fell, goal, time).
#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "control/expert_reward.h"
#include "control/hierarchical_policy.h"
#include "core/running_stats.h"
#include "sim/minitaur_sim.h"
#include "task/path_task.h"

namespace hrlq {

struct RolloutOptions {
  PathTaskOptions task;            // goal radius and time limit overrides
  bool collect_obs_stats = false;  // fill RolloutResult::obs_stats (ARS V2)
  bool record_trajectory = false;  // fill RolloutResult::trajectory
  uint64_t noise_seed = 0;         // sensor noise of this episode
};

// One row per low-level step, plus the state at t = 0 (step 0).
struct TrajectorySample {
  int64_t step = 0;
  double t_s = 0;
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  // base link origin, world, m
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();   // true roll, pitch, yaw, rad
  Eigen::Vector2d com = Eigen::Vector2d::Zero();   // centre of mass (x, y), m: the task's position
  Eigen::Vector4d imu = Eigen::Vector4d::Zero();   // what the low level saw
  Eigen::VectorXd command;                         // command held during the step (k, 1 or 0)
  bool decided = false;                            // the high level decided at this step
  int duration_steps = 0;                          // its duration, when decided
  Vec8 motor_command = Vec8::Zero();               // motor angles sent, rad, motor convention
  // True motor state after the step (what a robot log records), motor convention.
  Vec8 motor_angle = Vec8::Zero();     // rad
  Vec8 motor_velocity = Vec8::Zero();  // rad/s
  Vec8 motor_torque = Vec8::Zero();    // applied, N m
  // True joint angles after the step (joint convention, motor order), rad:
  // with the base pose, what a replay needs (World::SetPose) to place every link.
  Vec8 motor_joint = Vec8::Zero();
  Vec8 knee_joint = Vec8::Zero();
  double reward = 0;          // m
  double episode_return = 0;  // m
  double progress = 0;        // fraction of the path, [0, 1]
};

struct HighLevelRecord {
  int64_t step = 0;  // low-level step at which the high level ran
  double t_s = 0;
  // The robot's base pose then, world frame: what it saw, or under
  // HighLevelInput::kPathFrame the pose whose path frame it saw.
  double x_m = 0, y_m = 0, yaw_rad = 0;
  Eigen::VectorXd command;
  int duration_steps = 0;
};

struct RolloutResult {
  double episode_return = 0;  // sum of rewards, m
  int64_t steps = 0;          // low-level steps
  double duration_s = 0;
  Termination termination = Termination::kRunning;
  bool reached_goal = false;
  double progress = 0;                       // fraction of the path completed, [0, 1]
  double along_path_m = 0;                   // distance travelled along the path, m
  std::vector<HighLevelRecord> decisions;    // every high-level decision
  RunningStats obs_stats;                    // when collect_obs_stats
  std::vector<TrajectorySample> trajectory;  // when record_trajectory
};

// What a policy is handed of a robot at world pose (xy, yaw) with IMU `imu`:
// the pose itself (the paper's o_h), or under spec.high_level_input
// kPathFrame the pose's path frame on `path` (Path::PathFrameOf: lateral
// offset, arc length, heading error in x_m, y_m, yaw_rad). Every caller that
// feeds a policy a pose on a path goes through it (rollouts, replays).
PolicyObservation PolicyView(const PolicySpec& spec, const Path& path, const Eigen::Vector2d& xy, double yaw_rad,
                             const Eigen::Vector4d& imu = Eigen::Vector4d::Zero());

// InputError (pmtg.control_period_s) unless the policy's PMTG runs at the
// simulation's control period; every episode checks it.
void CheckControlPeriod(const HierarchicalPolicy& policy, const MinitaurSim& sim);

// Runs one path episode. `sim` is reset to the path's start pose. Checks that
// the policy's PMTG period equals the simulation's control period.
RolloutResult RunPathEpisode(const HierarchicalPolicy& policy, const ObsNormalisation& norm,
                             std::shared_ptr<const Path> path, MinitaurSim& sim, const RolloutOptions& options);

struct ExpertEpisodeResult {
  double episode_return = 0;
  int64_t steps = 0;
  bool fell = false;
  double command = 0;
  double mean_steering = 0;  // mean theta over the episode
  double forward_m = 0;      // sum of the forward term's displacement
  RunningStats obs_stats;
  std::vector<TrajectorySample> trajectory;
};

// The expert's low-level pre-training episode: a fixed steering command for
// the whole episode (under options.antithetic_command, its negation for the
// second half: ExpertCommandAt), reward of control/expert_reward.h, start at
// the origin; ends after options.episode_steps or when the robot falls.
// `command` of the result is the first half's.
ExpertEpisodeResult RunExpertEpisode(const HierarchicalPolicy& policy, const ObsNormalisation& norm, MinitaurSim& sim,
                                     const ExpertRewardOptions& options, double command, bool collect_obs_stats,
                                     bool record_trajectory, uint64_t noise_seed);

// The low level alone under a command held fixed for the whole episode
// (latent or steering; the high level never runs): the probe behind the
// latent-space sweep. Starts at (x, y, yaw), runs `steps` low-level steps or
// until the robot falls; always records the trajectory.
struct FixedCommandEpisode {
  int64_t steps = 0;
  bool fell = false;
  std::vector<TrajectorySample> trajectory;  // state at t = 0 first
};
FixedCommandEpisode RunFixedCommandEpisode(const HierarchicalPolicy& policy, const ObsNormalisation& norm,
                                           MinitaurSim& sim, const Eigen::Ref<const Eigen::VectorXd>& command,
                                           int steps, const Pose2& start, uint64_t noise_seed);

// Trajectory CSV (documented in results/README.md): step, t, x, y, z, roll,
// pitch, yaw, com_x, com_y, imu_roll, imu_pitch, imu_roll_rate,
// imu_pitch_rate, cmd_0 .. cmd_{k-1}, decided, duration_steps,
// motor_cmd_0 .. motor_cmd_7, reward, return, progress, motor_joint_0 .. 7,
// knee_joint_0 .. 7 (the last 16 added for replays; readers of older files
// see has_joint_angles false).
void WriteTrajectoryCsv(const std::vector<TrajectorySample>& trajectory, int command_dim, std::ostream& out);

// A trajectory CSV read back: the samples and the command dimension (the
// number of cmd_<i> columns, which must run 0 .. k-1 without gaps).
struct TrajectoryCsv {
  std::string source;  // file name, for messages
  int command_dim = 0;
  bool has_joint_angles = false;  // motor_joint_* and knee_joint_* present (else zero)
  std::vector<TrajectorySample> samples;
  // The rows where the high level decided.
  std::vector<const TrajectorySample*> Decisions() const;
};

// Reads what WriteTrajectoryCsv writes (through core/csv.h), bit-exact.
// Every column the writer writes is required (except the cmd_<i>, of which
// there may be none); other columns are ignored, so that files with more
// columns stay readable. Throws InputError naming the file and the missing
// column, the line of a bad cell, or "no rows".
TrajectoryCsv ReadTrajectoryCsv(const std::filesystem::path& path);
TrajectoryCsv ParseTrajectoryCsv(const std::string& text, const std::string& source);

}  // namespace hrlq
