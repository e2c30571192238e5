#include "sim/motor_model.h"

#include <algorithm>
#include <cmath>

namespace hrlq {

double TorqueFromCurrent(const MotorOptions& m, double c) {
  const auto& xs = m.current_table_a;
  const auto& ys = m.torque_table_nm;
  if (c <= xs.front()) return ys.front();
  if (c >= xs.back()) return ys.back();
  const auto it = std::upper_bound(xs.begin(), xs.end(), c);
  const size_t i = static_cast<size_t>(it - xs.begin());
  const double t = (c - xs[i - 1]) / (xs[i] - xs[i - 1]);
  return ys[i - 1] + t * (ys[i] - ys[i - 1]);
}

MotorOutput MotorTorque(const MotorOptions& m, double q_cmd, double q_obs, double qdot_obs, double qdot_true) {
  MotorOutput out;
  out.pwm = std::clamp(-m.kp * (q_obs - q_cmd) - m.kd * qdot_obs, -1.0, 1.0);
  out.observed_torque_nm = std::clamp(m.torque_constant_nm_per_a * out.pwm * m.voltage_v / m.resistance_ohm,
                                      -m.observed_torque_limit_nm, m.observed_torque_limit_nm);
  const double v_net = std::clamp(out.pwm * m.voltage_v - (m.torque_constant_nm_per_a + m.viscous_damping) * qdot_true,
                                  -m.voltage_clip_v, m.voltage_clip_v);
  out.current_a = v_net / m.resistance_ohm;
  const double sign = out.current_a > 0 ? 1.0 : (out.current_a < 0 ? -1.0 : 0.0);
  out.torque_nm = m.strength_ratio * sign * TorqueFromCurrent(m, std::abs(out.current_a));
  return out;
}

}  // namespace hrlq
