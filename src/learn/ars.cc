#include "learn/ars.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/error.h"
#include "core/random.h"
#include "core/seed_tags.h"

namespace hrlq {

namespace {
// Sub-stream tags for DeriveSeed(seed, {tag, iteration, index, ...}).
using seed_tags::kArsDirection, seed_tags::kArsPairEpisode, seed_tags::kArsEvalEpisode;
}  // namespace

std::string_view ToString(ArsVersion v) { return v == ArsVersion::kV1 ? "V1" : "V2"; }

const std::vector<std::pair<std::string, ArsVersion>>& ArsVersionNames() {
  static const std::vector<std::pair<std::string, ArsVersion>> names = {{"V1", ArsVersion::kV1},
                                                                        {"V2", ArsVersion::kV2}};
  return names;
}

std::optional<ArsVersion> ArsVersionFromString(std::string_view s) {
  if (s == "V1" || s == "v1") return ArsVersion::kV1;
  if (s == "V2" || s == "v2") return ArsVersion::kV2;
  return std::nullopt;
}

bool ArsOptions::IsValid(std::string* error) const {
  auto fail = [&](std::string msg) {
    if (error) *error = std::move(msg);
    return false;
  };
  if (version != ArsVersion::kV1 && version != ArsVersion::kV2)
    return fail(fmt::format("version: must be V1 or V2, got {}", static_cast<int>(version)));
  if (!(std::isfinite(step_size) && step_size > 0))
    return fail(fmt::format("step_size: must be finite and > 0, got {}", step_size));
  if (!(std::isfinite(noise_std) && noise_std > 0))
    return fail(fmt::format("noise_std: must be finite and > 0, got {}", noise_std));
  if (num_directions < 1 || num_directions > kMaxArsDirections)
    return fail(fmt::format("num_directions: must be in [1, {}], got {}", kMaxArsDirections, num_directions));
  if (use_top_directions && (top_directions < 1 || top_directions > num_directions))
    return fail(
        fmt::format("top_directions: must be in [1, num_directions = {}], got {}", num_directions, top_directions));
  if (eval_episodes < 0 || eval_episodes > kMaxArsDirections)
    return fail(fmt::format("eval_episodes: must be in [0, {}], got {}", kMaxArsDirections, eval_episodes));
  return true;
}

ArsState InitialArsState(const Problem& problem) {
  return InitialArsState(problem, Eigen::VectorXd::Zero(problem.Dim()));
}

ArsState InitialArsState(const Problem& problem, const Eigen::VectorXd& initial_params) {
  HRLQ_CHECK(initial_params.size() == problem.Dim(),
             fmt::format("initial parameters: expected {} entries (Problem::Dim()), got {}", problem.Dim(),
                         initial_params.size()));
  ArsState s;
  s.params = initial_params;
  s.obs_stats = RunningStats(problem.ObsStatsDim());
  return s;
}

void CheckArsStateFits(const ArsState& state, const Problem& problem, const std::string& source) {
  if (state.params.size() != problem.Dim())
    throw InputError(
        source, 0, "params",
        fmt::format("expected {} entries (the problem's dimension), got {}", problem.Dim(), state.params.size()));
  if (state.obs_stats.dim() != problem.ObsStatsDim())
    throw InputError(source, 0, "obs_stats",
                     fmt::format("expected dimension {} (the problem's observations), got {}", problem.ObsStatsDim(),
                                 state.obs_stats.dim()));
}

ObsNormalisation NormalisationFor(ArsVersion version, const RunningStats& stats, int dim) {
  ObsNormalisation norm{Eigen::VectorXd::Zero(dim), Eigen::VectorXd::Ones(dim)};
  if (version == ArsVersion::kV1 || stats.count() == 0) return norm;
  HRLQ_CHECK(stats.dim() == dim, "observation statistics have the wrong dimension");
  norm.mean = stats.mean();
  if (stats.count() < 2) return norm;
  // Sample std (n - 1), as the reference.
  const Eigen::VectorXd sd = (stats.m2() / static_cast<double>(stats.count() - 1)).cwiseSqrt();
  for (int i = 0; i < dim; ++i) norm.std[i] = sd[i] >= kObsStdFloor ? sd[i] : 1.0;
  return norm;
}

Eigen::VectorXd ArsDirection(uint64_t seed, int64_t iteration, int k, const Eigen::VectorXd& free_mask) {
  Rng rng(DeriveSeed(seed, {kArsDirection, static_cast<uint64_t>(iteration), static_cast<uint64_t>(k)}));
  Eigen::VectorXd delta(free_mask.size());
  // Draw every entry, then mask, so freezing a block leaves the others' noise unchanged.
  for (Eigen::Index i = 0; i < delta.size(); ++i) {
    const double z = rng.Normal();
    delta[i] = free_mask[i] != 0.0 ? z : 0.0;
  }
  return delta;
}

uint64_t ArsPairEpisodeSeed(const ArsOptions& o, int64_t iteration, int k, int sign) {
  const auto it = static_cast<uint64_t>(iteration), kk = static_cast<uint64_t>(k);
  if (o.pair_shares_episode_seed) return DeriveSeed(o.seed, {kArsPairEpisode, it, kk});
  return DeriveSeed(o.seed, {kArsPairEpisode, it, kk, sign > 0 ? 0u : 1u});
}

uint64_t ArsEvalEpisodeSeed(const ArsOptions& o, int64_t iteration, int k) {
  return DeriveSeed(o.seed, {kArsEvalEpisode, static_cast<uint64_t>(iteration), static_cast<uint64_t>(k)});
}

std::vector<int> SelectTopDirections(const std::vector<double>& r_plus, const std::vector<double>& r_minus, int b) {
  const int n = static_cast<int>(r_plus.size());
  HRLQ_CHECK(r_minus.size() == r_plus.size() && b >= 1 && b <= n, "SelectTopDirections: bad sizes");
  std::vector<double> key(n);
  for (int k = 0; k < n; ++k) {
    key[k] = std::max(r_plus[k], r_minus[k]);
    if (std::isnan(r_plus[k]) || std::isnan(r_minus[k])) key[k] = -std::numeric_limits<double>::infinity();
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int i, int j) { return key[i] > key[j]; });
  order.resize(b);
  std::sort(order.begin(), order.end());
  return order;
}

// The ARS update. Kept free of parallel and bookkeeping concerns on purpose.
ArsStep ComputeArsStep(const std::vector<Eigen::VectorXd>& deltas, const std::vector<double>& r_plus,
                       const std::vector<double>& r_minus, int b, double step_size) {
  HRLQ_CHECK(!deltas.empty() && deltas.size() == r_plus.size(), "ComputeArsStep: bad sizes");
  ArsStep s;
  s.used = SelectTopDirections(r_plus, r_minus, b);
  s.step = Eigen::VectorXd::Zero(deltas[0].size());

  double mean = 0;
  for (int k : s.used) mean += r_plus[k] + r_minus[k];
  mean /= 2.0 * b;
  double sq = 0;
  for (int k : s.used) sq += (r_plus[k] - mean) * (r_plus[k] - mean) + (r_minus[k] - mean) * (r_minus[k] - mean);
  s.sigma_r = std::sqrt(sq / (2.0 * b));
  // All 2b returns equal (no signal) or a non-finite return: no step.
  if (!(s.sigma_r > 0 && std::isfinite(s.sigma_r))) {
    s.skipped = true;
    return s;
  }
  for (int k : s.used) s.step += (r_plus[k] - r_minus[k]) * deltas[k];
  s.step *= step_size / (b * s.sigma_r);
  return s;
}

std::string IterationReport::ProgressLine() const {
  std::string s = fmt::format(
      "iter {}  steps {}  eval {:.6g}  perturbed {:.6g} [{:.6g}, {:.6g}]  sigma_R {:.3g}  |step| "
      "{:.3g}  {:.2f} s",
      iteration, env_steps, eval_return, perturbed_return_mean, perturbed_return_min, perturbed_return_max, sigma_r,
      step_norm, wall_s);
  if (update_skipped) s += "  (no update: sigma_R = 0)";
  return s;
}

std::vector<std::string> IterationReport::CsvHeader() {
  return {"iteration",
          "env_steps",
          "episodes",
          "eval_env_steps",
          "wall_s",
          "perturbed_return_mean",
          "perturbed_return_max",
          "perturbed_return_min",
          "eval_return",
          "eval_progress",
          "eval_success",
          "sigma_r",
          "step_norm",
          "directions_used",
          "update_skipped"};
}

std::vector<double> IterationReport::CsvRow() const {
  return {static_cast<double>(iteration),
          static_cast<double>(env_steps),
          static_cast<double>(episodes),
          static_cast<double>(eval_env_steps),
          wall_s,
          perturbed_return_mean,
          perturbed_return_max,
          perturbed_return_min,
          eval_return,
          eval_progress,
          eval_success,
          sigma_r,
          step_norm,
          static_cast<double>(directions_used),
          update_skipped ? 1.0 : 0.0};
}

ObsNormalisation ArsNormalisation(const ArsOptions& o, const Problem& problem, const ArsState& state) {
  return NormalisationFor(o.version, state.obs_stats, problem.ObsStatsDim());
}

ArsPerturbation ArsPerturbedJobs(const ArsOptions& o, const Problem& problem, const ArsState& state) {
  std::string error;
  HRLQ_CHECK(o.IsValid(&error), "invalid ArsOptions: " + error);
  CheckArsStateFits(state, problem, "ArsState");
  const Eigen::VectorXd free = problem.FreeMask();
  HRLQ_CHECK(free.size() == problem.Dim(), "FreeMask() must have Dim() entries");
  const int n = o.num_directions;
  const bool v2 = o.version == ArsVersion::kV2;
  ArsPerturbation p;
  p.iteration = state.iteration;
  p.norm = ArsNormalisation(o, problem, state);
  p.deltas.resize(n);
  p.jobs.reserve(2 * n);
  for (int k = 0; k < n; ++k) {
    p.deltas[k] = ArsDirection(o.seed, p.iteration, k, free);
    p.jobs.push_back({state.params + o.noise_std * p.deltas[k], ArsPairEpisodeSeed(o, p.iteration, k, +1), v2});
    p.jobs.push_back({state.params - o.noise_std * p.deltas[k], ArsPairEpisodeSeed(o, p.iteration, k, -1), v2});
  }
  return p;
}

IterationReport ApplyArsPerturbed(const ArsOptions& o, const Problem& problem, const ArsPerturbation& p,
                                  const std::vector<EpisodeOutcome>& outcomes, ArsState* state) {
  const int64_t it = p.iteration;
  const int n = o.num_directions;
  HRLQ_CHECK(state->iteration == it, "ApplyArsPerturbed: the state is not at the perturbation's iteration");
  HRLQ_CHECK(outcomes.size() == p.jobs.size() && p.jobs.size() == 2 * static_cast<size_t>(n),
             "ApplyArsPerturbed: expected one outcome per perturbed job");
  const Eigen::VectorXd free = problem.FreeMask();

  IterationReport r;
  std::vector<double> r_plus(n), r_minus(n);
  r.perturbed_return_max = -std::numeric_limits<double>::infinity();
  r.perturbed_return_min = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    r_plus[k] = outcomes[2 * k].episode_return;
    r_minus[k] = outcomes[2 * k + 1].episode_return;
  }
  for (const EpisodeOutcome& e : outcomes) {
    r.perturbed_return_mean += e.episode_return;
    r.perturbed_return_max = std::max(r.perturbed_return_max, e.episode_return);
    r.perturbed_return_min = std::min(r.perturbed_return_min, e.episode_return);
    state->env_steps += e.env_steps;
  }
  r.perturbed_return_mean /= static_cast<double>(outcomes.size());
  for (size_t j = 0; j < outcomes.size(); ++j)
    if (!std::isfinite(outcomes[j].episode_return))
      throw ArsDiverged(it + 1, "ars.noise_std",
                        fmt::format("the perturbed episode {} of direction {} returned {}", j % 2 ? "-" : "+", j / 2,
                                    outcomes[j].episode_return));
  state->episodes += static_cast<int64_t>(outcomes.size());

  // Update theta; frozen coordinates are not touched at all (not even +0.0).
  const ArsStep step = ComputeArsStep(p.deltas, r_plus, r_minus, o.UsedDirections(), o.step_size);
  for (Eigen::Index i = 0; i < state->params.size(); ++i)
    if (free[i] != 0.0) state->params[i] += step.step[i];
  for (Eigen::Index i = 0; i < state->params.size(); ++i)
    if (!std::isfinite(state->params[i]))
      throw ArsDiverged(
          it + 1, "ars.step_size",
          fmt::format("parameter {} is {} after the update (step norm {:.3g})", i, state->params[i], step.step.norm()));
  r.sigma_r = step.sigma_r;
  r.step_norm = step.step.norm();
  r.directions_used = static_cast<int>(step.used.size());
  r.update_skipped = step.skipped;

  // V2: the normaliser learns from every perturbed episode, in job order.
  if (o.version == ArsVersion::kV2)
    for (const EpisodeOutcome& e : outcomes) {
      HRLQ_CHECK(e.obs_stats.count() == 0 || e.obs_stats.dim() == problem.ObsStatsDim(),
                 "episode returned observation statistics of the wrong size");
      state->obs_stats.Merge(e.obs_stats);
    }
  ++state->iteration;

  r.eval_return = r.eval_progress = r.eval_success = std::numeric_limits<double>::quiet_NaN();
  r.iteration = state->iteration;
  r.env_steps = state->env_steps;
  r.episodes = state->episodes;
  r.eval_env_steps = state->eval_env_steps;
  return r;
}

std::vector<EpisodeJob> ArsEvaluationJobs(const ArsOptions& o, const ArsState& state) {
  HRLQ_CHECK(state.iteration >= 1, "ArsEvaluationJobs: no iteration completed yet");
  std::vector<EpisodeJob> jobs;
  jobs.reserve(static_cast<size_t>(o.eval_episodes));
  for (int k = 0; k < o.eval_episodes; ++k)
    jobs.push_back({state.params, ArsEvalEpisodeSeed(o, state.iteration - 1, k), false, true});
  return jobs;
}

void ApplyArsEvaluation(const ArsOptions& o, const std::vector<EpisodeOutcome>& eval, IterationReport* r,
                        ArsState* state) {
  HRLQ_CHECK(eval.size() == static_cast<size_t>(o.eval_episodes),
             "ApplyArsEvaluation: expected one outcome per evaluation episode");
  HRLQ_CHECK(r->iteration == state->iteration, "ApplyArsEvaluation: the report is not of the state's iteration");
  if (o.eval_episodes == 0) return;
  r->eval_return = r->eval_progress = r->eval_success = 0;
  for (const EpisodeOutcome& e : eval) {
    r->eval_return += e.episode_return;
    r->eval_progress += e.progress;
    r->eval_success += e.success ? 1.0 : 0.0;
    state->eval_env_steps += e.env_steps;
  }
  for (const EpisodeOutcome& e : eval)
    if (!std::isfinite(e.episode_return))
      throw ArsDiverged(state->iteration, "ars.step_size",
                        fmt::format("an evaluation episode returned {}", e.episode_return));
  r->eval_return /= o.eval_episodes;
  r->eval_progress /= o.eval_episodes;
  r->eval_success /= o.eval_episodes;
  state->eval_episodes += o.eval_episodes;
  r->eval_env_steps = state->eval_env_steps;
}

IterationReport RunArsIteration(const ArsOptions& o, const Problem& problem, Executor& executor, ArsState* state) {
  const auto start = std::chrono::steady_clock::now();
  const ArsPerturbation p = ArsPerturbedJobs(o, problem, *state);
  IterationReport r = ApplyArsPerturbed(o, problem, p, executor.Run(problem, p.norm, p.jobs), state);
  // Evaluate the updated policy under the updated normalisation.
  if (o.eval_episodes > 0)
    ApplyArsEvaluation(o, executor.Run(problem, ArsNormalisation(o, problem, *state), ArsEvaluationJobs(o, *state)), &r,
                       state);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace hrlq
