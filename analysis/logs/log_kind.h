#pragma once
// Any log the suite reads, told apart by content: a motion-capture CSV starts
// with a '#' directive or a header row naming time_s; a C3D capture is a file
// named *.c3d or one whose header and parameter section say C3D (key byte
// 0x50, processor type 84-86); anything else is read as the robot's protobuf
// log (and must parse as one).
#include <filesystem>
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
// A motion-capture file, CSV or C3D (as above).
MocapLog ReadMocap(const std::filesystem::path& path, const MocapFormat& declared = {},
                   const MarkerLayout* layout = nullptr);

}  // namespace hrlq::logs
