#pragma once
// Problems with known answers, for testing ARS
// (src/learn/ars.h) without the robot simulation.
//
//  - QuadraticProblem: return -|A (theta - theta*)|^2, optimum theta*; no
//    observations (V1 and V2 behave alike).
//  - LqrProblem: a discrete linear system under a linear state-feedback
//    policy u = W (s - mean) / std, return -sum_t (s'Qs + u'Ru) over T steps
//    from a seeded random initial state. Observations are the states, so ARS
//    V2's normaliser is exercised. The optimal stationary gain (discrete
//    algebraic Riccati equation) and exact expected returns are available for
//    comparison.
#include <Eigen/Core>
#include <cstdint>

#include "learn/problem.h"

namespace hrlq {

class QuadraticProblem : public Problem {
 public:
  // a: k x dim, optimum: dim. free_mask: dim entries of 0 (frozen) or 1 (free);
  // empty = all free. return_noise_std > 0 adds N(0, s^2) noise to the return,
  // drawn from the episode seed (exercises seed handling); 0 = deterministic.
  QuadraticProblem(Eigen::MatrixXd a, Eigen::VectorXd optimum, Eigen::VectorXd free_mask = {},
                   double return_noise_std = 0.0);
  // A random well-conditioned instance: A = I + 0.3 G / sqrt(dim) (G standard
  // normal; singular values about 0.6 to 1.4),
  // theta* standard normal; from `seed`.
  static QuadraticProblem Random(int dim, uint64_t seed);

  int Dim() const override { return static_cast<int>(optimum_.size()); }
  int ObsStatsDim() const override { return 0; }
  Eigen::VectorXd FreeMask() const override { return free_mask_; }
  // One "step" per episode. progress = 1 / (1 + |A (theta - theta*)|^2) in
  // (0, 1]; success = progress > 1 - 1e-6.
  EpisodeOutcome Evaluate(const Eigen::VectorXd& params, const ObsNormalisation& norm, uint64_t episode_seed,
                          bool collect_obs_stats) const override;

  // The noise-free return.
  double Value(const Eigen::VectorXd& params) const;
  const Eigen::VectorXd& optimum() const { return optimum_; }
  const Eigen::MatrixXd& a() const { return a_; }

 private:
  Eigen::MatrixXd a_;
  Eigen::VectorXd optimum_;
  Eigen::VectorXd free_mask_;
  double return_noise_std_;
};

struct LqrSystem {
  Eigen::MatrixXd a;             // n x n, state transition
  Eigen::MatrixXd b;             // n x m, input matrix
  Eigen::MatrixXd q;             // n x n, state cost, symmetric >= 0
  Eigen::MatrixXd r;             // m x m, input cost, symmetric > 0
  Eigen::VectorXd initial_mean;  // n, mean of s_0
  Eigen::VectorXd initial_std;   // n, per-coordinate std of s_0 (independent normals)
  int horizon_steps = 100;       // T

  int n() const { return static_cast<int>(a.rows()); }
  int m() const { return static_cast<int>(b.cols()); }

  // `axes` independent double integrators (position, velocity per axis, force
  // input), step dt_s, Q = I, R = r_weight I, velocity damping
  // dv/dt = u - damping_per_s v. s_0: position ~ N(0, 1) m, velocity
  // ~ N(0, 0.3^2) m/s, so the two observation scales differ.
  static LqrSystem DoubleIntegrator(int axes = 1, double dt_s = 0.1, double r_weight = 0.1, int horizon_steps = 100,
                                    double damping_per_s = 0.0);
};

// Parameters: W (m x n) row-major, theta[i * n + j] = W(i, j), then, with
// `with_bias`, an input offset c (m); the policy is
// u = W ((s - mean) ./ std) + c with the normalisation ARS hands over.
// Why the offset: V2's running mean is never exactly zero (it remembers the
// early, badly controlled episodes), and a policy without offset then cannot
// express u = -K s; it pays a permanent bias of the order of -K mean.
class LqrProblem : public Problem {
 public:
  explicit LqrProblem(LqrSystem system, bool with_bias = false);

  int Dim() const override { return sys_.m() * sys_.n() + (with_bias_ ? sys_.m() : 0); }
  int ObsStatsDim() const override { return sys_.n(); }
  // T steps; observations s_0 .. s_{T-1}; progress and success unused (0).
  EpisodeOutcome Evaluate(const Eigen::VectorXd& params, const ObsNormalisation& norm, uint64_t episode_seed,
                          bool collect_obs_stats) const override;

  const LqrSystem& system() const { return sys_; }
  // The stationary optimal gain K (m x n, u = -K s) and cost-to-go P (n x n)
  // of the infinite-horizon problem, by iterating the Riccati recursion to a
  // fixed point.
  Eigen::MatrixXd RiccatiGain() const;
  Eigen::MatrixXd RiccatiCost() const;
  // The expected return over T steps of the affine policy u = G s + c (from
  // the Gaussian s_0): propagates the state mean and covariance exactly.
  double ExpectedReturn(const Eigen::MatrixXd& g, const Eigen::VectorXd& c) const;
  // The expected return of parameters theta under a normalisation (exact).
  double ExpectedReturn(const Eigen::VectorXd& params, const ObsNormalisation& norm) const;
  // The best expected return of any policy over T steps (time-varying
  // finite-horizon Riccati solution): an upper bound for every policy.
  double OptimalFiniteHorizonReturn() const;

 private:
  void RiccatiSolve(Eigen::MatrixXd* k, Eigen::MatrixXd* p) const;
  // u = G s + c of parameters under a normalisation.
  void AffinePolicy(const Eigen::VectorXd& params, const ObsNormalisation& norm, Eigen::MatrixXd* g,
                    Eigen::VectorXd* c) const;
  LqrSystem sys_;
  bool with_bias_;
};

// Episodes of uneven length, as in locomotion (where an episode ends when
// the robot leaves the path): LqrProblem's system, policy and return, but an
// episode ends early, after the step where a position (even state
// coordinate) leaves [-bound, bound]. progress = steps / T, success = all T
// steps. Failures can be planted by episode seed, to test where they surface.
class UnevenLqrProblem : public LqrProblem {
 public:
  UnevenLqrProblem(LqrSystem system, bool with_bias, double bound);
  EpisodeOutcome Evaluate(const Eigen::VectorXd& params, const ObsNormalisation& norm, uint64_t episode_seed,
                          bool collect_obs_stats) const override;
  // The episode of this seed returns NaN.
  uint64_t nan_seed = ~uint64_t{0};
  // The episode of this seed throws std::runtime_error("episode <seed> failed").
  uint64_t throw_seed = ~uint64_t{0};

 private:
  double bound_;
};

}  // namespace hrlq
