#pragma once
// The robot's own log (the public Minitaur environment's MinitaurEpisode
// protocol buffer, see minitaur_log.proto) as plain data, read and written
// with protobuf behind this header.
//
// What real logs do and how the reader treats it:
//  - trailing pre-allocated steps: info_valid = false and zero time at the
//    end; dropped (counted in `preallocated_unused`);
//  - invalid steps in the middle (communication drops): kept, valid = false,
//    so that a reader sees the gap; their values are not used;
//  - truncation (steps past the pre-allocation are dropped by the logger):
//    undetectable from the file; the log simply ends;
//  - on the hardware base_position is not measured (zero or dead-reckoned):
//    `position_measured` is false when every valid step's position is zero.
// Errors (InputError naming the file and "step N", 0-based as in the file):
// a file that does not parse, no valid step, a valid step whose number of
// motor states is not 8, a non-finite value, nanos outside [0, 1e9), time of
// a valid step not after the previous valid step's.
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "control/rollout.h"
#include "sim/robot_model.h"

namespace hrlq::logs {

inline constexpr int kLogMotors = 8;

struct RobotLogStep {
  double t_s = 0;                                           // since reset, s
  bool valid = true;                                        // info_valid
  Eigen::Vector3d base_position = Eigen::Vector3d::Zero();  // m
  Eigen::Vector3d base_rpy = Eigen::Vector3d::Zero();       // roll, pitch, yaw, rad
  Eigen::Vector3d base_rpy_rate = Eigen::Vector3d::Zero();  // rad/s
  Vec8 angle = Vec8::Zero();                                // rad, motor convention
  Vec8 velocity = Vec8::Zero();                             // rad/s
  Vec8 torque = Vec8::Zero();                               // N m
  Vec8 action = Vec8::Zero();                               // commanded angle, rad
};

struct RobotLog {
  std::string source;               // file name, for messages
  std::vector<RobotLogStep> steps;  // trailing pre-allocated steps removed
  int preallocated_unused = 0;      // trailing invalid zero-time steps dropped
  bool position_measured = false;   // some valid step has a non-zero base position
};

// A gap: consecutive invalid steps between valid ones.
struct LogGap {
  int first_step = 0;     // index of the first invalid step
  int steps = 0;          // number of invalid steps
  double duration_s = 0;  // between the valid steps around it
};

struct RobotLogSummary {
  int steps = 0;  // kept steps (valid and invalid)
  int valid_steps = 0;
  int preallocated_unused = 0;
  double start_s = 0, end_s = 0;  // first and last valid time
  double duration_s = 0;
  double median_period_s = 0;  // between consecutive valid steps
  double rate_hz = 0;          // 1 / median period
  std::vector<LogGap> gaps;
  bool position_measured = false;
};

RobotLog ReadRobotLog(const std::filesystem::path& path);
// At most kMaxLogSteps steps, each with at most kMaxLogMotorStates motor
// states: counted on the wire before the message is parsed, so that memory
// stays within about 1.7 kB per step (protobuf's objects and ours; `hrl log
// show` peaks at 0.98 GB on 500,000 full steps, tests/README.md), whatever
// the bytes (60 MB of empty steps would be 30 million).
inline constexpr int kMaxLogSteps = 500000;
inline constexpr int kMaxLogMotorStates = 64;
RobotLog ParseRobotLog(const std::string& bytes, const std::string& source);
// Serialises `log` (all its steps, in order); WriteRobotLog writes atomically.
std::string SerialiseRobotLog(const RobotLog& log);
void WriteRobotLog(const RobotLog& log, const std::filesystem::path& path);

RobotLogSummary Summarise(const RobotLog& log);
std::string FormatSummary(const RobotLogSummary& s, const std::string& source);

// The log a simulated episode gives: one step per trajectory sample, the
// true base pose, rpy rates by finite differences, the true motor state and
// the command sent during the step that ended at the sample (step 0: the
// first command, as the robot holds its reset pose until then).
RobotLog RobotLogFromTrajectory(const std::vector<TrajectorySample>& trajectory);

// CSV: t_s, valid, x_m, y_m, z_m, roll_rad, pitch_rad, yaw_rad,
// roll_rate_radps, pitch_rate_radps, yaw_rate_radps, then per motor i:
// angle_i_rad, velocity_i_radps, torque_i_nm, action_i_rad.
void WriteRobotLogCsv(const RobotLog& log, std::ostream& out);

}  // namespace hrlq::logs
