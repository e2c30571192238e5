#include "logs/log_kind.h"

#include "core/atomic_file.h"
#include "core/error.h"
#include "logs/c3d.h"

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

namespace {
bool IsC3d(const std::string& path, const std::string& bytes) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".c3d") return true;
  if (!LooksLikeC3d(bytes)) return false;
  const size_t param = (static_cast<size_t>(static_cast<uint8_t>(bytes[0])) - 1) * 512;
  if (param + 4 > bytes.size()) return false;
  const int processor = static_cast<uint8_t>(bytes[param + 3]);
  return processor >= 84 && processor <= 86;
}
}  // namespace

MocapLog ReadMocap(const std::filesystem::path& path, const MocapFormat& declared, const MarkerLayout* layout) {
  const std::string bytes = ReadFileOrThrow(path, InputKind::kTable);  // a capture, CSV or C3D
  if (IsC3d(path.string(), bytes)) return ParseMocapC3d(bytes, path.string(), declared, layout);
  return ParseMocapCsv(bytes, path.string(), declared, layout);
}

AnyLog ReadAnyLog(const std::string& path, const MocapFlags& flags) {
  AnyLog l;
  const MocapFormat declared = flags.Format();
  if (!flags.layout.empty()) l.layout = ReadMarkerLayout(flags.layout);
  const std::string bytes = ReadFileOrThrow(path, InputKind::kRobotLog);
  if (IsC3d(path, bytes))
    l.mocap = ParseMocapC3d(bytes, path, declared, l.layout ? &*l.layout : nullptr);
  else if (LooksLikeMocapCsv(bytes))
    l.mocap = ParseMocapCsv(bytes, path, declared, l.layout ? &*l.layout : nullptr);
  else
    l.robot = ParseRobotLog(bytes, path);
  return l;
}

}  // namespace hrlq::logs
