#pragma once
// Open-loop motor commands: a table read from CSV, replayed with zero-order
// hold, and the per-control-step log of `hrl sim`.
//
// Commands file: CSV with a header; a column `t` (s, strictly increasing,
// >= 0) and the 8 motor angles (rad) in the public environment's motor order
// and sign convention (joint angle times the motor's direction sign: the reset
// pose is pi/2 for every motor). Motor columns are named after the motors,
// with or without the "_joint" suffix (motor_front_leftL[_joint], ...), or
// m0 ... m7 in motor order. Other columns are ignored. Each command holds from
// its time until the next one; before the first, the reset pose is held.
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "core/limits.h"
#include "sim/minitaur_sim.h"

namespace hrlq {

struct MotorCommandTable {
  std::string source;
  std::vector<double> t_s;
  std::vector<Vec8> angles;  // motor convention, rad

  // Zero-order hold at time t (reset pose before the first row).
  Vec8 At(double t_s) const;
  double last_time_s() const { return t_s.empty() ? 0.0 : t_s.back(); }
};

// Throws InputError naming the file, line and column on bad input.
MotorCommandTable LoadMotorCommands(const std::string& csv_path);
MotorCommandTable ParseMotorCommands(const std::string& text, const std::string& source);

// Column names of the 8 motors (without "_joint"), motor order.
std::vector<std::string> MotorColumnNames();

// Runs `command(t)` at every control step for `duration_s` after Reset() and
// writes one row per control step (t = 0 included): t, x, y, z, roll, pitch,
// yaw, the 8 motor angles. Position is the base link origin, angles true
// (not delayed). `on_step` (optional) sees the sim after each step and may stop
// the run by returning false.
// The longest open-loop run, s: the bound of `hrl sim --duration` and of a
// command file's implied duration (its last t + 1 s).
inline constexpr double kMaxSimDurationS = kMaxEpisodeS;  // core/limits.h

void RunOpenLoop(MinitaurSim& sim, const std::function<Vec8(double)>& command, double duration_s, std::ostream& out,
                 const std::function<bool(const MinitaurSim&)>& on_step = {});

}  // namespace hrlq
