// Fuzz targets of the analysis parsers: robot logs, motion capture (CSV, C3D), marker
// layouts (see fuzz_targets.h).
#include <string>

#include "core/error.h"
#include "fuzz_targets.h"
#include "logs/c3d.h"
#include "logs/mocap.h"
#include "logs/robot_log.h"

namespace hrlq::fuzz {
namespace {

// The shipped sample's layout (ids 101..108), which its capture matches.
const logs::MarkerLayout& SampleLayout() {
  static const logs::MarkerLayout layout =
      logs::ReadMarkerLayout(std::string(HRLQ_SOURCE_DIR) + "/analysis/replay/samples/synthetic_run/layout.yaml");
  return layout;
}

// As `hrl log show` reads a capture (formats from the file alone), and as
// `hrl replay` does (with a layout, so ids are checked).
void Mocap(const std::string& in) {
  try {
    logs::ParseMocapCsv(in, "fuzz_mocap.csv");
  } catch (const InputError&) {
  }
  logs::ParseMocapCsv(in, "fuzz_mocap.csv", {}, &SampleLayout());
}

// A C3D capture, formats from the file alone and then declared (so that a
// file without them goes on to its points), and with the layout.
void C3d(const std::string& in) {
  try {
    logs::ParseMocapC3d(in, "fuzz.c3d");
  } catch (const InputError&) {
  }
  logs::MocapFormat declared;
  declared.units = logs::LengthUnit::kMillimetre;
  declared.up = logs::UpAxis::kZ;
  try {
    logs::ParseMocapC3d(in, "fuzz.c3d", declared);
  } catch (const InputError&) {
  }
  logs::ParseMocapC3d(in, "fuzz.c3d", {}, &SampleLayout());
}

}  // namespace

const std::vector<FuzzTarget>& LogFuzzTargets() {
  static const std::vector<FuzzTarget> targets = {
      {"robot_log", [](const std::string& in) { logs::ParseRobotLog(in, "fuzz_log.pb"); }},
      {"mocap", Mocap},
      {"c3d", C3d},
      {"marker_layout", [](const std::string& in) { logs::ParseMarkerLayout(in, "fuzz_layout.yaml"); }},
  };
  return targets;
}

}  // namespace hrlq::fuzz
