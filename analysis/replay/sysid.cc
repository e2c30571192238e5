#include "replay/sysid.h"

#include <ceres/ceres.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "replay/solve.h"
#include "sim/minitaur_sim.h"

namespace hrlq::replay {

namespace {

// A fitted parameter: its solver value (of order 1) read from the options
// and written back, its bounds in solver units, and the factor from solver
// units to the reported ones.
struct Parameter {
  const char* name;
  double (*get)(const SimOptions& s);
  void (*set)(const SimOptions& nominal, double v, SimOptions* s);
  double lo, hi, to_reported;
};
const Parameter kParameters[] = {
    // Clamped to its valid range [0, 1]: a central difference at the
    // nominal 1.0 probes just above it (then sees half the slope).
    {"strength", [](const SimOptions& s) { return s.motor.strength_ratio; },
     [](const SimOptions&, double v, SimOptions* s) { s->motor.strength_ratio = std::clamp(v, 0.0, 1.0); }, 0.05, 1.0,
     1.0},
    // Scales of the nominal gains.
    {"kp", [](const SimOptions&) { return 1.0; },
     [](const SimOptions& n, double v, SimOptions* s) { s->motor.kp = n.motor.kp * v; }, 0.05, 5.0, 1.0},
    {"kd", [](const SimOptions&) { return 1.0; },
     [](const SimOptions& n, double v, SimOptions* s) { s->motor.kd = n.motor.kd * v; }, 0.05, 5.0, 1.0},
    // In ms.
    {"latency", [](const SimOptions& s) { return s.sensors.pd_latency_s * 1e3; },
     [](const SimOptions&, double v, SimOptions* s) { s->sensors.pd_latency_s = std::max(0.0, v * 1e-3); }, 0.0, 50.0,
     1e-3},
    {"friction", [](const SimOptions& s) { return s.physics.ground_friction; },
     [](const SimOptions&, double v, SimOptions* s) { s->physics.ground_friction = v; }, 0.05, 3.0, 1.0},
    // kg, at the configured payload position.
    {"payload", [](const SimOptions& s) { return s.model.payload_kg; },
     [](const SimOptions&, double v, SimOptions* s) { s->model.payload_kg = v; }, -1.0, 3.0, 1.0},
};

const Parameter* FindParameter(const std::string& name) {
  for (const Parameter& p : kParameters)
    if (name == p.name) return &p;
  return nullptr;
}

SimOptions With(const SimOptions& nominal, const std::vector<std::string>& names, const double* v) {
  SimOptions s = nominal;
  for (size_t i = 0; i < names.size(); ++i) FindParameter(names[i])->set(nominal, v[i], &s);
  return s;
}

}  // namespace

bool SysIdOptions::IsValid(std::string* error) const {
  for (const auto& p : parameters)
    if (!FindParameter(p)) {
      std::string names;
      for (const Parameter& q : kParameters) names += std::string(names.empty() ? "" : ", ") + q.name;
      *error = fmt::format("unknown parameter '{}' ({})", p, names);
      return false;
    }
  if (parameters.empty()) {
    *error = "no parameters to fit";
    return false;
  }
  for (size_t i = 0; i < parameters.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (parameters[i] == parameters[j]) {
        *error = fmt::format("parameter '{}' given twice", parameters[i]);
        return false;
      }
  if (!(fit_start_s >= 0 && fit_end_s > fit_start_s && test_end_s > fit_end_s)) {
    *error = fmt::format("windows must satisfy 0 <= fit start < fit end < test end, got {}, {}, {}", fit_start_s,
                         fit_end_s, test_end_s);
    return false;
  }
  if (max_iterations < 0 || !(huber_rad > 0) || bootstrap_replicates < 2) {
    *error = "max_iterations must be >= 0, huber_rad > 0 and bootstrap_replicates >= 2";
    return false;
  }
  return true;
}

namespace {

// Open-loop replay up to t_end; residuals (8 per valid step) in [t0, t1].
struct Replayer {
  const logs::RobotLog* log;
  double t0, t1;
  int steps_in_window = 0;
  void Run(const SimOptions& options, double* residuals) const {
    MinitaurSim sim(RobotModel::Create(options.model), options);
    const auto& first = log->steps.front();
    sim.Reset(first.base_position.x(), first.base_position.y(), first.base_rpy.z(), 0);
    Vec8 cmd = first.action;
    int r = 0;
    for (size_t k = 1; k < log->steps.size(); ++k) {
      const auto& s = log->steps[k];
      if (s.t_s > t1 + 1e-9 && s.valid) break;
      if (s.valid) cmd = s.action;
      sim.Step(cmd);
      if (!s.valid || s.t_s < t0 - 1e-9) continue;
      const Vec8 q = sim.TrueMotorAngles();
      for (int m = 0; m < 8; ++m) residuals[r++] = q[m] - s.angle[m];
    }
  }
  int Count() const {
    int n = 0;
    for (size_t k = 1; k < log->steps.size(); ++k) {
      const auto& s = log->steps[k];
      if (s.valid && s.t_s > t1 + 1e-9) break;
      if (s.valid && s.t_s >= t0 - 1e-9) ++n;
    }
    return n;
  }
};

struct SysIdCost {
  const logs::RobotLog* log;
  const SimOptions* nominal;
  const std::vector<std::string>* names;
  Replayer rep;
  bool operator()(const double* const* params, double* residuals) const {
    SimOptions s = With(*nominal, *names, params[0]);
    std::string err;
    if (!s.IsValid(&err)) return false;
    rep.Run(s, residuals);
    return true;
  }
};

double Rms(const logs::RobotLog& log, const SimOptions& s, double t0, double t1, int* n_out = nullptr) {
  Replayer rep{&log, t0, t1};
  const int n = rep.Count();
  std::vector<double> r(8 * n);
  rep.Run(s, r.data());
  double sum = 0;
  for (double v : r) sum += v * v;
  if (n_out) *n_out = n;
  return n ? std::sqrt(sum / r.size()) : NAN;
}

}  // namespace

SysIdResult IdentifySystem(const logs::RobotLog& log, const SimOptions& nominal, const SysIdOptions& o) {
  std::string err;
  if (!o.IsValid(&err)) throw InputError("sysid options", 0, "", err);
  if (!nominal.IsValid(&err)) throw InputError("sysid options", 0, "", err);
  double last = 0;
  for (const auto& s : log.steps)
    if (s.valid) last = s.t_s;
  if (o.test_end_s > last + 1e-6)
    throw InputError(log.source, 0, "",
                     fmt::format("the held-out window ends at {} s, after the log's last valid step ({:.3f} s)",
                                 o.test_end_s, last));
  SysIdResult r;
  const int n = static_cast<int>(o.parameters.size());
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = FindParameter(o.parameters[i])->get(nominal);
  Replayer rep{&log, o.fit_start_s, o.fit_end_s};
  const int steps = rep.Count();
  if (steps == 0) throw InputError(log.source, 0, "", "no valid step in the fit window");
  r.residual_steps = steps;

  // Steps of 2% of each value: a simulation's response to changes of 1e-6
  // (Ceres' default) is below its contact events' granularity.
  ceres::NumericDiffOptions nd;
  nd.relative_step_size = 0.02;
  auto* cost = new ceres::DynamicNumericDiffCostFunction<SysIdCost, ceres::CENTRAL>(
      new SysIdCost{&log, &nominal, &o.parameters, rep}, ceres::TAKE_OWNERSHIP, nd);
  cost->AddParameterBlock(n);
  cost->SetNumResiduals(8 * steps);
  ceres::Problem problem;
  problem.AddResidualBlock(cost, new ceres::HuberLoss(o.huber_rad), x.data());
  for (int i = 0; i < n; ++i) {
    const Parameter& p = *FindParameter(o.parameters[i]);
    problem.SetParameterLowerBound(x.data(), i, p.lo);
    problem.SetParameterUpperBound(x.data(), i, p.hi);
  }
  const ceres::Solver::Summary summary = SolveSmallProblem(&problem, o.max_iterations);
  r.iterations = static_cast<int>(summary.iterations.size());
  r.termination = ceres::TerminationTypeToString(summary.termination_type);

  if (!summary.IsSolutionUsable())
    throw InputError(log.source, 0, "", "system identification failed: " + summary.message);
  std::vector<double> stds(n, NAN);
  {
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.null_space_rank = -1;
    ceres::Covariance cov(co);
    const std::vector<std::pair<const double*, const double*>> blocks = {{x.data(), x.data()}};
    if (cov.Compute(blocks, &problem)) {
      std::vector<double> c(n * n);
      cov.GetCovarianceBlock(x.data(), x.data(), c.data());
      const double chi2 = 2 * summary.final_cost / std::max(1, summary.num_residuals - n);
      for (int i = 0; i < n; ++i) stds[i] = std::sqrt(chi2 * c[i * n + i]);
    }
  }
  // The residuals of neighbouring steps are correlated: the uncertainty
  // stated is the block bootstrap's (8 residuals a step).
  std::vector<int> step_of(8 * steps);
  for (size_t i = 0; i < step_of.size(); ++i) step_of[i] = static_cast<int>(i / 8);
  const BlockBootstrap boot = BlockBootstrapStd(&problem, step_of, o.bootstrap_replicates, o.bootstrap_seed);
  r.bootstrap_block_steps = boot.block_steps;
  r.fitted = With(nominal, o.parameters, x.data());
  for (int i = 0; i < n; ++i) {
    const Parameter& p = *FindParameter(o.parameters[i]);
    const double scale = p.to_reported;
    const double block_std = boot.std.empty() ? NAN : boot.std[i];
    r.parameters.push_back({o.parameters[i], p.get(nominal) * scale, x[i] * scale, block_std * scale, stds[i] * scale});
  }
  r.fit_rms_nominal_rad = Rms(log, nominal, o.fit_start_s, o.fit_end_s);
  r.fit_rms_fitted_rad = Rms(log, r.fitted, o.fit_start_s, o.fit_end_s);
  r.test_rms_nominal_rad = Rms(log, nominal, o.fit_end_s, o.test_end_s);
  r.test_rms_fitted_rad = Rms(log, r.fitted, o.fit_end_s, o.test_end_s);
  return r;
}

std::string FormatSysId(const SysIdResult& r) {
  std::string o = "parameters:\n";
  for (const auto& p : r.parameters)
    o += fmt::format("  {}: {{nominal: {:.6g}, fitted: {:.6g}, std: {:.3g}, std_iid: {:.3g}}}\n", p.name, p.nominal,
                     p.fitted, p.std, p.std_iid);
  o += fmt::format(
      "motor_angle_rms_rad:\n  fit: {{nominal: {:.5f}, fitted: {:.5f}}}\n  held_out: {{nominal: {:.5f}, "
      "fitted: {:.5f}}}\n",
      r.fit_rms_nominal_rad, r.fit_rms_fitted_rad, r.test_rms_nominal_rad, r.test_rms_fitted_rad);
  o += fmt::format("bootstrap_block_steps: {}\n", r.bootstrap_block_steps);
  o += fmt::format("fit_steps: {}\nceres: {{iterations: {}, termination: {}}}\n", r.residual_steps, r.iterations,
                   r.termination);
  return o;
}

}  // namespace hrlq::replay
