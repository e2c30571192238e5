#pragma once
// Bitwise comparison of results, for the determinism tests (threads, ranks,
// resume, the overlapped trainer): equal bits, not equal within a tolerance.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstddef>
#include <cstring>

#include "learn/ars.h"

namespace hrlq::testing {

inline bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
inline bool SameBits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) == 0;
}

// Every deterministic field of a report (the wall time excluded).
inline void ExpectSameReport(const IterationReport& a, const IterationReport& b) {
  EXPECT_EQ(a.iteration, b.iteration);
  EXPECT_EQ(a.env_steps, b.env_steps) << a.iteration;
  EXPECT_EQ(a.episodes, b.episodes) << a.iteration;
  EXPECT_EQ(a.eval_env_steps, b.eval_env_steps) << a.iteration;
  EXPECT_TRUE(SameBits(a.perturbed_return_mean, b.perturbed_return_mean)) << a.iteration;
  EXPECT_TRUE(SameBits(a.perturbed_return_max, b.perturbed_return_max)) << a.iteration;
  EXPECT_TRUE(SameBits(a.perturbed_return_min, b.perturbed_return_min)) << a.iteration;
  EXPECT_TRUE(SameBits(a.eval_return, b.eval_return)) << a.iteration;
  EXPECT_TRUE(SameBits(a.eval_progress, b.eval_progress)) << a.iteration;
  EXPECT_TRUE(SameBits(a.eval_success, b.eval_success)) << a.iteration;
  EXPECT_TRUE(SameBits(a.sigma_r, b.sigma_r)) << a.iteration;
  EXPECT_TRUE(SameBits(a.step_norm, b.step_norm)) << a.iteration;
  EXPECT_EQ(a.directions_used, b.directions_used) << a.iteration;
  EXPECT_EQ(a.update_skipped, b.update_skipped) << a.iteration;
}

}  // namespace hrlq::testing
