#pragma once
// The expert baseline's low-level pre-training reward (paper, Appendix) and
// its episode setup. The low level (PolicyMethod::kExpert) gets a steering
// command l in [-1, 1], -1 far left, +1 far right, fixed for the episode, and
// per low-level step t the reward
//
//   theta(t)   = clip(-mean yaw rate over the last `window_steps` steps
//                      / max_turn_rate_radps, -1, 1)
//                (the average steering: yaw grows counter-clockwise, i.e. to
//                the left, hence the minus so that right turns are positive;
//                over the steps available while fewer than window_steps have
//                been taken)
//   r_steer(t) = min(|l|, sign(l) theta(t))     for l != 0,
//                -|theta(t)|                    for l == 0
//                (the paper's min(l, theta) for l > 0, mirrored for l < 0 so
//                that a left command rewards left turns in the same way; l = 0
//                rewards going straight)
//   r_fw(t)    = min(forward_cap_m, (p(t) - p(t-1)) . (cos yaw(t-1), sin yaw(t-1)))
//                (displacement along the heading the robot had at the start
//                of the step; moving backwards is not capped)
//   r(t)       = r_steer(t) + alpha r_fw(t)
//
// The yaw rate of a step is the wrapped yaw difference over the control
// period, so crossing +-pi does not produce a spike.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace hrlq {

// Bound of episode_steps and window_steps: 10^6 steps are 100 minutes of
// simulation at 6 ms; more is a typo, and the window's buffer is allocated.
inline constexpr int kMaxEpisodeSteps = 1000000;

struct ExpertRewardOptions {
  // Weight of the forward term. With the defaults the capped forward term is
  // worth alpha * forward_cap_m = 0.24 per step against the steering term's
  // maximum of |l|: larger favours speed over turning. Tuned by pre-training
  // 0.8 M env steps (the expert study, bench/studies/study_expert.md): at alpha = 200 (forward worth 0.6) the
  // low level learnt to walk but hardly to steer; at 30 it turned but barely
  // walked; at 80 it turns left and right on command.
  double alpha = 80.0;
  // Cap on the forward displacement per step, m (0.003 m per 6 ms = 0.5 m/s,
  // above the default gait's 0.35 m/s), so that speed cannot buy everything.
  double forward_cap_m = 0.003;
  // Averaging window of the steering angle, low-level steps (paper: 50).
  int window_steps = 50;
  // Yaw rate that counts as full steering (theta = +-1), rad/s.
  // 0.6 rad/s: a radius of about 0.6 m at the default trot's 0.35 m/s, about
  // the tightest turn a linear PMTG policy reaches.
  double max_turn_rate_radps = 0.6;
  // Low-level control period, s (for the yaw rate).
  double control_period_s = 0.006;
  // Length of a pre-training episode, low-level steps (6 s at 6 ms).
  int episode_steps = 1000;
  // false (the paper): one command l for the whole episode. true: l for the
  // first half of the episode and -l for the second (antithetic commands), so
  // that every episode, and so both returns of every ARS direction, ask for
  // the same turn both ways. With one command per episode a direction's
  // return mostly says which way its episode asked to turn, and a seed can
  // settle on one turning direction (bench/studies/study_expert.md, "A fair expert
  // baseline"). The reward is the same formula; the steering window carries
  // over the switch, so the first window_steps steps after it also reward
  // turning around quickly.
  bool antithetic_command = false;

  bool IsValid(std::string* error) const;
};

// The options' one field list for readers and writers of configs (a training
// config's `expert` section). control_period_s is not a field: it is the
// simulation's control period, set by whoever builds the options.
template <class Fields>
void VisitExpertRewardOptions(Fields& f, ExpertRewardOptions* e) {
  f.Field("alpha", &e->alpha);
  f.Field("forward_cap_m", &e->forward_cap_m);
  f.Field("window_steps", &e->window_steps);
  f.Field("max_turn_rate_radps", &e->max_turn_rate_radps);
  f.Field("episode_steps", &e->episode_steps);
  f.Field("antithetic_command", &e->antithetic_command);
}

// The command l of a pre-training episode: uniform in [-1, 1), drawn from the
// episode seed alone (core/random.h), so the same seed gives the same l.
double SampleSteeringCommand(uint64_t episode_seed);

struct ExpertEpisode {
  double command = 0;  // l, [-1, 1]
  int episode_steps = 0;
};
ExpertEpisode MakeExpertEpisode(const ExpertRewardOptions& options, uint64_t episode_seed);

struct ExpertRewardTerms {
  double steering = 0;  // theta(t), [-1, 1]
  double r_steer = 0;
  double r_fw = 0;    // m
  double reward = 0;  // r_steer + alpha r_fw
};

// The command of a pre-training episode at low-level step `step` (0-based):
// `command`, negated from step episode_steps / 2 on under antithetic_command.
double ExpertCommandAt(const ExpertRewardOptions& options, double command, int step);

// Per-episode reward state: a ring buffer of yaw rates and the last pose.
class ExpertSteeringReward {
 public:
  // Throws InputError("expert reward options", 0, field, ...) on invalid options.
  ExpertSteeringReward(const ExpertRewardOptions& options, double command);

  // Starts an episode at the robot's pose.
  void Reset(double x_m, double y_m, double yaw_rad);
  // After each low-level step, with the pose reached.
  ExpertRewardTerms Step(double x_m, double y_m, double yaw_rad);
  // A new command from the next step on (antithetic_command); the window of
  // yaw rates and the pose carry over. Throws InputError outside [-1, 1].
  void SetCommand(double command);

  double command() const { return command_; }
  const ExpertRewardOptions& options() const { return options_; }

 private:
  ExpertRewardOptions options_;
  double command_;
  std::vector<double> yaw_rate_;  // ring buffer, window_steps
  int head_ = 0, count_ = 0;
  double sum_ = 0;  // recomputed from the buffer each step: no drift
  double x_ = 0, y_ = 0, yaw_ = 0;
};

}  // namespace hrlq
