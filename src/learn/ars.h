#pragma once
// Augmented Random Search (Mania, Guy, Recht 2018), the optimiser of the
// paper's flat and hierarchical linear policies.
//
// One iteration j from parameters theta and normaliser stats (mean, std):
//   1. Draw N directions delta_k ~ N(0, I), k = 0..N-1, from (seed, j, k);
//      frozen coordinates (Problem::FreeMask() == 0) get zero.
//   2. Run 2N episodes, theta + nu delta_k and theta - nu delta_k, with the
//      normalisation frozen for the whole iteration.
//   3. Keep the b directions with the largest max(r+_k, r-_k) (V1-t / V2-t;
//      all N otherwise), sigma_R = std of those 2b returns, and step
//        theta += step_size / (b sigma_R) * sum_k (r+_k - r-_k) delta_k.
//   4. V2: merge the observations of all 2N perturbed episodes into the
//      normaliser (direction order, + before -).
//   5. Evaluate the new theta (no noise) for `eval_episodes` episodes.
//
// Everything random derives from ArsOptions::seed, the iteration index and
// the direction / episode index (DeriveSeed), so no RNG state is carried:
// an iteration is a pure function of (options, problem, ArsState), and a run
// resumed from a saved ArsState continues bit for bit. The executor
// (learn/executor.h) only decides where and in which order the episodes run.
//
// Overlap. Step 5 of iteration i and steps 1-2 of iteration i + 1 need the
// same things: theta_{i+1} and the normalisation of the statistics after
// step 4 of iteration i. TrainArs (learn/trainer.h) therefore runs them as
// one executor batch, the evaluation episodes of i first, then the 2N
// perturbed episodes of i + 1, so that no core waits for a lone evaluation
// episode. Nothing else changes: each episode is the same function of the
// same job, the update of i + 1 is applied only after iteration i has been
// reported (its callback and checkpoint see the state after i), a budget is
// checked before the episodes of i + 1 are launched (so the last
// iteration's evaluation runs alone, and the stopping iteration is the
// same), a callback that stops training discards the episodes of i + 1,
// and a failing episode re-runs the batch as two, so errors and divergence
// surface in the iteration and order RunArsIteration has them.
//
//   ArsState state = InitialArsState(problem);
//   ThreadExecutor exec(4);
//   for (int i = 0; i < 100; ++i) {
//     IterationReport r = RunArsIteration(options, problem, exec, &state);
//     ...
//   }
// or, with budgets, checkpoints and resume, see learn/trainer.h.
//
// Where this differs from the reference implementation (modestyachts/ARS):
//  - Directions are N(0, I) drawn from DeriveSeed(seed, iteration, k), not
//    slices of a 250M-entry shared noise table at indices from a stateful
//    RNG: no table in memory, no RNG state in checkpoints, the same on every
//    rank. (The paper says "uniformly on a sphere"; ARS, reference and here
//    use Gaussian directions.)
//  - Top-b keeps exactly b directions, ties to the lower index; the
//    reference's percentile threshold (>=) may keep more on ties.
//  - sigma_R is the population std of the 2b returns used (as np.std); if it
//    is 0 or not finite the step is skipped (the reference would divide by 0).
//  - Normaliser: sample std (n - 1) as the reference, but std < kObsStdFloor
//    becomes 1 (reference: infinity, i.e. the input is zeroed), no 1e-8 is
//    added to the std, and with fewer than 2 samples the std is 1. It is
//    updated from all 2N perturbed episodes (not only the top b, never the
//    evaluation episodes), merged per episode in a fixed order, and takes
//    effect from the next iteration, as in the reference.
//  - Both members of an antithetic pair share an episode seed by default
//    (pair_shares_episode_seed); reference workers draw a fresh reset each.
//  - The current policy is evaluated after every iteration (eval_episodes);
//    the reference evaluates 100 rollouts every 10 iterations.
//  - No reward `shift` (the reference's survival-bonus offset): the problem
//    defines its reward. Rollout length is the problem's business too.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/running_stats.h"
#include "learn/executor.h"
#include "learn/problem.h"

namespace hrlq {

// V1: raw observations (the problem gets mean 0, std 1). V2: observations
// normalised by the running mean and std of every state the perturbed
// episodes have visited.
enum class ArsVersion { kV1, kV2 };
std::string_view ToString(ArsVersion v);  // "V1", "V2"
std::optional<ArsVersion> ArsVersionFromString(std::string_view s);

// Bound of num_directions and eval_episodes: each direction holds two
// parameter vectors and two episodes in memory; 10^4 is far past the paper's
// settings and fails with a named field instead of std::bad_alloc.
inline constexpr int kMaxArsDirections = 10000;
// Bounds of alpha and nu in a file or a flag (TrainingConfig::IsValid, hrl
// path unicycle): the project uses 0.005-0.05; far beyond, a step's norm
// overflows. (ArsOptions::IsValid takes any finite positive value.)
inline constexpr double kMaxArsStepSize = 100;
inline constexpr double kMaxArsNoiseStd = 100;

struct ArsOptions {
  ArsVersion version = ArsVersion::kV2;
  // V1-t / V2-t: update from the top_directions best directions only. Off:
  // all num_directions are used (b = N).
  bool use_top_directions = true;
  // alpha. Larger is faster but noisier; the step is scale-free in the
  // returns (divided by sigma_R) but not in the parameters.
  double step_size = 0.02;
  // nu, the exploration noise: parameters are perturbed by nu * delta,
  // delta ~ N(0, I). Too small drowns the signal in episode noise; too large
  // measures a blurred objective.
  double noise_std = 0.03;
  // N: directions per iteration; an iteration costs 2N episodes.
  int num_directions = 16;
  // b <= N: directions used by the update when use_top_directions is on.
  int top_directions = 8;
  // Root of all randomness of a run (directions and episode seeds).
  uint64_t seed = 1;
  // Episodes of the updated, unperturbed policy after each iteration, for the
  // learning curve (their steps are counted apart from training). 0: none.
  int eval_episodes = 1;
  // true: both members of an antithetic pair run on the same episode seed
  // (same initial state and disturbances), so r+ - r- measures the direction
  // and not the episode luck. false: independent seeds (as the reference
  // implementation, whose workers draw a fresh environment reset each time).
  bool pair_shares_episode_seed = true;

  // b as used by the update.
  int UsedDirections() const { return use_top_directions ? top_directions : num_directions; }
  // On failure `error` names the field, its value and the constraint,
  // e.g. "top_directions: must be in [1, num_directions = 8], got 9".
  bool IsValid(std::string* error) const;
};

// Both versions with their names (for readers of configs and checkpoints).
const std::vector<std::pair<std::string, ArsVersion>>& ArsVersionNames();

// The options' one field list, for every reader and writer: a training
// config's `ars` section (YAML, io/yaml_fields.h) and a checkpoint's
// `options` (JSON, io/json_fields.h). A visitor has Field(key, T*) for each
// field type and Enum(key, E*, names).
template <class Fields>
void VisitArsOptions(Fields& f, ArsOptions* a) {
  f.Enum("version", &a->version, ArsVersionNames());
  f.Field("use_top_directions", &a->use_top_directions);
  f.Field("step_size", &a->step_size);
  f.Field("noise_std", &a->noise_std);
  f.Field("num_directions", &a->num_directions);
  f.Field("top_directions", &a->top_directions);
  f.Field("seed", &a->seed);
  f.Field("eval_episodes", &a->eval_episodes);
  f.Field("pair_shares_episode_seed", &a->pair_shares_episode_seed);
}

// Everything that changes during training; with the options and the problem
// it determines the rest of the run.
struct ArsState {
  Eigen::VectorXd params;  // theta, Problem::Dim()
  // Observations seen by all perturbed episodes so far (V2; stays empty for
  // V1), Problem::ObsStatsDim(). The normalisation is computed from it.
  RunningStats obs_stats;
  int64_t iteration = 0;       // completed iterations
  int64_t env_steps = 0;       // environment steps of the perturbed (training) episodes
  int64_t episodes = 0;        // perturbed episodes
  int64_t eval_env_steps = 0;  // steps of the evaluation episodes
  int64_t eval_episodes = 0;   // evaluation episodes
};

// theta = initial_params (e.g. a transferred low-level plus a fresh
// high-level) or zeros (the reference's start), empty statistics.
ArsState InitialArsState(const Problem& problem);
ArsState InitialArsState(const Problem& problem, const Eigen::VectorXd& initial_params);
// Throws InputError(source, ...) unless `state` has the problem's sizes
// (a checkpoint of another problem, say).
void CheckArsStateFits(const ArsState& state, const Problem& problem, const std::string& source);

// Std below this counts as no variance: that coordinate is only centred
// (std 1), instead of being blown up. (The reference sets such a std to
// infinity, i.e. zeroes the input; centring a constant gives ~0 too.)
inline constexpr double kObsStdFloor = 1e-7;
// V1: mean 0, std 1. V2: mean and sample std of `stats` (std 1 where there
// are fewer than 2 samples or std < kObsStdFloor).
ObsNormalisation NormalisationFor(ArsVersion version, const RunningStats& stats, int dim);

// Direction k of iteration `iteration`: N(0, I) of free_mask.size() entries,
// zero where free_mask == 0. The free entries do not depend on the mask.
Eigen::VectorXd ArsDirection(uint64_t seed, int64_t iteration, int k, const Eigen::VectorXd& free_mask);
// Episode seeds: the pair of direction k (sign +1 or -1), and evaluation
// episode k, of iteration `iteration`.
uint64_t ArsPairEpisodeSeed(const ArsOptions& options, int64_t iteration, int k, int sign);
uint64_t ArsEvalEpisodeSeed(const ArsOptions& options, int64_t iteration, int k);

// The b directions with the largest max(r_plus[k], r_minus[k]), in
// increasing index order. Ties go to the lower index (so exactly b are
// chosen; the reference's percentile rule may keep more on ties); a NaN
// return ranks lowest.
std::vector<int> SelectTopDirections(const std::vector<double>& r_plus, const std::vector<double>& r_minus, int b);

struct ArsStep {
  Eigen::VectorXd step;   // to add to theta (zero on frozen coordinates)
  std::vector<int> used;  // directions used, increasing
  double sigma_r = 0;     // population std of the 2b returns used
  bool skipped = false;   // sigma_R was 0 or not finite: no step taken
};
// The update rule (step 3 above), a pure function.
ArsStep ComputeArsStep(const std::vector<Eigen::VectorXd>& deltas, const std::vector<double>& r_plus,
                       const std::vector<double>& r_minus, int b, double step_size);

// What one iteration did; a row of the learning curve.
struct IterationReport {
  int64_t iteration = 0;             // iterations completed, this one included (1-based)
  int64_t env_steps = 0;             // training env steps so far, this iteration included
  int64_t episodes = 0;              // training episodes so far
  int64_t eval_env_steps = 0;        // evaluation env steps so far
  double wall_s = 0;                 // wall time of this iteration (not deterministic)
  double perturbed_return_mean = 0;  // over the 2N perturbed episodes
  double perturbed_return_max = 0;
  double perturbed_return_min = 0;
  // Means over the evaluation episodes of the updated policy (NaN if
  // eval_episodes = 0): return, Problem-reported progress, success fraction.
  double eval_return = 0;
  double eval_progress = 0;
  double eval_success = 0;
  double sigma_r = 0;           // std of the returns used by the update
  double step_norm = 0;         // |theta_new - theta_old|
  int directions_used = 0;      // b
  bool update_skipped = false;  // sigma_R was 0 or not finite

  // One human-readable line for progress output, e.g. "iter 12  steps 19200
  // eval -27.31  perturbed -30.2 [-41.5, -26.9]  sigma_R 3.1  |step| 0.042  0.01 s".
  std::string ProgressLine() const;
  // A CSV row with this header (core/csv.h), names with units.
  static std::vector<std::string> CsvHeader();
  std::vector<double> CsvRow() const;
};

// Thrown by RunArsIteration in the iteration where training diverges: a
// perturbed or evaluation return, or a parameter after the update, is not
// finite. `iteration` is that iteration (1-based, as in progress.csv);
// `likely_field` the option most likely at fault (ars.step_size, ars.noise_std).
class ArsDiverged : public std::runtime_error {
 public:
  ArsDiverged(int64_t at_iteration, std::string field, const std::string& what)
      : std::runtime_error(what), iteration(at_iteration), likely_field(std::move(field)) {}
  int64_t iteration;
  std::string likely_field;
};

// Runs iteration state->iteration (0-based) and advances *state: steps 1-5
// in two executor batches, the perturbed episodes and then the evaluation.
// Collective under MPI: every rank calls it with the same arguments.
IterationReport RunArsIteration(const ArsOptions& options, const Problem& problem, Executor& executor, ArsState* state);

// The parts of RunArsIteration, for a driver that runs the episodes of an
// iteration's evaluation and of the next iteration's perturbations in one
// batch (TrainArs). RunArsIteration is exactly
//   ArsPerturbation p = ArsPerturbedJobs(o, problem, *state);
//   IterationReport r = ApplyArsPerturbed(o, problem, p, exec.Run(problem, p.norm, p.jobs), state);
//   ApplyArsEvaluation(o, exec.Run(problem, ArsNormalisation(o, problem, *state),
//                                  ArsEvaluationJobs(o, *state)), &r, state);

// Step 1: the directions of iteration state.iteration and the 2N perturbed
// jobs (job 2k is theta + nu delta_k, job 2k + 1 is theta - nu delta_k)
// under the iteration's frozen normalisation.
struct ArsPerturbation {
  int64_t iteration = 0;  // 0-based
  std::vector<Eigen::VectorXd> deltas;
  std::vector<EpisodeJob> jobs;
  ObsNormalisation norm;
};
ArsPerturbation ArsPerturbedJobs(const ArsOptions& options, const Problem& problem, const ArsState& state);
// The normalisation the episodes run under, given the state: that of the
// perturbed episodes of iteration state.iteration and of the evaluation of
// iteration state.iteration - 1 (the same statistics).
ObsNormalisation ArsNormalisation(const ArsOptions& options, const Problem& problem, const ArsState& state);
// Steps 3-4 from the outcomes of `perturbation.jobs` (in job order): the
// update, the normaliser, ++state->iteration. Throws ArsDiverged (a return or
// a parameter not finite). The report's eval_* fields are NaN.
IterationReport ApplyArsPerturbed(const ArsOptions& options, const Problem& problem,
                                  const ArsPerturbation& perturbation, const std::vector<EpisodeOutcome>& outcomes,
                                  ArsState* state);
// Step 5: the evaluation jobs of the iteration just completed
// (state.iteration - 1, parameters state.params); empty if eval_episodes = 0.
std::vector<EpisodeJob> ArsEvaluationJobs(const ArsOptions& options, const ArsState& state);
// Their outcomes into the report of that iteration and the state's counts.
// Throws ArsDiverged (a return not finite) naming that iteration.
void ApplyArsEvaluation(const ArsOptions& options, const std::vector<EpisodeOutcome>& outcomes, IterationReport* report,
                        ArsState* state);

}  // namespace hrlq
