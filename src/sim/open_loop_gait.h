#pragma once
// Built-in open-loop gaits (no feedback), for `hrl sim --gait` and for the
// fidelity study. A sine trot in leg space: diagonal legs (front-left with
// back-right, back-left with front-right) move together, half a cycle apart
// from the other pair; swing and extension follow sines in phase, so that the
// leg is long while it sweeps back (stance) and short while it swings forward.
#include <string>

#include "sim/leg_model.h"

namespace hrlq {

struct SineGaitOptions {
  double frequency_hz = 2.0;     // cycles per second
  double swing_amplitude = 0.5;  // leg-model swing units
  double extension_amplitude = 0.3;
  double extension_offset = 0.5;  // the reset pose's extension
  double ramp_s = 0.5;            // amplitudes ramp up linearly over this time
  // Swing-amplitude bias between the left and right legs (+ turns left).
  double turn_bias = 0.0;

  bool IsValid(std::string* error) const;
};

// Motor commands (motor convention) at time t >= 0.
Vec8 SineGaitCommand(const SineGaitOptions& o, double t_s);

}  // namespace hrlq
