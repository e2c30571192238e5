#pragma once
// The expert baseline's appendix figures: its low level's tracks for steering
// inputs from -1 to 1 (each held for a whole episode from the origin heading
// +x), and its pre-training learning curve (learning_curves.h).
#include <vector>

#include "control/hierarchical_policy.h"
#include "plot/figure.h"
#include "sim/sim_options.h"

namespace hrlq::figures {

struct SteeringTrack {
  double steering = 0;                  // the held input, [-1, 1]
  std::vector<Eigen::Vector2d> com_xy;  // centre of mass, m
  bool fell = false;
};

// `count` steering inputs evenly over [-1, 1] (>= 2), `steps` low-level steps
// each. Throws InputError("--policy", ...) unless the policy is an expert one.
std::vector<SteeringTrack> RunSteeringTracks(const HierarchicalPolicy& expert, int count, int steps,
                                             const SimOptions& sim, uint64_t seed);

// Blue (-1) through grey (0) to red (+1).
plot::Color SteeringColor(double steering);
plot::Panel SteeringPanel(const std::vector<SteeringTrack>& tracks, const std::string& title);

}  // namespace hrlq::figures
