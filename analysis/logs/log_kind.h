#pragma once
// Any log the suite reads, told apart by content: a motion-capture CSV starts
// with a '#' directive or a header row naming time_s; anything else is read
// as the robot's protobuf log (and must parse as one).
#include <optional>
#include <string>

#include "logs/mocap.h"
#include "logs/robot_log.h"

namespace hrlq::logs {

// Flag values as given on the command line (empty: not given).
struct MocapFlags {
  std::string kind, units, up, quaternion, layout;
  // Validated declarations; throws InputError naming the flag.
  MocapFormat Format() const;
};

struct AnyLog {
  std::optional<RobotLog> robot;
  std::optional<MocapLog> mocap;
  std::optional<MarkerLayout> layout;
};

bool LooksLikeMocapCsv(const std::string& bytes);
AnyLog ReadAnyLog(const std::string& path, const MocapFlags& flags);

}  // namespace hrlq::logs
