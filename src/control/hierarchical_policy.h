#pragma once
// The paper's three policies behind one interface that a rollout (Algorithm 1)
// drives, all on the same PMTG (control/pmtg.h) and linear levels
// (control/linear_policy.h):
//
//  latent  high level: o_h (4) -> latent command l in [-1, 1]^k and duration d
//          low level:  [TG phases (8), IMU (4), l (k)] -> 16 PMTG outputs
//  expert  as latent with k = 1: the command is a steering value in [-1, 1]
//          (-1 far left, +1 far right), the low level pre-trained with the
//          expert reward (control/expert_reward.h)
//  flat    one level: [o_h (4), TG phases (8), IMU (4)] -> 16 PMTG outputs;
//          no high level, no command. Stored as "low_level" (it outputs the
//          low-level action).
//
// Observation layouts (all sizes fixed by the method and k):
//   o_h, high level (4):  x_m, y_m, cos(yaw), sin(yaw)   (world frame, m),
//                         the paper's; or, with high_level_input kPathFrame
//                         (not the paper's, a declared variant), the same
//                         four numbers in the path's frame: lateral offset
//                         (m, + left), arc length (m), cos and sin of the
//                         heading error (task/path.h, PathFramePose). The
//                         flat policy's first four inputs follow the same
//                         setting. The policy reads PolicyObservation's pose
//                         fields either way; the rollout fills them
//                         (control/rollout.h, PolicyView).
//   TG phases (8):        sin phi_0, cos phi_0, ..., sin phi_3, cos phi_3
//   IMU (4):              roll, pitch (rad), roll rate, pitch rate (rad/s),
//                         as RobotObservation::Imu()
//   high-level outputs:   [command (k or 1), duration (1)]
//   low-level outputs:    [residuals (8): swing, extension of leg 0, ...,
//                          TG parameters (8): frequency legs 0..3,
//                          intensity legs 0..3]   (see pmtg.h)
// Only the high level sees the position and heading; only the low level sees
// the IMU and the TG phases.
//
// Commands and duration: command = clip(y, -1, 1) elementwise; duration_steps
// = round(min + (clip(y_d, -1, 1) + 1) / 2 * (max - min)) with round half
// away from zero, so with [100, 700]: -1 -> 100, 0 -> 400, 1 -> 700.
//
// Normalisation (ARS V2). Every method normalises the same 16 raw values, in
// the ObsStatsDim() = 16 layout [o_h (4), TG phases (8), IMU (4)]: entries
// 0..3 feed the high level (flat: its inputs 0..3), entries 4..15 the low
// level's first 12 inputs (flat: inputs 4..15). Commands are not normalised.
// RawObservation() builds that vector; a rollout that collects statistics
// pushes it at every low-level step (the pose part too, whether or not the
// high level decides at that step).
//
// Parameters: one flat vector, blocks in this order (layout()):
//   "high_level.weights" (row-major, HighLevelOutputs x HighLevelInputs),
//   "high_level.bias" (if enabled), "low_level.weights", "low_level.bias".
// The flat policy has only the low_level blocks.
//
// Threads: a HierarchicalPolicy is immutable during rollouts and may be shared;
// everything that changes (TG phases, current command, countdown, this
// rollout's normalisation, scratch buffers) lives in PolicyState, one per
// rollout.
//
// A rollout (Algorithm 1):
//   PolicyState s = policy.NewState(norm);            // or policy.normalisation()
//   sim.Reset();
//   while (!done) {
//     PolicyObservation o = {x, y, yaw, sim.Observe().Imu()};
//     if (collect) stats.Push(policy.RawObservation(o, s));
//     PolicyStep step = policy.Step(o, &s);          // decides when d == 0
//     sim.Step(step.action.motor_angles());
//     ... reward, termination ...
//   }
// Pre-training the expert's low level, or probing a latent (the paper's
// Fig. 6), skips the high level: SetCommand(&s, l) once, then Act() per step.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "control/linear_policy.h"
#include "control/pmtg.h"
#include "core/obs_normalisation.h"

namespace hrlq {

enum class PolicyMethod { kFlat, kExpert, kLatent };

// What o_h is (see above): the world pose (the paper's) or the path frame.
enum class HighLevelInput { kPose, kPathFrame };
const char* HighLevelInputName(HighLevelInput i);  // "pose", "path"
const std::vector<std::pair<std::string, HighLevelInput>>& HighLevelInputNames();

const char* MethodName(PolicyMethod m);  // "flat", "expert", "latent"
// Every method with its name, in that order (for readers of configs).
const std::vector<std::pair<std::string, PolicyMethod>>& MethodNames();
std::optional<PolicyMethod> ParseMethod(const std::string& name);

inline constexpr int kHighLevelObsDim = 4;  // x, y, cos yaw, sin yaw
inline constexpr int kImuDim = 4;
inline constexpr int kObsStatsDim = kHighLevelObsDim + kPmtgStateDim + kImuDim;  // 16
inline constexpr int kMaxLatentDim = 16;

// The high level's command (latent l, or the expert's steering value).
using LatentCommand = Eigen::VectorXd;

// Clips to [-1, 1] and rescales linearly to [min_steps, max_steps], rounding
// half away from zero. NaN counts as 0 (the middle).
int DurationFromOutput(double y, int min_steps, int max_steps);

struct PolicySpec {
  PolicyMethod method = PolicyMethod::kLatent;
  // Latent dimension k, 1..16 (latent only; the paper's best: 4). Expert
  // commands are 1-D, flat policies have none.
  int latent_dim = 4;
  // Range of the high level's duration d, low-level steps (paper: [100, 700],
  // 0.6 s to 4.2 s at 6 ms).
  int min_duration_steps = 100;
  int max_duration_steps = 700;
  // A bias per level. ARS's linear policies have none: with normalised inputs
  // a bias is the only way to shift an output's mean, at the cost of more
  // parameters and a non-zero-mean search start.
  bool high_level_bias = false;
  bool low_level_bias = false;
  // Expert only, not the paper's (a declared variant): a low level that is
  // mirror-symmetric by construction. The robot is built left and right
  // alike (nearly: the simulated model is not exactly mirror-symmetric,
  // bench/studies/study_mirror.md, "A mirror-symmetric expert low level"), so a steering
  // policy should turn right at +l as it turns left at -l; an unconstrained
  // linear low level can settle on one turning direction for some seeds
  // (bench/studies/study_expert.md, "A fair expert baseline"). With this set the
  // low level acts as the average of its linear map and the mirror image of
  // that map:
  //   u(o, l) = 1/2 [ f(o, l) + M_a f(M_o o, -l) ],  f = W normalise(.) (+ b),
  // where M_o swaps the left and right legs' TG phases (leg 0 <-> 2,
  // 1 <-> 3) and negates roll and roll rate, and M_a swaps the left and right
  // legs' residuals and TG parameters. Then u(M_o o, -l) = M_a u(o, l)
  // exactly: the command's sign says which way to turn, whatever the weights.
  // The policy is still linear in its parameters (a linear map of W); ARS
  // searches W, of which only the symmetric part acts. A low level brings the
  // setting with it when it is transferred.
  bool low_level_mirror = false;
  // o_h (flat: its first four inputs): the world pose or the path frame.
  // Only what the rollout hands the policy depends on it, not the shapes.
  HighLevelInput high_level_input = HighLevelInput::kPose;
  PmtgOptions pmtg;

  bool IsValid(std::string* error) const;

  bool HasHighLevel() const { return method != PolicyMethod::kFlat; }
  int CommandDim() const;                                 // k, 1, 0
  int HighLevelInputs() const;                            // 4, 4, 0
  int HighLevelOutputs() const;                           // k + 1, 2, 0
  int LowLevelInputs() const;                             // 12 + k, 13, 16
  int LowLevelOutputs() const { return kPmtgActionDim; }  // 16
  // Normalised inputs of each level (their first inputs).
  int HighLevelNormalisedInputs() const { return HasHighLevel() ? kHighLevelObsDim : 0; }
  int LowLevelNormalisedInputs() const { return HasHighLevel() ? 12 : kObsStatsDim; }
  int ObsStatsDim() const { return kObsStatsDim; }
};

// What a rollout hands the policy at each low-level step.
struct PolicyObservation {
  // Position and heading of the robot in the world (ground truth or motion
  // capture): what the high level (or the flat policy) sees. Under
  // HighLevelInput::kPathFrame, the same pose in the path's frame: lateral
  // offset, arc length, heading error (PolicyView fills them).
  double x_m = 0, y_m = 0, yaw_rad = 0;
  // On-board IMU: roll, pitch (rad), roll rate, pitch rate (rad/s).
  Eigen::Vector4d imu = Eigen::Vector4d::Zero();
};

struct HighLevelDecision {
  LatentCommand command;   // CommandDim(), each in [-1, 1]
  int duration_steps = 0;  // [min_duration_steps, max_duration_steps]
};

struct LowLevelAction {
  Vec16 outputs = Vec16::Zero();                                  // the low level's raw outputs (before clipping)
  PmtgOutput pmtg;                                                // TG parameters, leg poses, motor angles
  const Vec8& motor_angles() const { return pmtg.motor_angles; }  // rad, motor convention
};

struct PolicyStep {
  bool decided = false;        // the high level ran at this step
  HighLevelDecision decision;  // valid when decided
  LowLevelAction action;
};

// Per-rollout state.
struct PolicyState {
  PmtgState pmtg;
  LatentCommand command;  // current command (CommandDim()); zero after reset
  int steps_left = 0;     // low-level steps until the next decision (d)
  int64_t steps = 0;      // low-level steps taken since reset
  ObsNormalisation norm;  // this rollout's normalisation (ObsStatsDim())
  // Scratch, so that a step does not allocate.
  Eigen::VectorXd high_z, high_y, low_z, low_y;
  Eigen::VectorXd mirror_z, mirror_y;  // the mirrored branch (low_level_mirror)
};

// One level: a linear policy and the statistics that normalise its inputs.
struct PolicyLevel {
  LinearPolicy linear;
  // Of the level's normalised inputs: ARS V2 running mean and std and the
  // number of samples behind them. Mean 0, std 1, count 0: unnormalised.
  Eigen::VectorXd obs_mean, obs_std;
  int64_t obs_count = 0;
};

class HierarchicalPolicy {
 public:
  // Zero weights, mean 0, std 1. Throws InputError(source, 0, field, ...) if
  // the spec is invalid.
  explicit HierarchicalPolicy(const PolicySpec& spec, const std::string& source = "policy spec");

  const PolicySpec& spec() const { return spec_; }
  PolicyMethod method() const { return spec_.method; }
  bool HasHighLevel() const { return spec_.HasHighLevel(); }
  const Pmtg& pmtg() const { return pmtg_; }
  const PolicyLevel& high_level() const;  // requires HasHighLevel()
  const PolicyLevel& low_level() const { return low_; }
  // Replace a level (e.g. a transferred low level); shapes must match the spec.
  void SetHighLevel(const PolicyLevel& level);
  void SetLowLevel(const PolicyLevel& level);

  // --- Parameters (see the layout above) ---
  const ParameterLayout& layout() const { return layout_; }
  int NumParameters() const { return layout_.size(); }
  Eigen::VectorXd GetParameters() const;
  void SetParameters(const Eigen::Ref<const Eigen::VectorXd>& params);
  HierarchicalPolicy WithParameters(const Eigen::Ref<const Eigen::VectorXd>& params) const;

  // --- Normalisation ---
  int ObsStatsDim() const { return kObsStatsDim; }
  // Blocks of the 16-entry statistics vector: "high_level" (0, 4) and
  // "low_level" (4, 12); flat: "low_level" (0, 16).
  const ParameterLayout& normalisation_layout() const { return norm_layout_; }
  // The stored statistics (from a policy file) concatenated in that layout.
  ObsNormalisation normalisation() const;
  // Splits into the levels; `count` is stored with each. Aborts on a wrong
  // size or a std that is not finite and > 0.
  void SetNormalisation(const ObsNormalisation& norm, int64_t count);

  // --- Rollout ---
  // A fresh state: TG phases at the gait offsets, command zero, decision due.
  PolicyState NewState(const ObsNormalisation& norm) const;
  PolicyState NewState() const { return NewState(normalisation()); }  // stored statistics
  void Reset(PolicyState* state) const;                               // keeps the state's normalisation
  // The 16 raw values that normalisation applies to, now (see above).
  Eigen::VectorXd RawObservation(const PolicyObservation& o, const PolicyState& s) const;
  void RawObservation(const PolicyObservation& o, const PolicyState& s, Eigen::Ref<Eigen::VectorXd> out) const;

  // Algorithm 1, one iteration: if the high level is due (steps_left <= 0) it
  // decides (o_h only); then the low level acts; then d decreases.
  PolicyStep Step(const PolicyObservation& o, PolicyState* s) const;
  // The high level alone: reads only the pose of `o`; sets s->command and
  // s->steps_left. Requires HasHighLevel().
  HighLevelDecision Decide(const PolicyObservation& o, PolicyState* s) const;
  // The low level alone with the state's current command: reads the IMU and
  // the TG phases (and, for flat only, the pose), advances the TGs. Does not
  // touch steps_left.
  LowLevelAction Act(const PolicyObservation& o, PolicyState* s) const;
  // Sets the command directly (clipped to [-1, 1]), for pre-training and probes.
  void SetCommand(PolicyState* s, const Eigen::Ref<const Eigen::VectorXd>& command) const;

 private:
  void BuildLayouts();
  void CheckState(const PolicyState& s) const;

  PolicySpec spec_;
  Pmtg pmtg_;
  PolicyLevel high_, low_;
  ParameterLayout layout_;
  ParameterLayout norm_layout_;
};

}  // namespace hrlq
