#include "sim/motor_commands.h"

#include <fmt/format.h>

#include <cmath>

#include "core/atomic_file.h"
#include "core/checks.h"
#include "core/csv.h"
#include "core/error.h"

namespace hrlq {

std::vector<std::string> MotorColumnNames() {
  std::vector<std::string> names;
  for (const char* j : MinitaurLayout::kMotorJointNames) {
    std::string s = j;
    names.push_back(s.substr(0, s.size() - std::string("_joint").size()));
  }
  return names;
}

Vec8 MotorCommandTable::At(double t) const {
  // Last row with t_s <= t (a nanosecond of slack for float control times).
  auto it = std::upper_bound(t_s.begin(), t_s.end(), t + 1e-9);
  if (it == t_s.begin()) return Vec8::Constant(MinitaurLayout::kResetMotorAngle);
  return angles[static_cast<size_t>(it - t_s.begin()) - 1];
}

MotorCommandTable ParseMotorCommands(const std::string& text, const std::string& source) {
  const auto names = MotorColumnNames();
  // Other columns are ignored, as documented (a log's extra fields, notes).
  auto motor_column = [&names](const std::string& h) {
    for (size_t k = 0; k < names.size(); ++k)
      if (h == names[k] || h == names[k] + "_joint" || h == fmt::format("m{}", k)) return true;
    return false;
  };
  const CsvTable table = ParseNumericCsv(text, source, {"t"}, {}, {}, motor_column);
  std::array<size_t, 8> col{};
  for (int k = 0; k < 8; ++k) {
    const std::vector<std::string> candidates = {names[k], names[k] + "_joint", fmt::format("m{}", k)};
    int found = -1;
    for (const auto& c : candidates)
      if (table.HasColumn(c)) {
        if (found >= 0) throw InputError(source, 1, c, fmt::format("motor {} is given by two columns", k));
        found = static_cast<int>(table.Column(c));
      }
    if (found < 0)
      throw InputError(source, 1, names[k],
                       fmt::format("missing motor column (name it {}, {}_joint or m{})", names[k], names[k], k));
    col[k] = static_cast<size_t>(found);
  }
  if (table.rows.empty()) throw InputError(source, 1, "", "no command rows");
  MotorCommandTable out;
  out.source = source;
  const size_t tc = table.Column("t");
  for (size_t r = 0; r < table.rows.size(); ++r) {
    const auto& row = table.rows[r];
    const int line = table.line_of_row[r];
    if (row[tc] < 0) throw InputError(source, line, "t", "time must be >= 0");
    if (row[tc] + 1.0 > kMaxSimDurationS)
      throw InputError(source, line, "t",
                       fmt::format("{} s is too late: a run simulates at most {} s (the last t + 1 s)",
                                   CompactNumber(row[tc]), CompactNumber(kMaxSimDurationS)));
    if (!out.t_s.empty() && !(row[tc] > out.t_s.back()))
      throw InputError(source, line, "t", fmt::format("times must increase ({} after {})", row[tc], out.t_s.back()));
    Vec8 a;
    for (int k = 0; k < 8; ++k) {
      a[k] = row[col[k]];
      if (std::abs(a[k]) > 2 * M_PI)
        throw InputError(source, line, table.header[col[k]],
                         fmt::format("motor angle {} rad is outside [-2 pi, 2 pi] (degrees given?)", a[k]));
    }
    out.t_s.push_back(row[tc]);
    out.angles.push_back(a);
  }
  return out;
}

MotorCommandTable LoadMotorCommands(const std::string& path) {
  return ParseMotorCommands(ReadFileOrThrow(path, InputKind::kTable), path);
}

void RunOpenLoop(MinitaurSim& sim, const std::function<Vec8(double)>& command, double duration_s, std::ostream& out,
                 const std::function<bool(const MinitaurSim&)>& on_step) {
  std::vector<std::string> header = {"t", "x", "y", "z", "roll", "pitch", "yaw"};
  for (const auto& n : MotorColumnNames()) header.push_back(n);
  CsvWriter w(out, header);
  auto log = [&] {
    const BaseState b = sim.TrueBase();
    const Eigen::Vector3d rpy = sim.TrueRollPitchYaw();
    const Vec8 q = sim.TrueMotorAngles();
    std::array<double, 15> row = {sim.time_s(), b.position.x(), b.position.y(), b.position.z(), rpy[0], rpy[1], rpy[2]};
    for (int k = 0; k < 8; ++k) row[7 + k] = q[k];
    w.Row(row);
  };
  log();
  const int64_t steps = std::llround(duration_s / sim.options().control_period_s);
  for (int64_t i = 0; i < steps; ++i) {
    sim.Step(command(sim.time_s()));
    log();
    if (on_step && !on_step(sim)) break;
  }
}

}  // namespace hrlq
