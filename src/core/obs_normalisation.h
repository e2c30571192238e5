#pragma once
// Observation normalisation handed to a rollout (ARS V2): the policy computes
// (o - mean) / std elementwise. All normalised inputs of a policy are
// concatenated in one vector of Problem::ObsStatsDim() entries. For V1 the
// problem gets mean 0 and std 1. Here, below both, because the policies
// (control) apply it and the search (learn) estimates it.
#include <Eigen/Core>

namespace hrlq {

struct ObsNormalisation {
  Eigen::VectorXd mean;  // ObsStatsDim()
  Eigen::VectorXd std;   // ObsStatsDim(), > 0
};

}  // namespace hrlq
