#include "logs/c3d.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <set>

#include "core/error.h"

namespace hrlq::logs {
namespace {

constexpr size_t kBlock = 512;
constexpr uint8_t kKey = 0x50;
constexpr uint8_t kIntel = 84;
// Bounds that keep a hostile file's claims within memory: every frame is
// read from the file's own bytes, so frames x points x 16 <= its size.
constexpr int64_t kMaxFrames = 10'000'000;

// Little-endian reads at an offset, each checked against the file's end.
class Bytes {
 public:
  Bytes(const std::string& b, const std::string& source) : b_(b), source_(source) {}
  [[noreturn]] void Fail(size_t at, const std::string& what) const {
    throw InputError(source_, 0, "", fmt::format("byte {}: {}", at, what));
  }
  void Need(size_t at, size_t n, const char* what) const {
    if (at > b_.size() || n > b_.size() - at)
      Fail(at, fmt::format("{} runs past the end of the file ({} bytes)", what, b_.size()));
  }
  uint8_t U8(size_t at) const {
    Need(at, 1, "a byte");
    return static_cast<uint8_t>(b_[at]);
  }
  int8_t I8(size_t at) const { return static_cast<int8_t>(U8(at)); }
  int16_t I16(size_t at) const {
    Need(at, 2, "a 16-bit word");
    return static_cast<int16_t>(static_cast<uint16_t>(U8(at)) | static_cast<uint16_t>(U8(at + 1)) << 8);
  }
  uint16_t U16(size_t at) const { return static_cast<uint16_t>(I16(at)); }
  float F32(size_t at) const {
    Need(at, 4, "a float");
    uint32_t u = 0;
    for (int i = 0; i < 4; ++i) u |= static_cast<uint32_t>(U8(at + i)) << (8 * i);
    float f;
    std::memcpy(&f, &u, 4);
    return f;
  }
  std::string Text(size_t at, size_t n) const {
    Need(at, n, "a text");
    return b_.substr(at, n);
  }
  size_t size() const { return b_.size(); }

 private:
  const std::string& b_;
  const std::string& source_;
};

struct Parameter {
  size_t at = 0;  // offset of its entry, for messages
  int type = 0;   // -1 char, 1 byte, 2 int16, 4 float
  std::vector<int> dims;
  std::string data;  // raw bytes
  int64_t Count() const {
    int64_t n = 1;
    for (int d : dims) n *= d;
    return n;
  }
};

std::string Upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}
std::string Trim(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
  size_t i = 0;
  while (i < s.size() && s[i] == ' ') ++i;
  return s.substr(i);
}

// GROUP:NAME -> parameter.
std::map<std::string, Parameter> ReadParameters(const Bytes& b, size_t start) {
  b.Need(start, 4, "the parameter section's header");
  const int blocks = b.U8(start + 2);
  const int processor = b.U8(start + 3);
  if (processor != kIntel)
    b.Fail(start + 3, fmt::format("processor type {} ({}): only Intel byte order (84) is read", processor,
                                  processor == 85   ? "DEC"
                                  : processor == 86 ? "SGI/MIPS"
                                                    : "unknown"));
  const size_t end = std::min(b.size(), start + static_cast<size_t>(std::max(blocks, 1)) * kBlock);
  std::map<int, std::string> groups;
  std::vector<std::pair<int, std::pair<std::string, Parameter>>> params;
  size_t at = start + 4;
  for (int entries = 0; at + 2 <= end; ++entries) {
    if (entries > 100000) b.Fail(at, "more than 100000 parameter entries");
    const int name_len = std::abs(static_cast<int>(b.I8(at)));
    if (name_len == 0) break;
    const int id = b.I8(at + 1);
    if (id == 0) b.Fail(at + 1, "a parameter entry with group id 0");
    const std::string name = Upper(b.Text(at + 2, static_cast<size_t>(name_len)));
    const size_t offset_at = at + 2 + static_cast<size_t>(name_len);
    const int next = b.U16(offset_at);
    if (id < 0) {
      groups[-id] = name;
    } else {
      Parameter p;
      p.at = at;
      size_t q = offset_at + 2;
      p.type = b.I8(q);
      if (p.type != -1 && p.type != 1 && p.type != 2 && p.type != 4)
        b.Fail(q, fmt::format("parameter {}: data type {} (one of -1, 1, 2, 4)", name, p.type));
      const int ndims = b.U8(q + 1);
      if (ndims > 7) b.Fail(q + 1, fmt::format("parameter {}: {} dimensions (at most 7)", name, ndims));
      q += 2;
      for (int d = 0; d < ndims; ++d) p.dims.push_back(b.U8(q + static_cast<size_t>(d)));
      q += static_cast<size_t>(ndims);
      const int64_t bytes = p.Count() * std::abs(p.type);
      if (q + static_cast<size_t>(bytes) > end)
        b.Fail(q, fmt::format("parameter {} runs past the parameter section", name));
      p.data = b.Text(q, static_cast<size_t>(bytes));
      params.push_back({id, {name, std::move(p)}});
    }
    if (next == 0) break;
    at = offset_at + static_cast<size_t>(next);
    if (at <= offset_at || at > end)
      b.Fail(offset_at, "a parameter entry's offset points outside the parameter section");
  }
  std::map<std::string, Parameter> out;
  for (auto& [id, np] : params) {
    const auto g = groups.find(id);
    out[(g == groups.end() ? std::string("?") : g->second) + ":" + np.first] = std::move(np.second);
  }
  return out;
}

const Parameter* Find(const std::map<std::string, Parameter>& p, const char* key) {
  const auto it = p.find(key);
  return it == p.end() ? nullptr : &it->second;
}

std::string StringOf(const Parameter& p) { return p.type == -1 ? Trim(p.data) : std::string(); }

// A char parameter's strings: dims [length, count].
std::vector<std::string> StringsOf(const Parameter& p) {
  std::vector<std::string> out;
  if (p.type != -1 || p.dims.empty()) return out;
  const size_t len = static_cast<size_t>(p.dims[0]);
  const size_t n = p.dims.size() > 1 ? static_cast<size_t>(p.dims[1]) : 1;
  for (size_t i = 0; i < n && (i + 1) * len <= p.data.size(); ++i) out.push_back(Trim(p.data.substr(i * len, len)));
  return out;
}

double NumberOf(const Parameter& p, const Bytes& b) {
  if (p.type == 2 && p.data.size() >= 2)
    return static_cast<int16_t>(static_cast<uint8_t>(p.data[0]) | static_cast<uint8_t>(p.data[1]) << 8);
  if (p.type == 4 && p.data.size() >= 4) {
    uint32_t u = 0;
    for (int i = 0; i < 4; ++i) u |= static_cast<uint32_t>(static_cast<uint8_t>(p.data[i])) << (8 * i);
    float f;
    std::memcpy(&f, &u, 4);
    return f;
  }
  if (p.type == 1 && !p.data.empty()) return static_cast<uint8_t>(p.data[0]);
  b.Fail(p.at, "a numeric parameter without a number");
}

// Marker ids from the labels: each label's trailing integer, when every
// label has a distinct one; else the point numbers.
std::vector<int> IdsOf(const std::vector<std::string>& labels, int points) {
  std::vector<int> ids;
  std::set<int> seen;
  for (int i = 0; i < points && i < static_cast<int>(labels.size()); ++i) {
    const std::string& l = labels[static_cast<size_t>(i)];
    size_t k = l.size();
    while (k > 0 && std::isdigit(static_cast<unsigned char>(l[k - 1]))) --k;
    if (k == l.size() || l.size() - k > 9) break;
    const int id = std::stoi(l.substr(k));
    if (!seen.insert(id).second) break;
    ids.push_back(id);
  }
  if (static_cast<int>(ids.size()) == points) return ids;
  ids.clear();
  for (int i = 0; i < points; ++i) ids.push_back(i);
  return ids;
}

void PutU16(std::string& s, size_t at, uint16_t v) {
  s[at] = static_cast<char>(v & 0xff);
  s[at + 1] = static_cast<char>(v >> 8);
}
void PutF32(std::string& s, size_t at, float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  for (int i = 0; i < 4; ++i) s[at + static_cast<size_t>(i)] = static_cast<char>((u >> (8 * i)) & 0xff);
}

}  // namespace

bool LooksLikeC3d(const std::string& bytes) {
  return bytes.size() >= kBlock && static_cast<uint8_t>(bytes[1]) == kKey && static_cast<uint8_t>(bytes[0]) >= 2;
}

MocapLog ParseMocapC3d(const std::string& bytes, const std::string& source, const MocapFormat& declared,
                       const MarkerLayout* layout) {
  const Bytes b(bytes, source);
  b.Need(0, kBlock, "the header block");
  if (b.U8(1) != kKey) b.Fail(1, fmt::format("not a C3D file (key byte {:#04x}, expected 0x50)", b.U8(1)));
  const int param_block = b.U8(0);
  if (param_block < 2) b.Fail(0, fmt::format("parameter section at block {} (the header is block 1)", param_block));
  int points = b.U16(2);
  const int analog_per_frame = b.U16(4);
  const int first_frame = b.U16(6);
  int64_t frames = static_cast<int64_t>(b.U16(8)) - first_frame + 1;
  const float scale = b.F32(12);
  const int data_block = b.U16(16);
  double rate = b.F32(20);
  if (!std::isfinite(scale) || scale == 0) b.Fail(12, fmt::format("scale factor {} (must be finite, not 0)", scale));
  const bool float_storage = scale < 0;

  const auto params = ReadParameters(b, static_cast<size_t>(param_block - 1) * kBlock);
  if (const Parameter* used = Find(params, "POINT:USED")) points = static_cast<int>(NumberOf(*used, b)) & 0xffff;
  if (const Parameter* f = Find(params, "POINT:FRAMES"); f && f->type == 4)
    frames = static_cast<int64_t>(NumberOf(*f, b));
  if (!(rate > 0 && std::isfinite(rate))) {
    const Parameter* r = Find(params, "POINT:RATE");
    rate = r ? NumberOf(*r, b) : 0;
  }
  if (!(rate > 0 && rate <= 1e6 && std::isfinite(rate)))
    b.Fail(20, fmt::format("frame rate {} Hz (must be in (0, 1e6])", rate));
  if (frames < 1 || frames > kMaxFrames) b.Fail(8, fmt::format("{} frames (1 to {})", frames, kMaxFrames));
  if (points < 1) b.Fail(2, "no 3-D points");

  // Units and up axis: the file's, merged with the caller's declarations.
  MocapFormat f;
  f.kind = MocapKind::kMarkers;
  if (const Parameter* u = Find(params, "POINT:UNITS")) {
    const std::string text = StringOf(*u);
    if (!(f.units = ParseLengthUnit(text))) b.Fail(u->at, fmt::format("POINT:UNITS '{}' (mm or m)", text));
  }
  if (const Parameter* y = Find(params, "POINT:Y_SCREEN")) {
    const std::string text = Upper(StringOf(*y));
    if (text == "+Z" || text == "+Y")
      f.up = text == "+Z" ? UpAxis::kZ : UpAxis::kY;
    else
      b.Fail(y->at, fmt::format("POINT:Y_SCREEN '{}' (+Z or +Y: the up axis)", text));
  }
  if (const Parameter* syn = Find(params, "SUBJECTS:SYNTHETIC")) f.synthetic = StringOf(*syn);
  MergeDeclaration(source, 0, "kind", f.kind, declared.kind);
  MergeDeclaration(source, 0, "units", f.units, declared.units);
  MergeDeclaration(source, 0, "up", f.up, declared.up);
  if (!f.units) throw InputError(source, 0, "units", "no POINT:UNITS in the file: declare them (--mocap-units)");
  if (!f.up) throw InputError(source, 0, "up", "no POINT:Y_SCREEN in the file: declare the up axis (--mocap-up)");
  const double to_m = *f.units == LengthUnit::kMillimetre ? 1e-3 : 1.0;

  std::vector<std::string> labels;
  if (const Parameter* l = Find(params, "POINT:LABELS")) labels = StringsOf(*l);
  const std::vector<int> ids = IdsOf(labels, points);
  if (layout)
    for (int id : ids)
      if (layout->IndexOf(id) < 0)
        throw InputError(source, 0, "POINT:LABELS",
                         fmt::format("marker id {} is not in the layout {}", id, layout->source));

  if (data_block < 2) b.Fail(16, fmt::format("data section at block {}", data_block));
  const size_t word = float_storage ? 4 : 2;
  const size_t per_frame = (static_cast<size_t>(points) * 4 + static_cast<size_t>(analog_per_frame)) * word;
  const size_t data = static_cast<size_t>(data_block - 1) * kBlock;
  if (data > b.size() || static_cast<uint64_t>(frames) > (b.size() - data) / std::max<size_t>(per_frame, 1))
    b.Fail(data, fmt::format("{} frames of {} points need {} bytes of data, the file has {}", frames, points,
                             static_cast<uint64_t>(frames) * per_frame, data > b.size() ? 0 : b.size() - data));

  MocapLog log;
  log.source = source;
  log.format = f;
  log.kind = MocapKind::kMarkers;
  log.frames.reserve(static_cast<size_t>(frames));
  const double s = std::abs(static_cast<double>(scale));
  for (int64_t k = 0; k < frames; ++k) {
    MocapFrame fr;
    // Frame numbers count from 1 at the capture's start.
    fr.t_s = static_cast<double>(first_frame - 1 + k) / rate;
    const size_t at = data + static_cast<size_t>(k) * per_frame;
    for (int p = 0; p < points; ++p) {
      const size_t q = at + static_cast<size_t>(p) * 4 * word;
      double x, y, z, residual;
      if (float_storage) {
        x = b.F32(q);
        y = b.F32(q + 4);
        z = b.F32(q + 8);
        residual = b.F32(q + 12);
      } else {
        x = b.I16(q) * s;
        y = b.I16(q + 2) * s;
        z = b.I16(q + 4) * s;
        residual = b.I16(q + 6);
      }
      if (!(residual >= 0)) continue;  // not seen in this frame (negative, or NaN)
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
        b.Fail(q, fmt::format("frame {}, point {}: a coordinate that is not a finite number", k + first_frame, p));
      MarkerObservation m;
      m.id = ids[static_cast<size_t>(p)];
      m.position = ToZUp(Eigen::Vector3d(x, y, z) * to_m, *f.up);
      fr.markers.push_back(m);
    }
    log.frames.push_back(std::move(fr));
  }
  return log;
}

std::string FormatMocapC3d(const MocapLog& log, const C3dWriteOptions& o) {
  HRLQ_CHECK(log.kind == MocapKind::kMarkers, "a C3D file holds markers");
  HRLQ_CHECK(o.rate_hz > 0, "a C3D file's rate is positive");
  std::vector<int> ids;
  for (const auto& fr : log.frames)
    for (const auto& m : fr.markers)
      if (std::find(ids.begin(), ids.end(), m.id) == ids.end()) ids.push_back(m.id);
  std::sort(ids.begin(), ids.end());
  HRLQ_CHECK(!ids.empty() && ids.size() < 256, "this writer writes 1 to 255 points (a label list's byte dimension)");
  HRLQ_CHECK(!log.frames.empty() && log.frames.size() < 65536, "this writer writes 1 to 65535 frames");
  // Frame numbers from 1 at time 0: the first frame's number carries the start.
  const double t0 = log.frames.front().t_s;
  const long first = std::lround(t0 * o.rate_hz) + 1;
  HRLQ_CHECK(first >= 1 && first + static_cast<long>(log.frames.size()) - 1 < 65536,
             "the frames' numbers fit a C3D header (time >= 0)");
  for (size_t k = 0; k < log.frames.size(); ++k)
    HRLQ_CHECK(std::abs(log.frames[k].t_s - static_cast<double>(first - 1 + static_cast<long>(k)) / o.rate_hz) < 1e-6,
               "the frames are at the writer's rate");
  const double from_m = o.units == LengthUnit::kMillimetre ? 1e3 : 1.0;

  // Parameter section: group POINT (1) and, when synthetic, SUBJECTS (2).
  std::string ps(4, '\0');
  ps[0] = 1;
  ps[1] = static_cast<char>(kKey);
  ps[3] = static_cast<char>(kIntel);
  auto entry = [&](int id, const std::string& name, const std::string& body) {
    const size_t at = ps.size();
    ps += static_cast<char>(name.size());
    ps += static_cast<char>(id);
    ps += name;
    ps += std::string(2, '\0');
    PutU16(ps, at + 2 + name.size(), static_cast<uint16_t>(2 + body.size()));
    ps += body;
  };
  auto group = [&](int id, const std::string& name) { entry(-id, name, std::string(1, '\0')); };
  auto param = [&](int gid, const std::string& name, int type, std::vector<int> dims, const std::string& data) {
    std::string body;
    body += static_cast<char>(type);
    body += static_cast<char>(dims.size());
    for (int d : dims) body += static_cast<char>(d);
    body += data;
    body += '\0';  // no description
    entry(gid, name, body);
  };
  auto i16 = [](int v) {
    std::string s(2, '\0');
    PutU16(s, 0, static_cast<uint16_t>(v));
    return s;
  };
  auto f32 = [](double v) {
    std::string s(4, '\0');
    PutF32(s, 0, static_cast<float>(v));
    return s;
  };
  auto chars = [&](int gid, const std::string& name, const std::string& text) {
    param(gid, name, -1, {static_cast<int>(text.size())}, text);
  };
  group(1, "POINT");
  param(1, "USED", 2, {}, i16(static_cast<int>(ids.size())));
  param(1, "SCALE", 4, {}, f32(-1.0));
  param(1, "RATE", 4, {}, f32(o.rate_hz));
  param(1, "DATA_START", 2, {}, i16(0));  // patched below
  param(1, "FRAMES", 2, {}, i16(static_cast<int>(log.frames.size())));
  chars(1, "UNITS", o.units == LengthUnit::kMillimetre ? "mm" : "m");
  chars(1, "Y_SCREEN", o.up == UpAxis::kZ ? "+Z" : "+Y");
  chars(1, "X_SCREEN", "+X");
  {
    constexpr int len = 8;
    std::string all;
    for (int id : ids) {
      std::string l = fmt::format("M{}", id);
      l.resize(len, ' ');
      all += l;
    }
    param(1, "LABELS", -1, {len, static_cast<int>(ids.size())}, all);
  }
  if (!o.synthetic.empty()) {
    group(2, "SUBJECTS");
    chars(2, "SYNTHETIC", o.synthetic.substr(0, 255));
  }
  // The last entry's offset is 0 (the end), then a terminating zero byte.
  ps += std::string(2, '\0');
  const size_t param_blocks = (ps.size() + kBlock - 1) / kBlock;
  ps.resize(param_blocks * kBlock, '\0');
  ps[2] = static_cast<char>(param_blocks);
  const int data_block = static_cast<int>(2 + param_blocks);
  const size_t ds = ps.find("DATA_START");
  HRLQ_CHECK(ds != std::string::npos, "DATA_START written");
  PutU16(ps, ds + 10 + 2 + 2, static_cast<uint16_t>(data_block));  // name, offset, type and dims

  std::string h(kBlock, '\0');
  h[0] = 2;
  h[1] = static_cast<char>(kKey);
  PutU16(h, 2, static_cast<uint16_t>(ids.size()));
  PutU16(h, 4, 0);
  PutU16(h, 6, static_cast<uint16_t>(first));
  PutU16(h, 8, static_cast<uint16_t>(first + static_cast<long>(log.frames.size()) - 1));
  PutF32(h, 12, -1.0f);
  PutU16(h, 16, static_cast<uint16_t>(data_block));
  PutF32(h, 20, static_cast<float>(o.rate_hz));

  std::string d(log.frames.size() * ids.size() * 16, '\0');
  for (size_t k = 0; k < log.frames.size(); ++k)
    for (size_t p = 0; p < ids.size(); ++p) {
      const size_t at = (k * ids.size() + p) * 16;
      const auto it = std::find_if(log.frames[k].markers.begin(), log.frames[k].markers.end(),
                                   [&](const MarkerObservation& m) { return m.id == ids[p]; });
      if (it == log.frames[k].markers.end()) {
        PutF32(d, at + 12, -1.0f);
        continue;
      }
      const Eigen::Vector3d q = FromZUp(it->position, o.up) * from_m;
      PutF32(d, at, static_cast<float>(q.x()));
      PutF32(d, at + 4, static_cast<float>(q.y()));
      PutF32(d, at + 8, static_cast<float>(q.z()));
      PutF32(d, at + 12, 0.0f);
    }
  return h + ps + d;
}

}  // namespace hrlq::logs
