#pragma once
// Steering authority: how fast the robot can turn, each way, on what a
// linear low level can command. A linear low level's command enters its
// outputs as a constant offset (its phase and IMU features average out), so
// what a trajectory-generator configuration lets a high level steer is what
// constant PMTG outputs u in [-1, 1]^16 walk, open loop:
//
//   1. every output alone at -1, -0.5, +0.5, +1 (the single levers), and
//      all outputs at 0;
//   2. `random_samples` constant vectors uniform in the cube;
//   3. a local search from the best left and the best right turn found so
//      far (and from their mirror images, Pmtg::MirrorAction): for
//      `refine_rounds` rounds, `refine_batch` perturbations of std
//      `refine_step`, clipped to the cube, keep the best that did not fall.
//
// Each candidate runs `steps` control steps from the reset pose at the
// origin, heading +x; turning rate = unwrapped heading change / time
// (+ left), speed = path length / time. A candidate that falls
// (MinitaurSim::HasFallen) counts for neither way. Deterministic for a seed,
// whatever `threads`.
//
// For a trained low level the same question is answered over its command
// space by the latent sweep (analysis/latent: turning-rate range and the
// shares of commands turning each way).
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "control/pmtg.h"
#include "sim/sim_options.h"

namespace hrlq::steering {

struct AuthorityOptions {
  int steps = 1000;  // the paper's 1000 low-level steps (6 s)
  int random_samples = 64;
  int refine_rounds = 6;
  int refine_batch = 4;
  double refine_step = 0.3;
  uint64_t seed = 1;
  int threads = 1;
  SimOptions sim;
  // Empty if valid; else the option at fault and why.
  std::string Problem() const;
};

struct ConstantOutcome {
  Vec16 u = Vec16::Zero();
  std::string label;  // "zero", "lever intensity=+1", "random 12", "refine left 3.1"
  double turn_rate_radps = 0, speed_mps = 0;
  bool fell = false;
};

struct AuthorityResult {
  std::vector<ConstantOutcome> candidates;  // in evaluation order
  ConstantOutcome zero;                     // all outputs at 0
  ConstantOutcome best_left, best_right;    // the fastest turn each way without a fall
  int fallen = 0;
  // Of the single levers: the fastest turn each way.
  ConstantOutcome lever_left, lever_right;
};

// Throws InputError for invalid options or PMTG settings.
AuthorityResult MeasureAuthority(const PmtgOptions& pmtg, const AuthorityOptions& options);

// Runs one constant output vector (exposed for tests and the bench tool).
ConstantOutcome RunConstant(const PmtgOptions& pmtg, const SimOptions& sim, const Vec16& u, int steps);

// A one-line name of a TG configuration, e.g. "tg_simple decoupled/front_back
// ratio filter1" or "per_leg coupling 1".
std::string ConfigurationName(const PmtgOptions& pmtg);

}  // namespace hrlq::steering
