#include "logs/mocap.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "core/atomic_file.h"
#include "core/checks.h"
#include "core/csv.h"
#include "core/error.h"
#include "io/yaml_fields.h"

namespace hrlq::logs {

std::string ToString(MocapKind k) { return k == MocapKind::kMarkers ? "markers" : "rigid_body"; }
std::string ToString(LengthUnit u) { return u == LengthUnit::kMetre ? "m" : "mm"; }
std::string ToString(UpAxis u) { return u == UpAxis::kY ? "y" : "z"; }
std::string ToString(QuaternionOrder q) { return q == QuaternionOrder::kWxyz ? "wxyz" : "xyzw"; }
std::optional<MocapKind> ParseMocapKind(const std::string& s) {
  if (s == "markers") return MocapKind::kMarkers;
  if (s == "rigid_body") return MocapKind::kRigidBody;
  return std::nullopt;
}
std::optional<LengthUnit> ParseLengthUnit(const std::string& s) {
  if (s == "m") return LengthUnit::kMetre;
  if (s == "mm") return LengthUnit::kMillimetre;
  return std::nullopt;
}
std::optional<UpAxis> ParseUpAxis(const std::string& s) {
  if (s == "y") return UpAxis::kY;
  if (s == "z") return UpAxis::kZ;
  return std::nullopt;
}
std::optional<QuaternionOrder> ParseQuaternionOrder(const std::string& s) {
  if (s == "wxyz") return QuaternionOrder::kWxyz;
  if (s == "xyzw") return QuaternionOrder::kXyzw;
  return std::nullopt;
}

Eigen::Vector3d ToZUp(const Eigen::Vector3d& p, UpAxis up) {
  return up == UpAxis::kZ ? p : Eigen::Vector3d(p.x(), -p.z(), p.y());
}
Eigen::Vector3d FromZUp(const Eigen::Vector3d& p, UpAxis up) {
  return up == UpAxis::kZ ? p : Eigen::Vector3d(p.x(), p.z(), -p.y());
}

namespace {

std::string Trim(std::string s) { return TrimCsvSpace(std::move(s)); }

// The rotation taking Y-up coordinates to Z-up ones (ToZUp as a quaternion).
Eigen::Quaterniond YUpToZUp() { return Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX())); }

}  // namespace

int MarkerLayout::IndexOf(int id) const {
  for (size_t i = 0; i < ids.size(); ++i)
    if (ids[i] == id) return static_cast<int>(i);
  return -1;
}

MarkerLayout ParseMarkerLayout(const std::string& text, const std::string& source) {
  const YAML::Node root = LoadYamlString(text, source);
  if (!root.IsMap()) throw InputError(source, 0, "", "expected a mapping with 'markers'");
  MarkerLayout layout;
  layout.source = source;
  YamlFields f(root, source, "");
  f.Field("min_markers", &layout.min_markers);
  if (layout.min_markers < 3) f.Fail("min_markers", fmt::format("must be at least 3, got {}", layout.min_markers));
  const YAML::Node markers = f.Raw("markers");
  std::string synthetic;
  f.Field("synthetic", &synthetic);
  f.Finish();
  if (!markers || !markers.IsSequence() || markers.size() == 0)
    throw InputError(source, markers ? markers.Mark().line + 1 : 0, "markers", "expected a non-empty list");
  for (size_t i = 0; i < markers.size(); ++i) {
    const YAML::Node m = markers[i];
    const std::string prefix = fmt::format("markers[{}]", i);
    if (!m.IsMap()) throw InputError(source, m.Mark().line + 1, prefix, "expected {id: N, position: [x, y, z]}");
    YamlFields mf(m, source, prefix);
    int id = -1;
    std::vector<double> pos;
    mf.Field("id", &id);
    mf.Field("position", &pos);
    mf.Finish();
    if (!m["id"]) mf.Fail("id", "missing required field");
    if (pos.size() != 3) mf.Fail("position", fmt::format("expected [x, y, z] in m, got {} numbers", pos.size()));
    // On the robot's body, m: a marker metres away is a unit or sign mistake,
    // refused before a solver tries to fit it.
    for (double x : pos)
      if (!FiniteInRange(x, -kMaxMarkerOffsetM, kMaxMarkerOffsetM))
        mf.Fail("position", fmt::format("{} m is beyond {} m of the body frame's origin (positions are in m)",
                                        CompactNumber(x), kMaxMarkerOffsetM));
    if (layout.IndexOf(id) >= 0) mf.Fail("id", fmt::format("marker id {} appears twice", id));
    layout.ids.push_back(id);
    layout.body_positions.emplace_back(pos[0], pos[1], pos[2]);
  }
  if (static_cast<int>(layout.ids.size()) < layout.min_markers)
    throw InputError(source, 0, "markers",
                     fmt::format("{} markers, fewer than min_markers {}", layout.ids.size(), layout.min_markers));
  return layout;
}

MarkerLayout ReadMarkerLayout(const std::filesystem::path& path) {
  return ParseMarkerLayout(ReadFileOrThrow(path, InputKind::kConfig), path.string());
}

std::string FormatMarkerLayout(const MarkerLayout& layout) {
  std::string o = "# Marker layout: positions in the robot's body frame (x forward, y left, z up), m.\n";
  o += fmt::format("min_markers: {}\nmarkers:\n", layout.min_markers);
  for (size_t i = 0; i < layout.ids.size(); ++i) {
    const auto& p = layout.body_positions[i];
    o += fmt::format("  - {{id: {}, position: [{}, {}, {}]}}\n", layout.ids[i], p.x(), p.y(), p.z());
  }
  return o;
}

MocapLog ParseMocapCsv(const std::string& with_bom, const std::string& source, const MocapFormat& declared,
                       const MarkerLayout* layout) {
  // A UTF-8 byte-order mark (spreadsheets write one) is not part of the text.
  const std::string text = with_bom.compare(0, 3, "\xEF\xBB\xBF") == 0 ? with_bom.substr(3) : with_bom;
  // Directives: "# key: value" comment lines before the header.
  MocapFormat ff;
  std::map<std::string, int> directive_line;
  {
    std::istringstream in(text);
    std::string line;
    int lineno = 0;
    bool magic = false;
    while (std::getline(in, line)) {
      ++lineno;
      const std::string t = Trim(line);
      if (t.empty()) continue;
      if (t[0] != '#') break;
      const std::string body = Trim(t.substr(1));
      const size_t colon = body.find(':');
      if (colon == std::string::npos) continue;  // a plain comment
      const std::string key = Trim(body.substr(0, colon)), value = Trim(body.substr(colon + 1));
      // A directive given twice contradicts itself or repeats: refused,
      // never "the last wins".
      if (directive_line.count(key) && key != "synthetic")
        throw InputError(source, lineno, key, fmt::format("declared again (first on line {})", directive_line[key]));
      directive_line[key] = lineno;
      auto bad = [&](const char* allowed) {
        throw InputError(source, lineno, key, fmt::format("unknown value '{}' (one of: {})", value, allowed));
      };
      if (key == "hrlq-mocap") {
        if (value != "1") bad("1");
        magic = true;
      } else if (key == "kind") {
        if (!(ff.kind = ParseMocapKind(value))) bad("markers, rigid_body");
      } else if (key == "units") {
        if (!(ff.units = ParseLengthUnit(value))) bad("m, mm");
      } else if (key == "up") {
        if (!(ff.up = ParseUpAxis(value))) bad("y, z");
      } else if (key == "quaternion") {
        if (!(ff.quaternion = ParseQuaternionOrder(value))) bad("wxyz, xyzw");
      } else if (key == "synthetic") {
        ff.synthetic = value;
      }
    }
    (void)magic;  // the version line is optional; when present it must be 1
  }
  auto line_of = [&](const char* key) { return directive_line.count(key) ? directive_line[key] : 0; };
  MergeDeclaration(source, line_of("kind"), "kind", ff.kind, declared.kind);
  MergeDeclaration(source, line_of("units"), "units", ff.units, declared.units);
  MergeDeclaration(source, line_of("up"), "up", ff.up, declared.up);
  MergeDeclaration(source, line_of("quaternion"), "quaternion", ff.quaternion, declared.quaternion);
  if (!ff.kind) throw InputError(source, 0, "kind", "not declared: add '# kind: markers|rigid_body' or --mocap-kind");
  if (!ff.units) throw InputError(source, 0, "units", "not declared: add '# units: m|mm' or --mocap-units");
  if (!ff.up) throw InputError(source, 0, "up", "not declared: add '# up: y|z' or --mocap-up");
  if (*ff.kind == MocapKind::kRigidBody && !ff.quaternion)
    throw InputError(source, 0, "quaternion", "not declared: add '# quaternion: wxyz|xyzw' or --mocap-quaternion");

  MocapLog log;
  log.source = source;
  log.format = ff;
  log.kind = *ff.kind;
  const double scale = *ff.units == LengthUnit::kMillimetre ? 1e-3 : 1.0;
  const UpAxis up = *ff.up;
  if (log.kind == MocapKind::kMarkers) {
    const CsvTable t = ParseNumericCsv(text, source, {"time_s", "marker_id", "x", "y", "z", "confidence"});
    const size_t ct = t.Column("time_s"), cid = t.Column("marker_id"), cx = t.Column("x"), cy = t.Column("y"),
                 cz = t.Column("z"), cc = t.Column("confidence");
    for (size_t r = 0; r < t.rows.size(); ++r) {
      const auto& row = t.rows[r];
      const int line = t.line_of_row[r];
      const double time = row[ct];
      if (row[cid] != std::floor(row[cid]) || std::abs(row[cid]) > 1e9)
        throw InputError(source, line, "marker_id", fmt::format("not an integer: {}", row[cid]));
      const int id = static_cast<int>(row[cid]);
      if (layout && layout->IndexOf(id) < 0)
        throw InputError(source, line, "marker_id",
                         fmt::format("marker {} is not in the marker layout {}", id, layout->source));
      if (log.frames.empty() || time != log.frames.back().t_s) {
        if (!log.frames.empty() && time < log.frames.back().t_s)
          throw InputError(source, line, "time_s",
                           fmt::format("time goes backwards: {} s after {} s (line {})", time, log.frames.back().t_s,
                                       log.frames.back().line));
        MocapFrame f;
        f.t_s = time;
        f.line = line;
        log.frames.push_back(std::move(f));
      }
      MocapFrame& f = log.frames.back();
      if (row[cc] <= 0) continue;  // reported but not seen
      for (const auto& m : f.markers)
        if (m.id == id)
          throw InputError(source, line, "marker_id",
                           fmt::format("marker {} twice in the frame at {} s (line {})", id, time, m.line));
      MarkerObservation m;
      m.id = id;
      m.position = scale * ToZUp(Eigen::Vector3d(row[cx], row[cy], row[cz]), up);
      m.confidence = row[cc];
      m.line = line;
      f.markers.push_back(m);
    }
  } else {
    const CsvTable t = ParseNumericCsv(text, source, {"time_s", "x", "y", "z", "q0", "q1", "q2", "q3"});
    const size_t ct = t.Column("time_s");
    const size_t cp[3] = {t.Column("x"), t.Column("y"), t.Column("z")};
    const size_t cq[4] = {t.Column("q0"), t.Column("q1"), t.Column("q2"), t.Column("q3")};
    const Eigen::Quaterniond c = up == UpAxis::kY ? YUpToZUp() : Eigen::Quaterniond::Identity();
    for (size_t r = 0; r < t.rows.size(); ++r) {
      const auto& row = t.rows[r];
      const int line = t.line_of_row[r];
      MocapFrame f;
      f.t_s = row[ct];
      f.line = line;
      if (!log.frames.empty() && !(f.t_s > log.frames.back().t_s))
        throw InputError(source, line, "time_s",
                         fmt::format("time does not increase: {} s after {} s (line {})", f.t_s, log.frames.back().t_s,
                                     log.frames.back().line));
      f.position = scale * ToZUp(Eigen::Vector3d(row[cp[0]], row[cp[1]], row[cp[2]]), up);
      const double q[4] = {row[cq[0]], row[cq[1]], row[cq[2]], row[cq[3]]};
      Eigen::Quaterniond qq = *ff.quaternion == QuaternionOrder::kWxyz ? Eigen::Quaterniond(q[0], q[1], q[2], q[3])
                                                                       : Eigen::Quaterniond(q[3], q[0], q[1], q[2]);
      if (qq.norm() < 1e-6) throw InputError(source, line, "q0", "quaternion of zero length");
      f.orientation = c * qq.normalized();
      log.frames.push_back(f);
    }
  }
  if (log.frames.empty()) throw InputError(source, 0, "", "no frames");
  return log;
}

MocapLog ReadMocapCsv(const std::filesystem::path& path, const MocapFormat& declared, const MarkerLayout* layout) {
  return ParseMocapCsv(ReadFileOrThrow(path, InputKind::kTable), path.string(), declared, layout);
}

std::string FormatMocapCsv(const MocapLog& log, const MocapFormat& format) {
  HRLQ_CHECK(format.units && format.up, "FormatMocapCsv needs units and up");
  const double scale = *format.units == LengthUnit::kMillimetre ? 1e3 : 1.0;
  // Micrometres: finer than any capture system resolves.
  const int digits = *format.units == LengthUnit::kMillimetre ? 3 : 6;
  std::string o = "# hrlq-mocap: 1\n";
  o += fmt::format("# kind: {}\n# units: {}\n# up: {}\n", ToString(log.kind), ToString(*format.units),
                   ToString(*format.up));
  if (log.kind == MocapKind::kRigidBody) {
    HRLQ_CHECK(format.quaternion.has_value(), "rigid body needs a quaternion order");
    o += fmt::format("# quaternion: {}\n", ToString(*format.quaternion));
  }
  if (!format.synthetic.empty()) o += fmt::format("# synthetic: {}\n", format.synthetic);
  if (log.kind == MocapKind::kMarkers) {
    o += "time_s,marker_id,x,y,z,confidence\n";
    for (const auto& f : log.frames)
      for (const auto& m : f.markers) {
        const Eigen::Vector3d p = scale * FromZUp(m.position, *format.up);
        o += fmt::format("{:.6f},{},{:.{}f},{:.{}f},{:.{}f},{}\n", f.t_s, m.id, p.x(), digits, p.y(), digits, p.z(),
                         digits, m.confidence);
      }
  } else {
    o += "time_s,x,y,z,q0,q1,q2,q3\n";
    const Eigen::Quaterniond c = *format.up == UpAxis::kY ? YUpToZUp() : Eigen::Quaterniond::Identity();
    for (const auto& f : log.frames) {
      const Eigen::Vector3d p = scale * FromZUp(f.position, *format.up);
      const Eigen::Quaterniond q = c.conjugate() * f.orientation;
      if (*format.quaternion == QuaternionOrder::kWxyz)
        o += fmt::format("{:.6f},{:.{}f},{:.{}f},{:.{}f},{:.9f},{:.9f},{:.9f},{:.9f}\n", f.t_s, p.x(), digits, p.y(),
                         digits, p.z(), digits, q.w(), q.x(), q.y(), q.z());
      else
        o += fmt::format("{:.6f},{:.{}f},{:.{}f},{:.{}f},{:.9f},{:.9f},{:.9f},{:.9f}\n", f.t_s, p.x(), digits, p.y(),
                         digits, p.z(), digits, q.x(), q.y(), q.z(), q.w());
    }
  }
  return o;
}

MocapSummary Summarise(const MocapLog& log, const MarkerLayout* layout) {
  MocapSummary s;
  s.frames = static_cast<int>(log.frames.size());
  s.start_s = log.frames.front().t_s;
  s.end_s = log.frames.back().t_s;
  std::vector<double> dt;
  for (size_t i = 1; i < log.frames.size(); ++i) dt.push_back(log.frames[i].t_s - log.frames[i - 1].t_s);
  if (!dt.empty()) {
    std::vector<double> sorted = dt;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    s.median_period_s = sorted[sorted.size() / 2];
    s.rate_hz = s.median_period_s > 0 ? 1.0 / s.median_period_s : 0;
    for (double d : dt)
      if (d > 1.5 * s.median_period_s) {
        ++s.gaps;
        s.longest_gap_s = std::max(s.longest_gap_s, d);
      }
  }
  if (log.kind == MocapKind::kMarkers) {
    double total = 0;
    for (const auto& f : log.frames) {
      total += static_cast<double>(f.markers.size());
      if (layout && static_cast<int>(f.markers.size()) < layout->min_markers) ++s.frames_below_min;
    }
    s.mean_markers = total / s.frames;
  }
  return s;
}

std::string FormatSummary(const MocapSummary& s, const MocapLog& log) {
  std::string o = fmt::format("file: {}\n", log.source);
  o += fmt::format("kind: motion capture, {} (units {}, {} up{})\n", ToString(log.kind), ToString(*log.format.units),
                   ToString(*log.format.up),
                   log.kind == MocapKind::kRigidBody ? ", quaternion " + ToString(*log.format.quaternion) : "");
  if (!log.format.synthetic.empty()) o += fmt::format("synthetic: {}\n", log.format.synthetic);
  o += fmt::format("frames: {}\n", s.frames);
  o += fmt::format("time: {:.3f} s to {:.3f} s, duration {:.3f} s (capture clock)\n", s.start_s, s.end_s,
                   s.end_s - s.start_s);
  o += fmt::format("rate: {:.2f} Hz (median period {:.3f} ms)\n", s.rate_hz, 1e3 * s.median_period_s);
  o += fmt::format("gaps: {} (intervals over 1.5 periods; longest {:.3f} s)\n", s.gaps, s.longest_gap_s);
  if (log.kind == MocapKind::kMarkers) {
    o += fmt::format("markers per frame: {:.2f} on average\n", s.mean_markers);
    o += fmt::format("frames with too few markers for a pose: {}\n", s.frames_below_min);
  }
  return o;
}

void WriteMocapFramesCsv(const MocapLog& log, std::ostream& out) {
  if (log.kind == MocapKind::kMarkers) {
    CsvWriter w(out, {"time_s", "marker_id", "x_m", "y_m", "z_m", "confidence"});
    for (const auto& f : log.frames)
      for (const auto& m : f.markers) {
        const double row[] = {f.t_s,       static_cast<double>(m.id), m.position.x(), m.position.y(), m.position.z(),
                              m.confidence};
        w.Row(row);
      }
  } else {
    CsvWriter w(out, {"time_s", "x_m", "y_m", "z_m", "qw", "qx", "qy", "qz"});
    for (const auto& f : log.frames) {
      const auto& q = f.orientation;
      const double row[] = {f.t_s, f.position.x(), f.position.y(), f.position.z(), q.w(), q.x(), q.y(), q.z()};
      w.Row(row);
    }
  }
}

}  // namespace hrlq::logs
