#include "sim/open_loop_gait.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace hrlq {

bool SineGaitOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(std::isfinite(frequency_hz) && frequency_hz > 0 && frequency_hz <= 10))
    return fail(fmt::format("gait.frequency_hz = {}: must be in (0, 10]", frequency_hz));
  if (!(std::isfinite(swing_amplitude) && std::abs(swing_amplitude) <= 1.5))
    return fail("gait.swing_amplitude: must be in [-1.5, 1.5]");
  if (!(std::isfinite(extension_amplitude) && std::abs(extension_amplitude) <= 1.0))
    return fail("gait.extension_amplitude: must be in [-1, 1]");
  if (!(std::isfinite(extension_offset) && std::abs(extension_offset) <= 1.5))
    return fail("gait.extension_offset: must be in [-1.5, 1.5]");
  if (!(std::isfinite(ramp_s) && ramp_s >= 0)) return fail("gait.ramp_s: must be >= 0");
  if (!(std::isfinite(turn_bias) && std::abs(turn_bias) <= 1)) return fail("gait.turn_bias: must be in [-1, 1]");
  return true;
}

Vec8 SineGaitCommand(const SineGaitOptions& o, double t) {
  const double ramp = o.ramp_s > 0 ? std::clamp(t / o.ramp_s, 0.0, 1.0) : 1.0;
  const double phase = 2 * M_PI * o.frequency_hz * t;
  // Leg order: front-left, back-left, front-right, back-right.
  static constexpr double kPairOffset[4] = {0, M_PI, M_PI, 0};
  static constexpr double kSide[4] = {1, 1, -1, -1};  // +1 left legs
  LegPose p;
  for (int l = 0; l < 4; ++l) {
    const double s = std::sin(phase + kPairOffset[l]);
    const double swing_amp = o.swing_amplitude * (1 - kSide[l] * o.turn_bias);
    p.swing[l] = ramp * swing_amp * s;
    p.extension[l] = o.extension_offset + ramp * o.extension_amplitude * s;
  }
  return LegToMotorAngles(p);
}

}  // namespace hrlq
