#include "control/expert_reward.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/random.h"
#include "core/seed_tags.h"

namespace hrlq {
namespace {
// Sub-stream tag of the steering command, so that other draws from the same
// episode seed (noise, initial pose) are independent of it.

double WrapAngle(double a) { return std::remainder(a, 2 * M_PI); }
}  // namespace

bool ExpertRewardOptions::IsValid(std::string* error) const {
  std::string local;
  std::string* e = error ? error : &local;
  if (!std::isfinite(alpha) || alpha < 0) {
    *e = fmt::format("alpha: {} must be finite and >= 0", alpha);
    return false;
  }
  if (!std::isfinite(forward_cap_m) || forward_cap_m <= 0) {
    *e = fmt::format("forward_cap_m: {} must be positive", forward_cap_m);
    return false;
  }
  if (window_steps < 1 || window_steps > kMaxEpisodeSteps) {
    *e = fmt::format("window_steps: {} must be in [1, {}]", window_steps, kMaxEpisodeSteps);
    return false;
  }
  if (!std::isfinite(max_turn_rate_radps) || max_turn_rate_radps <= 0) {
    *e = fmt::format("max_turn_rate_radps: {} must be positive", max_turn_rate_radps);
    return false;
  }
  if (!std::isfinite(control_period_s) || control_period_s <= 0) {
    *e = fmt::format("control_period_s: {} must be positive", control_period_s);
    return false;
  }
  if (episode_steps < 1 || episode_steps > kMaxEpisodeSteps) {
    *e = fmt::format("episode_steps: {} must be in [1, {}]", episode_steps, kMaxEpisodeSteps);
    return false;
  }
  return true;
}

double SampleSteeringCommand(uint64_t episode_seed) {
  Rng rng(DeriveSeed(episode_seed, {seed_tags::kSteeringCommand}));
  return rng.Uniform(-1.0, 1.0);
}

ExpertEpisode MakeExpertEpisode(const ExpertRewardOptions& options, uint64_t episode_seed) {
  return {SampleSteeringCommand(episode_seed), options.episode_steps};
}

double ExpertCommandAt(const ExpertRewardOptions& options, double command, int step) {
  return options.antithetic_command && step >= options.episode_steps / 2 ? -command : command;
}

ExpertSteeringReward::ExpertSteeringReward(const ExpertRewardOptions& options, double command) : options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw FieldError("expert reward options", 0, error);
  SetCommand(command);
  yaw_rate_.assign(options_.window_steps, 0.0);
}

void ExpertSteeringReward::SetCommand(double command) {
  if (!(command >= -1.0 && command <= 1.0))
    throw InputError("expert reward options", 0, "command", fmt::format("{} is not in [-1, 1]", command));
  command_ = command;
}

void ExpertSteeringReward::Reset(double x, double y, double yaw) {
  std::fill(yaw_rate_.begin(), yaw_rate_.end(), 0.0);
  head_ = count_ = 0;
  sum_ = 0;
  x_ = x;
  y_ = y;
  yaw_ = yaw;
}

ExpertRewardTerms ExpertSteeringReward::Step(double x, double y, double yaw) {
  const int w = options_.window_steps;
  yaw_rate_[head_] = WrapAngle(yaw - yaw_) / options_.control_period_s;
  head_ = (head_ + 1) % w;
  count_ = std::min(count_ + 1, w);
  // Summing the window afresh (50 adds) keeps the result a function of the
  // last `w` steps only, bit for bit, whatever came before.
  sum_ = 0;
  for (int i = 0; i < count_; ++i) sum_ += yaw_rate_[(head_ - 1 - i + w) % w];
  const double mean_rate = sum_ / count_;

  ExpertRewardTerms t;
  t.steering = std::clamp(-mean_rate / options_.max_turn_rate_radps, -1.0, 1.0);
  const double l = command_;
  t.r_steer = l > 0 ? std::min(l, t.steering) : l < 0 ? std::min(-l, -t.steering) : -std::abs(t.steering);
  const double forward = (x - x_) * std::cos(yaw_) + (y - y_) * std::sin(yaw_);
  t.r_fw = std::min(options_.forward_cap_m, forward);
  t.reward = t.r_steer + options_.alpha * t.r_fw;
  x_ = x;
  y_ = y;
  yaw_ = yaw;
  return t;
}

}  // namespace hrlq
