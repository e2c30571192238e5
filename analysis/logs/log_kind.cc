#include "logs/log_kind.h"

#include "core/atomic_file.h"
#include "core/error.h"

namespace hrlq::logs {

MocapFormat MocapFlags::Format() const {
  MocapFormat f;
  auto bad = [](const char* flag, const std::string& v, const char* allowed) {
    throw InputError(flag, 0, "", "unknown value '" + v + "' (one of: " + allowed + ")");
  };
  if (!kind.empty() && !(f.kind = ParseMocapKind(kind))) bad("--mocap-kind", kind, "markers, rigid_body");
  if (!units.empty() && !(f.units = ParseLengthUnit(units))) bad("--mocap-units", units, "m, mm");
  if (!up.empty() && !(f.up = ParseUpAxis(up))) bad("--mocap-up", up, "y, z");
  if (!quaternion.empty() && !(f.quaternion = ParseQuaternionOrder(quaternion)))
    bad("--mocap-quaternion", quaternion, "wxyz, xyzw");
  return f;
}

bool LooksLikeMocapCsv(const std::string& bytes) {
  // A UTF-8 byte-order mark (spreadsheets write one) before the text.
  const size_t bom = bytes.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  const size_t first = bytes.find_first_not_of(" \t\r\n", bom);
  if (first == std::string::npos) return false;
  if (bytes[first] == '#') return true;
  return bytes.compare(first, 6, "time_s") == 0;
}

AnyLog ReadAnyLog(const std::string& path, const MocapFlags& flags) {
  AnyLog l;
  const MocapFormat declared = flags.Format();
  if (!flags.layout.empty()) l.layout = ReadMarkerLayout(flags.layout);
  const std::string bytes = ReadFileOrThrow(path, InputKind::kRobotLog);
  if (LooksLikeMocapCsv(bytes))
    l.mocap = ParseMocapCsv(bytes, path, declared, l.layout ? &*l.layout : nullptr);
  else
    l.robot = ParseRobotLog(bytes, path);
  return l;
}

}  // namespace hrlq::logs
