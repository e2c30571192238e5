#include "control/pmtg.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace hrlq {
namespace {
constexpr double kPi = M_PI;
constexpr double kTwoPi = 2 * M_PI;

double Clip1(double u) { return std::clamp(u, -1.0, 1.0); }

bool Finite(double v) { return std::isfinite(v); }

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
  // Phases only move forward: a negative frequency would run the gait backwards
  // through the asymmetric integrator, which is not defined.
  if (!CheckRange(frequency_hz, "frequency_hz", 0.0, e)) return false;
  if (!CheckRange(intensity, "intensity", 0.0, e)) return false;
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
  const double stance_rate = kPi * (1 + ratio) / ratio;  // rad per cycle
  const double swing_rate = kPi * (1 + ratio);
  double left = cycles;
  // Each pass either uses up `left` or crosses into the other half; the step
  // is small (f dt << 1), so this runs once or twice.
  while (left > 0) {
    const bool stance = phase < kPi;
    const double rate = stance ? stance_rate : swing_rate;
    const double end = stance ? kPi : kTwoPi;
    const double to_end = (end - phase) / rate;  // cycles to the end of this half
    if (left < to_end) {
      phase += left * rate;
      left = 0;
    } else {
      phase = stance ? kPi : 0.0;
      left -= to_end;
    }
  }
  if (phase >= kTwoPi) phase -= kTwoPi;  // rounding at the very end of swing
  return phase;
}

void TrajectoryGeneratorPose(const PmtgOptions& o, double phase, double intensity, double* swing, double* extension) {
  const double s = std::sin(phase), c = std::cos(phase);
  const double a = phase < kPi ? o.stance_amplitude : o.lift_amplitude;
  *swing = intensity * o.swing_amplitude * c;
  *extension = o.walking_height - intensity * a * s;
}

TgParameters MapTgParameters(const PmtgOptions& o, const Eigen::Ref<const Vec16>& u) {
  TgParameters p;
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
  const double imax = o.intensity.max;
  const double r = o.residual_range;
  PmtgBounds b;
  b.max_abs_swing = imax * std::abs(o.swing_amplitude) + r;
  // Extension deviation -I A sin(phi): in stance sin >= 0, in swing sin <= 0,
  // so each half spans [0, -imax A] or [0, imax A] (whichever is ordered).
  const double stance_extreme = -imax * o.stance_amplitude;
  const double swing_extreme = imax * o.lift_amplitude;
  b.min_extension = o.walking_height - r + std::min({0.0, stance_extreme, swing_extreme});
  b.max_extension = o.walking_height + r + std::max({0.0, stance_extreme, swing_extreme});
  // LegToMotorAngles: pi - (pi/4)(extension + 1.5) +- (pi/4) swing.
  const double q = kPi / 4;
  b.min_motor_angle_rad = kPi - q * (b.max_extension + 1.5) - q * b.max_abs_swing;
  b.max_motor_angle_rad = kPi - q * (b.min_extension + 1.5) + q * b.max_abs_swing;
  return b;
}

Pmtg::Pmtg(const PmtgOptions& options, const std::string& source) : options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) {
    const auto colon = error.find(':');
    throw InputError(source, 0, "pmtg." + error.substr(0, colon),
                     colon == std::string::npos ? error : error.substr(colon + 2));
  }
}

PmtgState Pmtg::InitialState() const {
  PmtgState s;
  for (int l = 0; l < kNumLegs; ++l) {
    s.phase_rad[l] = kTwoPi * options_.leg_phase_offsets[l];
    s.sin_phase[l] = std::sin(s.phase_rad[l]);
    s.cos_phase[l] = std::cos(s.phase_rad[l]);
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

PmtgOutput Pmtg::Step(const Eigen::Ref<const Vec16>& u, PmtgState* s) const {
  const PmtgOptions& o = options_;
  PmtgOutput out;
  out.tg = MapTgParameters(o, u);
  for (int l = 0; l < kNumLegs; ++l) {
    const double phase =
        AdvancePhase(s->phase_rad[l], out.tg.frequency_hz[l] * o.control_period_s, o.swing_stance_ratio);
    const double sn = std::sin(phase), cs = std::cos(phase);
    s->phase_rad[l] = phase;
    s->sin_phase[l] = sn;
    s->cos_phase[l] = cs;
    const double a = phase < kPi ? o.stance_amplitude : o.lift_amplitude;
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

}  // namespace hrlq
