#include "steering/steering_authority.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "core/error.h"
#include "core/random.h"
#include "core/seed_tags.h"
#include "sim/minitaur_sim.h"
#include "sim/robot_model.h"

namespace hrlq::steering {
namespace {

double WrapPi(double a) { return std::remainder(a, 2 * std::numbers::pi); }

ConstantOutcome Run(const Pmtg& pmtg, MinitaurSim& sim, const Vec16& u, int steps) {
  sim.Reset(0, 0, 0);
  PmtgState s = pmtg.InitialState();
  ConstantOutcome o;
  o.u = u;
  double prev_yaw = sim.TrueRollPitchYaw().z(), turned = 0, length = 0;
  Eigen::Vector2d prev_xy = sim.TrueBase().position.head<2>();
  for (int k = 0; k < steps; ++k) {
    sim.Step(pmtg.Step(u, &s).motor_angles);
    const double yaw = sim.TrueRollPitchYaw().z();
    turned += WrapPi(yaw - prev_yaw);
    prev_yaw = yaw;
    const Eigen::Vector2d xy = sim.TrueBase().position.head<2>();
    length += (xy - prev_xy).norm();
    prev_xy = xy;
    if (sim.HasFallen()) {
      o.fell = true;
      break;
    }
  }
  const double t = sim.time_s();
  o.turn_rate_radps = t > 0 ? turned / t : 0.0;
  o.speed_mps = t > 0 ? length / t : 0.0;
  return o;
}

// Evaluates candidates in parallel; results by index, so the same whatever
// the thread count.
void Evaluate(const Pmtg& pmtg, const AuthorityOptions& o, const std::shared_ptr<const RobotModel>& model,
              std::vector<ConstantOutcome>* batch) {
  const int n = static_cast<int>(batch->size());
#pragma omp parallel num_threads(std::max(1, o.threads))
  {
    std::unique_ptr<MinitaurSim> sim;
#pragma omp for schedule(dynamic, 1)
    for (int i = 0; i < n; ++i) {
      if (!sim) sim = std::make_unique<MinitaurSim>(model, o.sim);
      ConstantOutcome& c = (*batch)[static_cast<size_t>(i)];
      const std::string label = c.label;
      c = Run(pmtg, *sim, c.u, o.steps);
      c.label = label;
    }
  }
}

bool Better(const ConstantOutcome& a, const ConstantOutcome& b, bool left) {
  if (a.fell != b.fell) return !a.fell;
  return left ? a.turn_rate_radps > b.turn_rate_radps : a.turn_rate_radps < b.turn_rate_radps;
}

ConstantOutcome Best(const std::vector<ConstantOutcome>& all, bool left) {
  ConstantOutcome best = all.front();
  for (const ConstantOutcome& c : all)
    if (Better(c, best, left)) best = c;
  return best;
}

}  // namespace

std::string AuthorityOptions::Problem() const {
  if (steps < 1 || steps > 100000) return fmt::format("--steps: {} is not in [1, 100000]", steps);
  if (random_samples < 0 || random_samples > 100000)
    return fmt::format("--samples: {} is not in [0, 100000]", random_samples);
  if (refine_rounds < 0 || refine_rounds > 1000) return fmt::format("--rounds: {} is not in [0, 1000]", refine_rounds);
  if (refine_batch < 1 || refine_batch > 1000) return fmt::format("--batch: {} is not in [1, 1000]", refine_batch);
  if (!(refine_step > 0 && refine_step <= 2)) return fmt::format("--step: {} is not in (0, 2]", refine_step);
  if (threads < 1 || threads > 1024) return fmt::format("--threads: {} is not in [1, 1024]", threads);
  std::string e;
  if (!sim.IsValid(&e)) return "sim." + e;
  return "";
}

ConstantOutcome RunConstant(const PmtgOptions& pmtg_options, const SimOptions& sim_options, const Vec16& u, int steps) {
  const Pmtg pmtg(pmtg_options);
  MinitaurSim sim(RobotModel::Create(sim_options.model), sim_options);
  return Run(pmtg, sim, u, steps);
}

AuthorityResult MeasureAuthority(const PmtgOptions& pmtg_options, const AuthorityOptions& o) {
  if (const std::string p = o.Problem(); !p.empty()) {
    const FieldProblem fp = SplitFieldProblem(p);  // "--flag: problem"
    throw InputError(fp.field, 0, "", fp.problem);
  }
  PmtgOptions po = pmtg_options;
  po.control_period_s = o.sim.control_period_s;
  const Pmtg pmtg(po, "pmtg");
  const auto model = RobotModel::Create(o.sim.model);
  const std::vector<std::string> names = pmtg.OutputNames();
  AuthorityResult r;

  // 1. Zero and the single levers (outputs that drive nothing are skipped).
  std::vector<ConstantOutcome> batch(1);
  batch[0].label = "zero";
  for (int i = 0; i < kPmtgActionDim; ++i) {
    if (names[static_cast<size_t>(i)] == "unused") continue;
    for (double v : {-1.0, -0.5, 0.5, 1.0}) {
      ConstantOutcome c;
      c.u[i] = v;
      c.label = fmt::format("lever {}={:+g}", names[static_cast<size_t>(i)], v);
      batch.push_back(c);
    }
  }
  Evaluate(pmtg, o, model, &batch);
  r.zero = batch[0];
  {
    const std::vector<ConstantOutcome> levers(batch.begin() + 1, batch.end());
    r.lever_left = Best(levers, true);
    r.lever_right = Best(levers, false);
  }
  r.candidates = batch;

  // 2. Random constant vectors in the cube.
  batch.assign(static_cast<size_t>(o.random_samples), ConstantOutcome{});
  for (int j = 0; j < o.random_samples; ++j) {
    Rng rng(DeriveSeed(o.seed, {seed_tags::kSteeringRandomSample, static_cast<uint64_t>(j)}));
    ConstantOutcome& c = batch[static_cast<size_t>(j)];
    for (int i = 0; i < kPmtgActionDim; ++i)
      c.u[i] = names[static_cast<size_t>(i)] == "unused" ? 0.0 : rng.Uniform(-1, 1);
    c.label = fmt::format("random {}", j);
  }
  Evaluate(pmtg, o, model, &batch);
  r.candidates.insert(r.candidates.end(), batch.begin(), batch.end());

  // 3. Local search each way, from the best so far and its mirror image.
  for (const bool left : {true, false}) {
    ConstantOutcome best = Best(r.candidates, left);
    {
      // The mirror image of the best turn the other way.
      Eigen::VectorXd m = Best(r.candidates, !left).u;
      pmtg.MirrorAction(m);
      std::vector<ConstantOutcome> mirrored(1);
      mirrored[0].u = m;
      mirrored[0].label = fmt::format("mirror of the best {}", left ? "right" : "left");
      Evaluate(pmtg, o, model, &mirrored);
      r.candidates.push_back(mirrored[0]);
      if (Better(mirrored[0], best, left)) best = mirrored[0];
    }
    for (int round = 0; round < o.refine_rounds; ++round) {
      std::vector<ConstantOutcome> trial(static_cast<size_t>(o.refine_batch));
      for (int j = 0; j < o.refine_batch; ++j) {
        Rng rng(DeriveSeed(o.seed, {seed_tags::kSteeringRefine, left ? 0u : 1u, static_cast<uint64_t>(round),
                                    static_cast<uint64_t>(j)}));
        ConstantOutcome& c = trial[static_cast<size_t>(j)];
        for (int i = 0; i < kPmtgActionDim; ++i)
          c.u[i] = names[static_cast<size_t>(i)] == "unused"
                       ? 0.0
                       : std::clamp(best.u[i] + o.refine_step * rng.Normal(), -1.0, 1.0);
        c.label = fmt::format("refine {} {}.{}", left ? "left" : "right", round, j);
      }
      Evaluate(pmtg, o, model, &trial);
      r.candidates.insert(r.candidates.end(), trial.begin(), trial.end());
      for (const ConstantOutcome& c : trial)
        if (Better(c, best, left)) best = c;
    }
  }
  r.best_left = Best(r.candidates, true);
  r.best_right = Best(r.candidates, false);
  for (const ConstantOutcome& c : r.candidates) r.fallen += c.fell ? 1 : 0;
  return r;
}

std::string ConfigurationName(const PmtgOptions& p) {
  if (p.generator == TgGenerator::kPerLeg) return fmt::format("per_leg coupling {:g}", p.frequency_coupling);
  return fmt::format("tg_simple {}/{}{} filter{}", LegCouplingName(p.integrator_coupling),
                     LegCouplingName(p.walking_height_coupling), p.variable_swing_stance ? " ratio" : "",
                     p.filter_order);
}

}  // namespace hrlq::steering
