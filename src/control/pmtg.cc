#include "control/pmtg.h"

#include <fmt/format.h>
#include <numbers>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace hrlq {
namespace {
constexpr double kTwoPi = 2 * M_PI;

double Clip1(double u) { return std::clamp(u, -1.0, 1.0); }

bool Finite(double v) { return std::isfinite(v); }

bool CheckBounds(const ParameterBounds& b, const char* name, double lowest, double highest, std::string* error) {
  if (!Finite(b.min) || !Finite(b.max)) {
    *error = fmt::format("{}: bounds must be finite", name);
    return false;
  }
  if (b.min < lowest) {
    *error = fmt::format("{}.min: {} is below {}", name, b.min, lowest);
    return false;
  }
  if (b.max > highest) {
    *error = fmt::format("{}.max: {} is above {}", name, b.max, highest);
    return false;
  }
  if (!(b.min <= b.max)) {
    *error = fmt::format("{}: need min <= max, got {}, {}", name, b.min, b.max);
    return false;
  }
  return true;
}

// Leg l's mirror image (left and right swapped): 0 <-> 2, 1 <-> 3.
int MirrorLeg(int l) { return (l + 2) % 4; }

int FirstLegOfGroup(const std::array<int, 4>& groups, int group) {
  for (int l = 0; l < 4; ++l)
    if (groups[l] == group) return l;
  return 0;
}

bool CheckRange(const ParameterRange& r, const char* name, double lowest, std::string* error) {
  if (!Finite(r.min) || !Finite(r.default_value) || !Finite(r.max)) {
    *error = fmt::format("{}: bounds must be finite", name);
    return false;
  }
  if (r.min < lowest) {
    *error = fmt::format("{}.min: {} is below {}", name, r.min, lowest);
    return false;
  }
  if (!(r.min <= r.default_value && r.default_value <= r.max)) {
    *error = fmt::format("{}: need min <= default <= max, got {}, {}, {}", name, r.min, r.default_value, r.max);
    return false;
  }
  return true;
}
}  // namespace

double MapUnitToRange(double u, const ParameterRange& r) {
  if (std::isnan(u)) return r.default_value;
  const double c = Clip1(u);
  return c >= 0 ? r.default_value + c * (r.max - r.default_value) : r.default_value + c * (r.default_value - r.min);
}

double MapUnitToBounds(double u, const ParameterBounds& b) {
  const double c = std::isnan(u) ? 0.0 : Clip1(u);
  return b.min + 0.5 * (c + 1.0) * (b.max - b.min);
}

double PublicWalkingHeight(double extension) { return 0.25 * std::numbers::pi * (0.5 - extension); }
double ExtensionOfPublicWalkingHeight(double height_rad) { return 0.5 - 4.0 / std::numbers::pi * height_rad; }

const std::vector<std::pair<std::string, TgGenerator>>& TgGeneratorNames() {
  static const std::vector<std::pair<std::string, TgGenerator>> names = {{"tg_simple", TgGenerator::kTgSimple},
                                                                         {"per_leg", TgGenerator::kPerLeg}};
  return names;
}

const std::vector<std::pair<std::string, LegCoupling>>& LegCouplingNames() {
  static const std::vector<std::pair<std::string, LegCoupling>> names = {{"all_coupled", LegCoupling::kAllCoupled},
                                                                         {"front_back", LegCoupling::kFrontBack},
                                                                         {"left_right", LegCoupling::kLeftRight},
                                                                         {"diagonal", LegCoupling::kDiagonal},
                                                                         {"decoupled", LegCoupling::kDecoupled}};
  return names;
}

const char* LegCouplingName(LegCoupling c) {
  for (const auto& [name, e] : LegCouplingNames())
    if (e == c) return name.c_str();
  return "?";
}

std::array<int, 4> LegGroups(LegCoupling c) {
  switch (c) {
    case LegCoupling::kAllCoupled: return {0, 0, 0, 0};
    case LegCoupling::kFrontBack: return {0, 1, 0, 1};
    case LegCoupling::kLeftRight: return {0, 0, 1, 1};
    case LegCoupling::kDiagonal: return {0, 1, 1, 0};
    case LegCoupling::kDecoupled: return {0, 1, 2, 3};
  }
  return {0, 1, 2, 3};
}

int GroupCount(LegCoupling c) {
  const auto g = LegGroups(c);
  return *std::max_element(g.begin(), g.end()) + 1;
}

PmtgOptions PmtgOptions::PerLegDefaults() {
  PmtgOptions o;
  o.generator = TgGenerator::kPerLeg;
  o.residual_range = 0.15;
  return o;
}

int PmtgOptions::ParameterCount() const {
  if (generator == TgGenerator::kPerLeg) return 8;
  return GroupCount(integrator_coupling) + 1 + GroupCount(walking_height_coupling) + (variable_swing_stance ? 1 : 0);
}

std::optional<Eigen::Vector4d> GaitPhaseOffsets(const std::string& name) {
  if (name == "walk") return Eigen::Vector4d(0, 0.25, 0.5, 0.75);
  if (name == "trot") return Eigen::Vector4d(0, 0.5, 0.5, 0);
  if (name == "bound") return Eigen::Vector4d(0, 0.5, 0, 0.5);
  if (name == "pace") return Eigen::Vector4d(0, 0, 0.5, 0.5);
  if (name == "pronk") return Eigen::Vector4d(0, 0, 0, 0);
  return std::nullopt;
}

std::vector<std::string> GaitNames() { return {"walk", "trot", "bound", "pace", "pronk"}; }

bool PmtgOptions::IsValid(std::string* error) const {
  std::string local;
  std::string* e = error ? error : &local;
  if (!(control_period_s > 0) || !Finite(control_period_s)) {
    *e = fmt::format("control_period_s: {} must be positive", control_period_s);
    return false;
  }
  for (int l = 0; l < kNumLegs; ++l) {
    const double o = leg_phase_offsets[l];
    if (!(o >= 0 && o < 1)) {
      *e = fmt::format("leg_phase_offsets[{}]: {} is not in [0, 1)", l, o);
      return false;
    }
  }
  if (generator == TgGenerator::kPerLeg) {
    // Phases only move forward: a negative frequency would run the gait
    // backwards through the asymmetric integrator, which is not defined.
    if (!CheckRange(frequency_hz, "frequency_hz", 0.0, e)) return false;
    if (!CheckRange(intensity, "intensity", 0.0, e)) return false;
  } else {
    const double inf = std::numeric_limits<double>::infinity();
    if (!CheckBounds(time_scale_hz, "time_scale_hz", 0.0, inf, e)) return false;
    if (!CheckBounds(tg_intensity, "intensity", 0.0, inf, e)) return false;
    if (!CheckBounds(tg_walking_height, "walking_height", -inf, inf, e)) return false;
    if (!CheckBounds(swing_stance_bounds, "swing_stance_bounds", 0.2, 5.0, e)) return false;
    const std::pair<const char*, double> caps[] = {{"intensity_rate_cap", intensity_rate_cap},
                                                   {"swing_stance_rate_cap", swing_stance_rate_cap},
                                                   {"walking_height_rate_cap", walking_height_rate_cap}};
    for (const auto& [name, v] : caps)
      if (!(v > 0) || !Finite(v)) {
        *e = fmt::format("{}: {} must be finite and > 0", name, v);
        return false;
      }
    if (filter_order < 0 || filter_order > 2) {
      *e = fmt::format("filter_order: {} is not 0 (off), 1 or 2", filter_order);
      return false;
    }
    if (filter_order > 0 && !(filter_cutoff_hz > 0 && filter_cutoff_hz < 0.5 / control_period_s)) {
      *e = fmt::format("filter_cutoff_hz: {} is not in (0, {}) (the control rate's Nyquist frequency)",
                       filter_cutoff_hz, 0.5 / control_period_s);
      return false;
    }
    if (ParameterCount() > 8) {
      *e = fmt::format(
          "walking_height_coupling: {} integrators + 1 intensity + {} walking heights{} make {} TG parameters, more "
          "than the 8 outputs",
          GroupCount(integrator_coupling), GroupCount(walking_height_coupling),
          variable_swing_stance ? " + 1 swing/stance ratio" : "", ParameterCount());
      return false;
    }
  }
  if (!(swing_stance_ratio >= 0.2 && swing_stance_ratio <= 5.0)) {
    *e = fmt::format("swing_stance_ratio: {} is not in [0.2, 5]", swing_stance_ratio);
    return false;
  }
  const std::pair<const char*, double> finite[] = {{"walking_height", walking_height},
                                                   {"swing_amplitude", swing_amplitude},
                                                   {"lift_amplitude", lift_amplitude},
                                                   {"stance_amplitude", stance_amplitude}};
  for (const auto& [name, v] : finite) {
    if (!Finite(v)) {
      *e = fmt::format("{}: {} is not finite", name, v);
      return false;
    }
  }
  if (!(residual_range >= 0) || !Finite(residual_range)) {
    *e = fmt::format("residual_range: {} must be finite and >= 0", residual_range);
    return false;
  }
  if (!(frequency_coupling >= 0 && frequency_coupling <= 1)) {
    *e = fmt::format("frequency_coupling: {} is not in [0, 1]", frequency_coupling);
    return false;
  }
  return true;
}

double AdvancePhase(double phase, double cycles, double ratio) {
  // Phase per cycle in each half, so that stance lasts ratio / (1 + ratio) of
  // a cycle and swing 1 / (1 + ratio): pi / (ratio / (1 + ratio)), and so on.
  const double stance_rate = std::numbers::pi * (1 + ratio) / ratio;  // rad per cycle
  const double swing_rate = std::numbers::pi * (1 + ratio);
  double left = cycles;
  // Each pass either uses up `left` or crosses into the other half; the step
  // is small (f dt << 1), so this runs once or twice.
  while (left > 0) {
    const bool stance = phase < std::numbers::pi;
    const double rate = stance ? stance_rate : swing_rate;
    const double end = stance ? std::numbers::pi : kTwoPi;
    const double to_end = (end - phase) / rate;  // cycles to the end of this half
    if (left < to_end) {
      phase += left * rate;
      left = 0;
    } else {
      phase = stance ? std::numbers::pi : 0.0;
      left -= to_end;
    }
  }
  if (phase >= kTwoPi) phase -= kTwoPi;  // rounding at the very end of swing
  return phase;
}

void TrajectoryGeneratorPose(const PmtgOptions& o, double phase, double intensity, double* swing, double* extension) {
  const double s = std::sin(phase), c = std::cos(phase);
  const double a = phase < std::numbers::pi ? o.stance_amplitude : o.lift_amplitude;
  *swing = intensity * o.swing_amplitude * c;
  *extension = o.walking_height - intensity * a * s;
}

TgParameters MapTgParameters(const PmtgOptions& o, const Eigen::Ref<const Vec16>& u) {
  TgParameters p;
  if (o.generator == TgGenerator::kTgSimple) {
    const auto ig = LegGroups(o.integrator_coupling), wg = LegGroups(o.walking_height_coupling);
    const int ni = GroupCount(o.integrator_coupling), nw = GroupCount(o.walking_height_coupling);
    const double intensity = MapUnitToBounds(u[8 + ni], o.tg_intensity);
    for (int l = 0; l < kNumLegs; ++l) {
      p.frequency_hz[l] = MapUnitToBounds(u[8 + ig[l]], o.time_scale_hz);
      p.intensity[l] = intensity;
      p.walking_height[l] = MapUnitToBounds(u[9 + ni + wg[l]], o.tg_walking_height);
    }
    p.swing_stance_ratio =
        o.variable_swing_stance ? MapUnitToBounds(u[9 + ni + nw], o.swing_stance_bounds) : o.swing_stance_ratio;
    return p;
  }
  p.walking_height.setConstant(o.walking_height);
  p.swing_stance_ratio = o.swing_stance_ratio;
  for (int l = 0; l < kNumLegs; ++l) {
    p.frequency_hz[l] = MapUnitToRange(u[8 + l], o.frequency_hz);
    p.intensity[l] = MapUnitToRange(u[12 + l], o.intensity);
  }
  const double c = o.frequency_coupling;
  if (c > 0) {
    const double mean = p.frequency_hz.mean();
    // At c = 1 this is exactly the mean (0 * f = 0 for the finite f here).
    for (int l = 0; l < kNumLegs; ++l) p.frequency_hz[l] = (1 - c) * p.frequency_hz[l] + c * mean;
  }
  return p;
}

PmtgBounds ComputePmtgBounds(const PmtgOptions& o) {
  const bool simple = o.generator == TgGenerator::kTgSimple;
  const double imax = simple ? o.tg_intensity.max : o.intensity.max;
  const double h_lo = simple ? o.tg_walking_height.min : o.walking_height;
  const double h_hi = simple ? o.tg_walking_height.max : o.walking_height;
  const double r = o.residual_range;
  PmtgBounds b;
  b.max_abs_swing = imax * std::abs(o.swing_amplitude) + r;
  // Extension deviation -I A sin(phi): in stance sin >= 0, in swing sin <= 0,
  // so each half spans [0, -imax A] or [0, imax A] (whichever is ordered).
  const double stance_extreme = -imax * o.stance_amplitude;
  const double swing_extreme = imax * o.lift_amplitude;
  b.min_extension = h_lo - r + std::min({0.0, stance_extreme, swing_extreme});
  b.max_extension = h_hi + r + std::max({0.0, stance_extreme, swing_extreme});
  // LegToMotorAngles: pi - (pi/4)(extension + 1.5) +- (pi/4) swing.
  const double q = std::numbers::pi / 4;
  b.min_motor_angle_rad = std::numbers::pi - q * (b.max_extension + 1.5) - q * b.max_abs_swing;
  b.max_motor_angle_rad = std::numbers::pi - q * (b.min_extension + 1.5) + q * b.max_abs_swing;
  return b;
}

Pmtg::Pmtg(const PmtgOptions& options, const std::string& source) : options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw FieldError(source, 0, error, "pmtg.");
  if (options_.generator == TgGenerator::kTgSimple && options_.filter_order > 0) {
    // Butterworth low-pass by the bilinear transform with pre-warping (as
    // scipy.signal.butter designs it): K = tan(pi fc / fs).
    const double k = std::tan(std::numbers::pi * options_.filter_cutoff_hz * options_.control_period_s);
    if (options_.filter_order == 1) {
      filter_b_[0] = filter_b_[1] = k / (1 + k);
      filter_a_[1] = (k - 1) / (k + 1);
    } else {
      const double n = 1 / (1 + std::sqrt(2.0) * k + k * k);
      filter_b_[0] = filter_b_[2] = k * k * n;
      filter_b_[1] = 2 * k * k * n;
      filter_a_[1] = 2 * (k * k - 1) * n;
      filter_a_[2] = (1 - std::sqrt(2.0) * k + k * k) * n;
    }
  }
}

PmtgState Pmtg::InitialState() const {
  const PmtgOptions& o = options_;
  PmtgState s;
  for (int l = 0; l < kNumLegs; ++l) {
    s.phase_rad[l] = kTwoPi * o.leg_phase_offsets[l];
    s.sin_phase[l] = std::sin(s.phase_rad[l]);
    s.cos_phase[l] = std::cos(s.phase_rad[l]);
  }
  if (o.generator == TgGenerator::kTgSimple) {
    // Each integrator starts at the phase of the first leg in its group; the
    // public leg controller starts at intensity 1 and walking height 0 rad.
    const auto g = LegGroups(o.integrator_coupling);
    for (int l = kNumLegs - 1; l >= 0; --l) s.integrator_phase_rad[g[l]] = s.phase_rad[l];
    s.walking_height.setConstant(ExtensionOfPublicWalkingHeight(0.0));
    s.intensity = 1.0;
    s.swing_stance_ratio = o.swing_stance_ratio;
  }
  return s;
}

void Pmtg::Observe(const PmtgState& s, Eigen::Ref<Eigen::VectorXd> out) const {
  HRLQ_CHECK(out.size() == kPmtgStateDim, fmt::format("PMTG observation needs 8 entries, got {}", out.size()));
  for (int l = 0; l < kNumLegs; ++l) {
    out[2 * l] = s.sin_phase[l];
    out[2 * l + 1] = s.cos_phase[l];
  }
}

Vec16 Pmtg::Filter(const Vec16& x, PmtgState* s) const {
  const double* b = filter_b_;
  const double* a = filter_a_;
  Vec16 y = b[0] * x + b[1] * s->filter_in1 - a[1] * s->filter_out1;
  if (options_.filter_order == 2) y += b[2] * s->filter_in2 - a[2] * s->filter_out2;
  s->filter_in2 = s->filter_in1;
  s->filter_in1 = x;
  s->filter_out2 = s->filter_out1;
  s->filter_out1 = y;
  return y;
}

PmtgOutput Pmtg::StepTgSimple(const Eigen::Ref<const Vec16>& u_in, PmtgState* s) const {
  const PmtgOptions& o = options_;
  PmtgOutput out;
  // NaN outputs act as 0: a broken policy must not send NaN to the motors.
  Vec16 u;
  for (int i = 0; i < kPmtgActionDim; ++i) u[i] = std::isnan(u_in[i]) ? 0.0 : Clip1(u_in[i]);
  if (o.filter_order > 0) u = Filter(u, s);
  const TgParameters target = MapTgParameters(o, u);
  // The public leg controller's rate limits: a parameter rises by at most
  // its cap per step and falls freely (walking height: "rises" = taller,
  // i.e. a smaller extension here).
  s->swing_stance_ratio += std::min(o.swing_stance_rate_cap, target.swing_stance_ratio - s->swing_stance_ratio);
  s->intensity += std::min(o.intensity_rate_cap, target.intensity[0] - s->intensity);
  for (int l = 0; l < kNumLegs; ++l)
    s->walking_height[l] -= std::min(o.walking_height_rate_cap, s->walking_height[l] - target.walking_height[l]);
  out.tg = target;
  out.tg.intensity.setConstant(s->intensity);
  out.tg.walking_height = s->walking_height;
  out.tg.swing_stance_ratio = s->swing_stance_ratio;
  const double ratio = s->swing_stance_ratio;
  // Integrators advance by their time scale; each leg sits at its initial
  // offset (a fraction of a cycle, taken in [0, 1)) ahead of its integrator.
  const auto g = LegGroups(o.integrator_coupling);
  const int ni = GroupCount(o.integrator_coupling);
  Eigen::Vector4d rate = Eigen::Vector4d::Zero();
  for (int l = 0; l < kNumLegs; ++l) rate[g[l]] = target.frequency_hz[l];
  for (int k = 0; k < ni; ++k)
    s->integrator_phase_rad[k] = AdvancePhase(s->integrator_phase_rad[k], rate[k] * o.control_period_s, ratio);
  for (int l = 0; l < kNumLegs; ++l) {
    double offset = o.leg_phase_offsets[l] - o.leg_phase_offsets[FirstLegOfGroup(g, g[l])];
    if (offset < 0) offset += 1;
    const double phase =
        offset > 0 ? AdvancePhase(s->integrator_phase_rad[g[l]], offset, ratio) : s->integrator_phase_rad[g[l]];
    const double sn = std::sin(phase), cs = std::cos(phase);
    s->phase_rad[l] = phase;
    s->sin_phase[l] = sn;
    s->cos_phase[l] = cs;
    const double a = phase < std::numbers::pi ? o.stance_amplitude : o.lift_amplitude;
    out.tg_pose.swing[l] = s->intensity * o.swing_amplitude * cs;
    out.tg_pose.extension[l] = s->walking_height[l] - s->intensity * a * sn;
    out.residual.swing[l] = o.residual_range * Clip1(u[2 * l]);
    out.residual.extension[l] = o.residual_range * Clip1(u[2 * l + 1]);
  }
  out.legs.swing = out.tg_pose.swing + out.residual.swing;
  out.legs.extension = out.tg_pose.extension + out.residual.extension;
  out.motor_angles = LegToMotorAngles(out.legs);
  return out;
}

PmtgOutput Pmtg::Step(const Eigen::Ref<const Vec16>& u, PmtgState* s) const {
  const PmtgOptions& o = options_;
  if (o.generator == TgGenerator::kTgSimple) return StepTgSimple(u, s);
  PmtgOutput out;
  out.tg = MapTgParameters(o, u);
  for (int l = 0; l < kNumLegs; ++l) {
    const double phase =
        AdvancePhase(s->phase_rad[l], out.tg.frequency_hz[l] * o.control_period_s, o.swing_stance_ratio);
    const double sn = std::sin(phase), cs = std::cos(phase);
    s->phase_rad[l] = phase;
    s->sin_phase[l] = sn;
    s->cos_phase[l] = cs;
    const double a = phase < std::numbers::pi ? o.stance_amplitude : o.lift_amplitude;
    const double intensity = out.tg.intensity[l];
    // Same formula as TrajectoryGeneratorPose, reusing sin and cos.
    out.tg_pose.swing[l] = intensity * o.swing_amplitude * cs;
    out.tg_pose.extension[l] = o.walking_height - intensity * a * sn;
    // NaN outputs act as 0 (like MapUnitToRange): a broken policy must not
    // send NaN to the motors.
    const double us = std::isnan(u[2 * l]) ? 0.0 : Clip1(u[2 * l]);
    const double ue = std::isnan(u[2 * l + 1]) ? 0.0 : Clip1(u[2 * l + 1]);
    out.residual.swing[l] = o.residual_range * us;
    out.residual.extension[l] = o.residual_range * ue;
  }
  out.legs.swing = out.tg_pose.swing + out.residual.swing;
  out.legs.extension = out.tg_pose.extension + out.residual.extension;
  out.motor_angles = LegToMotorAngles(out.legs);
  return out;
}

void Pmtg::MirrorAction(Eigen::Ref<Eigen::VectorXd> u) const {
  HRLQ_CHECK(u.size() == kPmtgActionDim, fmt::format("PMTG action needs 16 entries, got {}", u.size()));
  const PmtgOptions& o = options_;
  for (int leg = 0; leg < 2; ++leg)
    for (int j = 0; j < 2; ++j) std::swap(u[2 * leg + j], u[2 * (leg + 2) + j]);
  if (o.generator == TgGenerator::kPerLeg) {
    // Frequency per leg, then intensity per leg.
    for (int leg = 0; leg < 2; ++leg) {
      std::swap(u[2 * kNumLegs + leg], u[2 * kNumLegs + leg + 2]);
      std::swap(u[3 * kNumLegs + leg], u[3 * kNumLegs + leg + 2]);
    }
    return;
  }
  // Each group's parameter goes to the group of its legs' mirror images.
  const auto permute = [&](LegCoupling c, int first) {
    const auto g = LegGroups(c);
    const int n = GroupCount(c);
    Eigen::Vector4d v = Eigen::Vector4d::Zero();
    for (int k = 0; k < n; ++k) v[k] = u[first + k];
    for (int l = 0; l < kNumLegs; ++l) {
      HRLQ_CHECK(g[MirrorLeg(l)] == g[MirrorLeg(FirstLegOfGroup(g, g[l]))],
                 std::string("coupling ") + LegCouplingName(c) + " is not mirror-closed");
      u[first + g[MirrorLeg(l)]] = v[g[l]];
    }
  };
  const int ni = GroupCount(o.integrator_coupling);
  permute(o.integrator_coupling, 8);
  permute(o.walking_height_coupling, 9 + ni);
}

std::vector<std::string> Pmtg::OutputNames() const {
  const PmtgOptions& o = options_;
  std::vector<std::string> names;
  for (int l = 0; l < kNumLegs; ++l) {
    names.push_back(fmt::format("residual.swing[{}]", l));
    names.push_back(fmt::format("residual.extension[{}]", l));
  }
  if (o.generator == TgGenerator::kPerLeg) {
    for (int l = 0; l < kNumLegs; ++l) names.push_back(fmt::format("frequency_hz[{}]", l));
    for (int l = 0; l < kNumLegs; ++l) names.push_back(fmt::format("intensity[{}]", l));
    return names;
  }
  for (int k = 0; k < GroupCount(o.integrator_coupling); ++k) names.push_back(fmt::format("time_scale_hz[{}]", k));
  names.push_back("intensity");
  for (int k = 0; k < GroupCount(o.walking_height_coupling); ++k) names.push_back(fmt::format("walking_height[{}]", k));
  if (o.variable_swing_stance) names.push_back("swing_stance_ratio");
  while (names.size() < static_cast<size_t>(kPmtgActionDim)) names.push_back("unused");
  return names;
}

}  // namespace hrlq
