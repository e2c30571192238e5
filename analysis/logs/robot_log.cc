#include "logs/robot_log.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/atomic_file.h"
#include "core/checks.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/limits.h"
#include "minitaur_log.pb.h"

namespace hrlq::logs {
namespace pb = robotics::reinforcement_learning::minitaur::envs;

namespace {

[[noreturn]] void Fail(const std::string& source, int step, const std::string& problem) {
  throw InputError(source, 0, fmt::format("step {}", step), problem);
}

Eigen::Vector3d Vec(const robotics::messages::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

void SetVec(const Eigen::Vector3d& v, robotics::messages::Vector3d* out) {
  out->set_x(v.x());
  out->set_y(v.y());
  out->set_z(v.z());
}

bool AllFinite(const RobotLogStep& s) {
  return std::isfinite(s.t_s) && s.base_position.allFinite() && s.base_rpy.allFinite() && s.base_rpy_rate.allFinite() &&
         s.angle.allFinite() && s.velocity.allFinite() && s.torque.allFinite() && s.action.allFinite();
}

// Protocol-buffer wire format, enough to count fields without parsing:
// tag = varint (field << 3 | wire type); type 0 varint, 1 8 bytes, 2 length
// + bytes, 5 4 bytes. False if the bytes end early or use another type (the
// parser then reports them).
struct Wire {
  const uint8_t* p;
  const uint8_t* end;
  bool Varint(uint64_t* v) {
    *v = 0;
    for (int shift = 0; shift < 64 && p < end; shift += 7) {
      const uint8_t b = *p++;
      *v |= static_cast<uint64_t>(b & 0x7f) << shift;
      if (!(b & 0x80)) return true;
    }
    return false;
  }
  // Next field: its number, and for a length-delimited one its bytes.
  bool Next(uint64_t* field, Wire* sub) {
    uint64_t tag = 0, n = 0;
    if (!Varint(&tag)) return false;
    *field = tag >> 3;
    *sub = Wire{p, p};
    switch (tag & 7) {
      case 0: return Varint(&n);
      case 1: n = 8; break;
      case 5: n = 4; break;
      case 2:
        if (!Varint(&n)) return false;
        break;
      default: return false;
    }
    if (n > static_cast<uint64_t>(end - p)) return false;
    if ((tag & 7) == 2) *sub = Wire{p, p + n};
    p += n;
    return true;
  }
};

// Memory bound: the steps (field 1) and each step's motor states (its field
// 5) are counted before anything is allocated.
void CheckCounts(const std::string& bytes, const std::string& source) {
  Wire top{reinterpret_cast<const uint8_t*>(bytes.data()),
           reinterpret_cast<const uint8_t*>(bytes.data()) + bytes.size()};
  int64_t steps = 0;
  uint64_t field = 0;
  Wire step{nullptr, nullptr};
  while (top.p < top.end && top.Next(&field, &step)) {
    if (field != 1) continue;
    if (++steps > kMaxLogSteps)
      throw InputError(source, 0, "", fmt::format("more than {} steps (the most a log may have)", kMaxLogSteps));
    int motors = 0;
    Wire inner{nullptr, nullptr};
    while (step.p < step.end && step.Next(&field, &inner))
      if (field == 5 && ++motors > kMaxLogMotorStates)
        throw InputError(source, 0, fmt::format("step {}", steps - 1),
                         fmt::format("more than {} motor states (expected {})", kMaxLogMotorStates, kLogMotors));
  }
}

}  // namespace

RobotLog ParseRobotLog(const std::string& bytes, const std::string& source) {
  CheckCounts(bytes, source);
  pb::MinitaurEpisode episode;
  if (!episode.ParseFromString(bytes))
    throw InputError(source, 0, "", "not a MinitaurEpisode protocol buffer (parse failed: corrupt or truncated)");
  const int n = episode.state_action_size();
  // Trailing pre-allocated steps: invalid with zero time, at the end.
  int end = n;
  while (end > 0) {
    const auto& sa = episode.state_action(end - 1);
    if (sa.info_valid() || sa.time().seconds() != 0 || sa.time().nanos() != 0) break;
    --end;
  }
  RobotLog log;
  log.source = source;
  log.preallocated_unused = n - end;
  log.steps.reserve(end);
  double last_valid_t = -INFINITY;
  int last_valid = -1;
  for (int i = 0; i < end; ++i) {
    const auto& sa = episode.state_action(i);
    RobotLogStep s;
    s.valid = sa.info_valid();
    const int motors = sa.motor_states_size();
    if (s.valid && motors != kLogMotors)
      Fail(source, i, fmt::format("{} motor states, expected {}", motors, kLogMotors));
    if (!s.valid && motors != 0 && motors != kLogMotors)
      Fail(source, i, fmt::format("{} motor states, expected {} (or none in an invalid step)", motors, kLogMotors));
    if (sa.time().nanos() < 0 || sa.time().nanos() >= 1000000000)
      Fail(source, i, fmt::format("time.nanos {} outside [0, 999999999]", sa.time().nanos()));
    s.t_s = static_cast<double>(sa.time().seconds()) + 1e-9 * sa.time().nanos();
    // The flags' range (core/limits.h): a replay simulates up to the last time.
    if (!FiniteInRange(s.t_s, 0, kMaxEpisodeS))
      Fail(source, i,
           fmt::format("time {} s is outside [0, {}] s (a log's times count from the robot's reset)",
                       CompactNumber(s.t_s), kMaxEpisodeS));
    s.base_position = Vec(sa.base_position());
    s.base_rpy = Vec(sa.base_orientation());
    s.base_rpy_rate = Vec(sa.base_angular_vel());
    for (int m = 0; m < motors; ++m) {
      const auto& ms = sa.motor_states(m);
      s.angle[m] = ms.angle();
      s.velocity[m] = ms.velocity();
      s.torque[m] = ms.torque();
      s.action[m] = ms.action();
    }
    if (s.valid) {
      if (!AllFinite(s)) Fail(source, i, "a value is not finite (NaN or infinite)");
      if (!(s.t_s > last_valid_t))
        Fail(source, i,
             fmt::format("time {:.9f} s is not after the previous valid step's ({} at {:.9f} s): time goes backwards",
                         s.t_s, last_valid, last_valid_t));
      last_valid_t = s.t_s;
      last_valid = i;
      if (s.base_position.squaredNorm() > 0) log.position_measured = true;
    }
    log.steps.push_back(s);
  }
  if (last_valid < 0) throw InputError(source, 0, "", fmt::format("no valid step in {} steps", n));
  return log;
}

RobotLog ReadRobotLog(const std::filesystem::path& path) {
  return ParseRobotLog(ReadFileOrThrow(path, InputKind::kRobotLog), path.string());
}

std::string SerialiseRobotLog(const RobotLog& log) {
  pb::MinitaurEpisode episode;
  for (const RobotLogStep& s : log.steps) {
    auto* sa = episode.add_state_action();
    const double sec = std::floor(s.t_s);
    int64_t seconds = static_cast<int64_t>(sec);
    int64_t nanos = std::llround((s.t_s - sec) * 1e9);
    if (nanos >= 1000000000) {
      ++seconds;
      nanos -= 1000000000;
    }
    sa->mutable_time()->set_seconds(seconds);
    sa->mutable_time()->set_nanos(static_cast<int32_t>(nanos));
    SetVec(s.base_position, sa->mutable_base_position());
    SetVec(s.base_rpy, sa->mutable_base_orientation());
    SetVec(s.base_rpy_rate, sa->mutable_base_angular_vel());
    for (int m = 0; m < kLogMotors; ++m) {
      auto* ms = sa->add_motor_states();
      ms->set_angle(s.angle[m]);
      ms->set_velocity(s.velocity[m]);
      ms->set_torque(s.torque[m]);
      ms->set_action(s.action[m]);
    }
    sa->set_info_valid(s.valid);
  }
  // Pre-allocated unused steps, as the hardware logger leaves them.
  for (int i = 0; i < log.preallocated_unused; ++i) episode.add_state_action()->set_info_valid(false);
  std::string out;
  HRLQ_CHECK(episode.SerializeToString(&out), "protobuf serialisation failed");
  return out;
}

void WriteRobotLog(const RobotLog& log, const std::filesystem::path& path) {
  WriteFileAtomic(path, SerialiseRobotLog(log));
}

RobotLogSummary Summarise(const RobotLog& log) {
  RobotLogSummary s;
  s.steps = static_cast<int>(log.steps.size());
  s.preallocated_unused = log.preallocated_unused;
  s.position_measured = log.position_measured;
  // The intervals between valid steps; those between neighbours give the
  // period, and a gap is one that skips invalid steps or lasts over 1.5
  // periods (a time jump between neighbouring valid steps is a gap too).
  struct Interval {
    int first_step, skipped;
    double dt;
  };
  std::vector<Interval> intervals;
  std::vector<double> periods;
  int prev_valid = -1;
  for (int i = 0; i < s.steps; ++i) {
    const RobotLogStep& st = log.steps[i];
    if (!st.valid) continue;
    ++s.valid_steps;
    if (prev_valid < 0) {
      s.start_s = st.t_s;
    } else {
      const double dt = st.t_s - log.steps[prev_valid].t_s;
      intervals.push_back({prev_valid + 1, i - prev_valid - 1, dt});
      if (i == prev_valid + 1) periods.push_back(dt);
    }
    s.end_s = st.t_s;
    prev_valid = i;
  }
  s.duration_s = s.end_s - s.start_s;
  if (!periods.empty()) {
    std::nth_element(periods.begin(), periods.begin() + periods.size() / 2, periods.end());
    s.median_period_s = periods[periods.size() / 2];
    s.rate_hz = s.median_period_s > 0 ? 1.0 / s.median_period_s : 0;
  }
  for (const Interval& v : intervals)
    if (v.skipped > 0 || (s.median_period_s > 0 && v.dt > 1.5 * s.median_period_s))
      s.gaps.push_back({v.first_step, v.skipped, v.dt});
  // Invalid steps after the last valid one (not zero-time, so kept): a gap to the end.
  if (prev_valid + 1 < s.steps) s.gaps.push_back({prev_valid + 1, s.steps - prev_valid - 1, NAN});
  return s;
}

std::string FormatSummary(const RobotLogSummary& s, const std::string& source) {
  std::string o;
  o += fmt::format("file: {}\n", source);
  o += "kind: robot log (MinitaurEpisode protocol buffer)\n";
  o += fmt::format("steps: {} ({} valid, {} invalid", s.steps, s.valid_steps, s.steps - s.valid_steps);
  o += fmt::format("; {} pre-allocated unused steps dropped at the end)\n", s.preallocated_unused);
  o += fmt::format("time: {:.3f} s to {:.3f} s, duration {:.3f} s\n", s.start_s, s.end_s, s.duration_s);
  o += fmt::format("rate: {:.2f} Hz (median period {:.3f} ms)\n", s.rate_hz, 1e3 * s.median_period_s);
  o += fmt::format("base position: {}\n", s.position_measured ? "recorded" : "not measured (all zero)");
  int invalid_in_gaps = 0;
  double longest = 0;
  for (const auto& g : s.gaps) {
    invalid_in_gaps += g.steps;
    if (std::isfinite(g.duration_s)) longest = std::max(longest, g.duration_s);
  }
  o += fmt::format("gaps: {} (invalid steps or intervals over 1.5 periods; {} invalid steps; longest {:.3f} s)\n",
                   s.gaps.size(), invalid_in_gaps, longest);
  const size_t shown = std::min<size_t>(s.gaps.size(), 10);
  for (size_t i = 0; i < shown; ++i) {
    const auto& g = s.gaps[i];
    if (g.steps == 0)
      o += fmt::format("  before step {}: {:.3f} s between valid steps\n", g.first_step, g.duration_s);
    else
      o += fmt::format("  steps {}..{}: {} invalid, {:.3f} s\n", g.first_step, g.first_step + g.steps - 1, g.steps,
                       g.duration_s);
  }
  if (shown < s.gaps.size()) o += fmt::format("  ... {} more\n", s.gaps.size() - shown);
  return o;
}

RobotLog RobotLogFromTrajectory(const std::vector<TrajectorySample>& traj) {
  RobotLog log;
  log.source = "simulation";
  log.steps.reserve(traj.size());
  for (size_t i = 0; i < traj.size(); ++i) {
    const TrajectorySample& ts = traj[i];
    RobotLogStep s;
    s.t_s = ts.t_s;
    s.base_position = ts.base;
    s.base_rpy = ts.rpy;
    if (i > 0) {
      const double dt = ts.t_s - traj[i - 1].t_s;
      Eigen::Vector3d d = ts.rpy - traj[i - 1].rpy;
      for (int k = 0; k < 3; ++k) d[k] = std::remainder(d[k], 2 * M_PI);
      if (dt > 0) s.base_rpy_rate = d / dt;
    }
    s.angle = ts.motor_angle;
    s.velocity = ts.motor_velocity;
    s.torque = ts.motor_torque;
    // The command applied during the step that ended here; before the first
    // step the robot holds what it will be sent first.
    s.action = (i == 0 && traj.size() > 1) ? traj[1].motor_command : ts.motor_command;
    log.steps.push_back(s);
  }
  log.position_measured = true;
  return log;
}

void WriteRobotLogCsv(const RobotLog& log, std::ostream& out) {
  std::vector<std::string> h = {"t_s",
                                "valid",
                                "x_m",
                                "y_m",
                                "z_m",
                                "roll_rad",
                                "pitch_rad",
                                "yaw_rad",
                                "roll_rate_radps",
                                "pitch_rate_radps",
                                "yaw_rate_radps"};
  for (int m = 0; m < kLogMotors; ++m) {
    h.push_back(fmt::format("angle_{}_rad", m));
    h.push_back(fmt::format("velocity_{}_radps", m));
    h.push_back(fmt::format("torque_{}_nm", m));
    h.push_back(fmt::format("action_{}_rad", m));
  }
  CsvWriter w(out, h);
  std::vector<double> row;
  for (const RobotLogStep& s : log.steps) {
    row = {s.t_s, s.valid ? 1.0 : 0.0};
    for (int k = 0; k < 3; ++k) row.push_back(s.base_position[k]);
    for (int k = 0; k < 3; ++k) row.push_back(s.base_rpy[k]);
    for (int k = 0; k < 3; ++k) row.push_back(s.base_rpy_rate[k]);
    for (int m = 0; m < kLogMotors; ++m) row.insert(row.end(), {s.angle[m], s.velocity[m], s.torque[m], s.action[m]});
    w.Row(row);
  }
}

}  // namespace hrlq::logs
