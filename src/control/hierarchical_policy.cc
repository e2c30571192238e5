#include "control/hierarchical_policy.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace hrlq {
namespace {

double ClipUnit(double v) { return std::isnan(v) ? 0.0 : std::clamp(v, -1.0, 1.0); }

// "field: problem" from IsValid -> InputError(source, 0, field, problem).
[[noreturn]] void ThrowInvalid(const std::string& source, const std::string& error) {
  throw FieldError(source, 0, error);
}

const PolicySpec& Validated(const PolicySpec& spec, const std::string& source) {
  std::string error;
  if (!spec.IsValid(&error)) ThrowInvalid(source, error);
  return spec;
}

PolicyLevel ZeroLevel(int inputs, int outputs, bool bias, int normalised) {
  PolicyLevel l;
  l.linear = LinearPolicy(inputs, outputs, bias);
  l.obs_mean = Eigen::VectorXd::Zero(normalised);
  l.obs_std = Eigen::VectorXd::Ones(normalised);
  return l;
}

void CheckLevelShape(const PolicyLevel& l, int inputs, int outputs, bool bias, int normalised, const char* name) {
  HRLQ_CHECK(l.linear.inputs() == inputs && l.linear.outputs() == outputs && l.linear.has_bias() == bias,
             fmt::format("{}: expected {} x {} (bias {}), got {} x {} (bias {})", name, outputs, inputs, bias,
                         l.linear.outputs(), l.linear.inputs(), l.linear.has_bias()));
  HRLQ_CHECK(l.obs_mean.size() == normalised && l.obs_std.size() == normalised,
             fmt::format("{}: normaliser needs {} entries, got mean {}, std {}", name, normalised, l.obs_mean.size(),
                         l.obs_std.size()));
  HRLQ_CHECK((l.obs_std.array() > 0).all() && l.obs_std.allFinite() && l.obs_mean.allFinite(),
             std::string(name) + ": normaliser std must be finite and > 0, mean finite");
}

// The mirror images of the low level's raw inputs and of its outputs (see
// PolicySpec::low_level_mirror). Leg order FL, BL, FR, BR: the mirror swaps
// legs 0 and 2, 1 and 3.
void MirrorLowLevelRaw(Eigen::Ref<Eigen::VectorXd> z) {
  // TG phases: (sin, cos) per leg, 2 entries per leg.
  for (int leg = 0; leg < 2; ++leg)
    for (int j = 0; j < 2; ++j) std::swap(z[2 * leg + j], z[2 * (leg + 2) + j]);
  // IMU: roll, pitch, roll rate, pitch rate; the mirror negates the rolls.
  z[kPmtgStateDim + 0] = -z[kPmtgStateDim + 0];
  z[kPmtgStateDim + 2] = -z[kPmtgStateDim + 2];
}

}  // namespace

const char* MethodName(PolicyMethod m) {
  switch (m) {
    case PolicyMethod::kFlat: return "flat";
    case PolicyMethod::kExpert: return "expert";
    case PolicyMethod::kLatent: return "latent";
  }
  return "?";
}

const std::vector<std::pair<std::string, PolicyMethod>>& MethodNames() {
  static const std::vector<std::pair<std::string, PolicyMethod>> names = {
      {"flat", PolicyMethod::kFlat}, {"expert", PolicyMethod::kExpert}, {"latent", PolicyMethod::kLatent}};
  return names;
}

std::optional<PolicyMethod> ParseMethod(const std::string& name) {
  if (name == "flat") return PolicyMethod::kFlat;
  if (name == "expert") return PolicyMethod::kExpert;
  if (name == "latent") return PolicyMethod::kLatent;
  return std::nullopt;
}

const char* HighLevelInputName(HighLevelInput i) { return i == HighLevelInput::kPathFrame ? "path" : "pose"; }

const std::vector<std::pair<std::string, HighLevelInput>>& HighLevelInputNames() {
  static const std::vector<std::pair<std::string, HighLevelInput>> names = {{"pose", HighLevelInput::kPose},
                                                                            {"path", HighLevelInput::kPathFrame}};
  return names;
}

int DurationFromOutput(double y, int min_steps, int max_steps) {
  const double u = ClipUnit(y);
  const double d = min_steps + (u + 1.0) * 0.5 * (max_steps - min_steps);
  return static_cast<int>(std::lround(d));
}

bool PolicySpec::IsValid(std::string* error) const {
  std::string local;
  std::string* e = error ? error : &local;
  if (low_level_mirror && method != PolicyMethod::kExpert) {
    *e = fmt::format(
        "low_level_mirror: only an expert low level can be mirrored (its command is a steering value), not {}",
        MethodName(method));
    return false;
  }
  if (method == PolicyMethod::kLatent && (latent_dim < 1 || latent_dim > kMaxLatentDim)) {
    *e = fmt::format("latent_dim: {} is not in [1, {}]", latent_dim, kMaxLatentDim);
    return false;
  }
  if (HasHighLevel()) {
    if (min_duration_steps < 1) {
      *e = fmt::format("min_duration_steps: {} must be >= 1", min_duration_steps);
      return false;
    }
    if (max_duration_steps < min_duration_steps) {
      *e = fmt::format("max_duration_steps: {} is below min_duration_steps {}", max_duration_steps, min_duration_steps);
      return false;
    }
  }
  std::string pmtg_error;
  if (!pmtg.IsValid(&pmtg_error)) {
    *e = "pmtg." + pmtg_error;
    return false;
  }
  return true;
}

int PolicySpec::CommandDim() const {
  switch (method) {
    case PolicyMethod::kFlat: return 0;
    case PolicyMethod::kExpert: return 1;
    case PolicyMethod::kLatent: return latent_dim;
  }
  return 0;
}

int PolicySpec::HighLevelInputs() const { return HasHighLevel() ? kHighLevelObsDim : 0; }
int PolicySpec::HighLevelOutputs() const { return HasHighLevel() ? CommandDim() + 1 : 0; }
int PolicySpec::LowLevelInputs() const {
  return HasHighLevel() ? kPmtgStateDim + kImuDim + CommandDim() : kObsStatsDim;
}

HierarchicalPolicy::HierarchicalPolicy(const PolicySpec& spec, const std::string& source)
    : spec_(Validated(spec, source)), pmtg_(spec_.pmtg, source) {
  if (HasHighLevel())
    high_ = ZeroLevel(spec_.HighLevelInputs(), spec_.HighLevelOutputs(), spec_.high_level_bias,
                      spec_.HighLevelNormalisedInputs());
  low_ = ZeroLevel(spec_.LowLevelInputs(), spec_.LowLevelOutputs(), spec_.low_level_bias,
                   spec_.LowLevelNormalisedInputs());
  BuildLayouts();
}

void HierarchicalPolicy::BuildLayouts() {
  if (HasHighLevel()) {
    layout_.Append("high_level.weights", high_.linear.outputs() * high_.linear.inputs());
    if (high_.linear.has_bias()) layout_.Append("high_level.bias", high_.linear.outputs());
    norm_layout_.Append("high_level", spec_.HighLevelNormalisedInputs());
  }
  layout_.Append("low_level.weights", low_.linear.outputs() * low_.linear.inputs());
  if (low_.linear.has_bias()) layout_.Append("low_level.bias", low_.linear.outputs());
  norm_layout_.Append("low_level", spec_.LowLevelNormalisedInputs());
}

const PolicyLevel& HierarchicalPolicy::high_level() const {
  HRLQ_CHECK(HasHighLevel(), "the flat policy has no high level");
  return high_;
}

void HierarchicalPolicy::SetHighLevel(const PolicyLevel& level) {
  HRLQ_CHECK(HasHighLevel(), "the flat policy has no high level");
  CheckLevelShape(level, spec_.HighLevelInputs(), spec_.HighLevelOutputs(), spec_.high_level_bias,
                  spec_.HighLevelNormalisedInputs(), "high_level");
  high_ = level;
}

void HierarchicalPolicy::SetLowLevel(const PolicyLevel& level) {
  CheckLevelShape(level, spec_.LowLevelInputs(), spec_.LowLevelOutputs(), spec_.low_level_bias,
                  spec_.LowLevelNormalisedInputs(), "low_level");
  low_ = level;
}

Eigen::VectorXd HierarchicalPolicy::GetParameters() const {
  Eigen::VectorXd p(NumParameters());
  int offset = 0;
  if (HasHighLevel()) {
    const int n = high_.linear.NumParameters();
    high_.linear.GetParameters(p.segment(offset, n));
    offset += n;
  }
  low_.linear.GetParameters(p.segment(offset, low_.linear.NumParameters()));
  return p;
}

void HierarchicalPolicy::SetParameters(const Eigen::Ref<const Eigen::VectorXd>& p) {
  HRLQ_CHECK(p.size() == NumParameters(), fmt::format("{} policy parameters: expected {} values, got {}",
                                                      MethodName(method()), NumParameters(), p.size()));
  int offset = 0;
  if (HasHighLevel()) {
    const int n = high_.linear.NumParameters();
    high_.linear.SetParameters(p.segment(offset, n));
    offset += n;
  }
  low_.linear.SetParameters(p.segment(offset, low_.linear.NumParameters()));
}

HierarchicalPolicy HierarchicalPolicy::WithParameters(const Eigen::Ref<const Eigen::VectorXd>& params) const {
  HierarchicalPolicy copy = *this;
  copy.SetParameters(params);
  return copy;
}

ObsNormalisation HierarchicalPolicy::normalisation() const {
  ObsNormalisation n;
  n.mean.resize(kObsStatsDim);
  n.std.resize(kObsStatsDim);
  int offset = 0;
  if (HasHighLevel()) {
    n.mean.head(kHighLevelObsDim) = high_.obs_mean;
    n.std.head(kHighLevelObsDim) = high_.obs_std;
    offset = kHighLevelObsDim;
  }
  n.mean.tail(kObsStatsDim - offset) = low_.obs_mean;
  n.std.tail(kObsStatsDim - offset) = low_.obs_std;
  return n;
}

namespace {
void CheckNormalisation(const ObsNormalisation& n) {
  HRLQ_CHECK(n.mean.size() == kObsStatsDim && n.std.size() == kObsStatsDim,
             fmt::format("normalisation: expected {} entries, got mean {}, std {}", kObsStatsDim, n.mean.size(),
                         n.std.size()));
  HRLQ_CHECK((n.std.array() > 0).all() && n.std.allFinite() && n.mean.allFinite(),
             "normalisation: std must be finite and > 0, mean finite");
}
}  // namespace

void HierarchicalPolicy::SetNormalisation(const ObsNormalisation& n, int64_t count) {
  CheckNormalisation(n);
  int offset = 0;
  if (HasHighLevel()) {
    high_.obs_mean = n.mean.head(kHighLevelObsDim);
    high_.obs_std = n.std.head(kHighLevelObsDim);
    high_.obs_count = count;
    offset = kHighLevelObsDim;
  }
  low_.obs_mean = n.mean.tail(kObsStatsDim - offset);
  low_.obs_std = n.std.tail(kObsStatsDim - offset);
  low_.obs_count = count;
}

PolicyState HierarchicalPolicy::NewState(const ObsNormalisation& norm) const {
  CheckNormalisation(norm);
  PolicyState s;
  s.norm = norm;
  s.high_z = Eigen::VectorXd::Zero(spec_.HighLevelInputs());
  s.high_y = Eigen::VectorXd::Zero(spec_.HighLevelOutputs());
  s.low_z = Eigen::VectorXd::Zero(spec_.LowLevelInputs());
  s.low_y = Eigen::VectorXd::Zero(spec_.LowLevelOutputs());
  if (spec_.low_level_mirror) {
    s.mirror_z = Eigen::VectorXd::Zero(spec_.LowLevelInputs());
    s.mirror_y = Eigen::VectorXd::Zero(spec_.LowLevelOutputs());
  }
  Reset(&s);
  return s;
}

void HierarchicalPolicy::Reset(PolicyState* s) const {
  pmtg_.Reset(&s->pmtg);
  s->command = LatentCommand::Zero(spec_.CommandDim());
  s->steps_left = 0;
  s->steps = 0;
}

void HierarchicalPolicy::RawObservation(const PolicyObservation& o, const PolicyState& s,
                                        Eigen::Ref<Eigen::VectorXd> out) const {
  HRLQ_CHECK(out.size() == kObsStatsDim,
             fmt::format("raw observation: expected {} entries, got {}", kObsStatsDim, out.size()));
  out[0] = o.x_m;
  out[1] = o.y_m;
  out[2] = std::cos(o.yaw_rad);
  out[3] = std::sin(o.yaw_rad);
  pmtg_.Observe(s.pmtg, out.segment(kHighLevelObsDim, kPmtgStateDim));
  out.tail(kImuDim) = o.imu;
}

Eigen::VectorXd HierarchicalPolicy::RawObservation(const PolicyObservation& o, const PolicyState& s) const {
  Eigen::VectorXd out(kObsStatsDim);
  RawObservation(o, s, out);
  return out;
}

void HierarchicalPolicy::CheckState(const PolicyState& s) const {
  // A state from NewState of a policy with the same spec; anything else would
  // index past the scratch buffers.
  HRLQ_CHECK(s.low_z.size() == spec_.LowLevelInputs() && s.high_z.size() == spec_.HighLevelInputs() &&
                 s.command.size() == spec_.CommandDim() && s.norm.mean.size() == kObsStatsDim &&
                 (!spec_.low_level_mirror || s.mirror_z.size() == spec_.LowLevelInputs()),
             fmt::format("PolicyState was not made by NewState() of this {} policy", MethodName(method())));
}

HighLevelDecision HierarchicalPolicy::Decide(const PolicyObservation& o, PolicyState* s) const {
  HRLQ_CHECK(HasHighLevel(), "the flat policy has no high level");
  CheckState(*s);
  const Eigen::Vector4d oh(o.x_m, o.y_m, std::cos(o.yaw_rad), std::sin(o.yaw_rad));
  NormaliseObservation(oh, s->norm.mean.head(kHighLevelObsDim), s->norm.std.head(kHighLevelObsDim), s->high_z);
  high_.linear.Apply(s->high_z, s->high_y);
  const int c = spec_.CommandDim();
  for (int i = 0; i < c; ++i) s->command[i] = ClipUnit(s->high_y[i]);
  s->steps_left = DurationFromOutput(s->high_y[c], spec_.min_duration_steps, spec_.max_duration_steps);
  return {s->command, s->steps_left};
}

LowLevelAction HierarchicalPolicy::Act(const PolicyObservation& o, PolicyState* s) const {
  CheckState(*s);
  Eigen::VectorXd& z = s->low_z;
  const Eigen::VectorXd& mean = s->norm.mean;
  const Eigen::VectorXd& std = s->norm.std;
  // The low level's own observations: TG phases and IMU (stats entries 4..15).
  int at = 0;
  if (!HasHighLevel()) {
    z[0] = o.x_m;
    z[1] = o.y_m;
    z[2] = std::cos(o.yaw_rad);
    z[3] = std::sin(o.yaw_rad);
    at = kHighLevelObsDim;
  }
  pmtg_.Observe(s->pmtg, z.segment(at, kPmtgStateDim));
  z.segment(at + kPmtgStateDim, kImuDim) = o.imu;
  const int normalised = at + kPmtgStateDim + kImuDim;
  const int first_stat = kObsStatsDim - normalised;  // 4 (hierarchical) or 0 (flat)
  auto normalise = [&](Eigen::VectorXd& v) {
    v.head(normalised).array() = (v.head(normalised).array() - mean.segment(first_stat, normalised).array()) /
                                 std.segment(first_stat, normalised).array();
  };
  if (spec_.low_level_mirror) {
    // The mirrored observation, normalised with the same statistics, and the
    // negated command (expert: one steering value; no pose inputs).
    Eigen::VectorXd& zm = s->mirror_z;
    zm.head(normalised) = z.head(normalised);
    MirrorLowLevelRaw(zm.head(normalised));
    normalise(zm);
    zm.tail(spec_.CommandDim()) = -s->command;
    low_.linear.Apply(zm, s->mirror_y);
    pmtg_.MirrorAction(s->mirror_y);
  }
  normalise(z);
  if (HasHighLevel()) z.tail(spec_.CommandDim()) = s->command;

  low_.linear.Apply(z, s->low_y);
  if (spec_.low_level_mirror) s->low_y = 0.5 * (s->low_y + s->mirror_y);
  LowLevelAction a;
  a.outputs = s->low_y;
  a.pmtg = pmtg_.Step(a.outputs, &s->pmtg);
  ++s->steps;
  return a;
}

PolicyStep HierarchicalPolicy::Step(const PolicyObservation& o, PolicyState* s) const {
  PolicyStep step;
  if (HasHighLevel() && s->steps_left <= 0) {
    step.decided = true;
    step.decision = Decide(o, s);
  }
  step.action = Act(o, s);
  if (HasHighLevel()) --s->steps_left;
  return step;
}

void HierarchicalPolicy::SetCommand(PolicyState* s, const Eigen::Ref<const Eigen::VectorXd>& command) const {
  CheckState(*s);
  HRLQ_CHECK(command.size() == spec_.CommandDim(),
             fmt::format("{} policy command: expected {} values, got {}", MethodName(method()), spec_.CommandDim(),
                         command.size()));
  for (int i = 0; i < command.size(); ++i) s->command[i] = ClipUnit(command[i]);
}

}  // namespace hrlq
