#include "task/path_io.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <set>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "io/yaml_fields.h"

namespace hrlq {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Where each value of the file came from, to name lines in geometric errors.
struct PathFileLines {
  std::map<std::string, int> field;  // "width_m" -> line, ...
  std::vector<int> point;            // line of each centreline point
  std::string points_field;          // "centreline.points" or "centreline.control_points"
};

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(int line, const std::string& field, const std::string& problem) const {
    throw InputError(source_, line, field, problem);
  }

  // 1-based line of a node; `fallback` for nodes without a mark (null values).
  static int Line(const YAML::Node& n, int fallback) {
    const int l = n.Mark().line;
    return l >= 0 ? l + 1 : fallback;
  }

  // Line of a field's value: its own for a value (which may sit below its
  // key), the key's for a missing value (yaml-cpp marks those oddly).
  static int ValueLine(const YAML::Node& v, int key_line) {
    return v.IsNull() ? key_line : Line(v, key_line);
  }

  static std::string Describe(const YAML::Node& n) {
    switch (n.Type()) {
      case YAML::NodeType::Null: return "no value";
      case YAML::NodeType::Sequence: return "a list";
      case YAML::NodeType::Map: return "a mapping";
      case YAML::NodeType::Scalar:
        return n.Tag() == "!" || n.Tag() == "tag:yaml.org,2002:str"
                   ? fmt::format("the string \"{}\"", n.Scalar())
                   : fmt::format("'{}'", n.Scalar());
      default: return "nothing";
    }
  }

  // The fields of a mapping, each with its key's line. Rejects a non-mapping,
  // repeated keys (yaml-cpp would silently keep the first), unknown keys and
  // missing required keys.
  struct Field {
    int line;  // of the key
    YAML::Node value;
  };
  std::map<std::string, Field> Mapping(const YAML::Node& node, const std::string& where, int line,
                                       const std::vector<std::string>& required,
                                       const std::vector<std::string>& optional) const {
    if (!node.IsMap())
      Fail(line, where, fmt::format("expected a mapping of fields, got {}", Describe(node)));
    std::map<std::string, Field> out;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const int key_line = Line(it->first, line);
      if (!it->first.IsScalar())
        Fail(key_line, where, fmt::format("keys must be plain names, got {}", Describe(it->first)));
      const std::string key = it->first.Scalar();
      const std::string name = where.empty() ? key : where + "." + key;
      const bool known = std::find(required.begin(), required.end(), key) != required.end() ||
                         std::find(optional.begin(), optional.end(), key) != optional.end();
      if (!known) {
        std::vector<std::string> all = required;
        all.insert(all.end(), optional.begin(), optional.end());
        Fail(key_line, name, UnknownKeyMessage(key, all));
      }
      if (out.count(key))
        Fail(key_line, name, fmt::format("repeated field (first on line {})", out.at(key).line));
      out.emplace(key, Field{key_line, it->second});
    }
    for (const auto& key : required)
      if (!out.count(key))
        Fail(line, where.empty() ? key : where + "." + key, "missing required field");
    return out;
  }

  double Number(const Field& f, const std::string& field) const {
    const YAML::Node& v = f.value;
    const int line = ValueLine(v, f.line);
    // Plain scalars have the tag "?", quoted ones "!"; an explicit tag must
    // be a numeric one.
    const std::string& tag = v.Tag();
    const bool numeric_tag =
        tag == "?" || tag == "tag:yaml.org,2002:float" || tag == "tag:yaml.org,2002:int";
    if (!v.IsScalar() || !numeric_tag)
      Fail(line, field, fmt::format("expected a number, got {}", Describe(v)));
    std::string text = v.Scalar();
    std::string lower = text;
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    std::string bare = lower;
    if (!bare.empty() && (bare[0] == '+' || bare[0] == '-')) bare.erase(0, 1);
    if (!bare.empty() && bare[0] == '.') bare.erase(0, 1);
    if (bare == "nan" || bare == "inf" || bare == "infinity")
      Fail(line, field, fmt::format("must be a finite number, got '{}'", text));
    // YAML allows a leading '+', from_chars does not.
    const char* b = text.data();
    const char* e = text.data() + text.size();
    if (b != e && *b == '+') ++b;
    double x = 0;
    const auto [ptr, ec] = std::from_chars(b, e, x);
    if (ec == std::errc::result_out_of_range)
      Fail(line, field, fmt::format("'{}' is out of the range of a double", text));
    if (ec != std::errc() || ptr != e || b == e)
      Fail(line, field, fmt::format("expected a number, got {}", Describe(v)));
    if (!std::isfinite(x)) Fail(line, field, fmt::format("must be a finite number, got '{}'", text));
    return x;
  }

  std::string Text(const Field& f, const std::string& field) const {
    if (!f.value.IsScalar())
      Fail(ValueLine(f.value, f.line), field, fmt::format("expected text, got {}", Describe(f.value)));
    return f.value.Scalar();
  }

  // A list of [x, y] pairs; records the line of each.
  std::vector<Eigen::Vector2d> Points(const Field& f, const std::string& field,
                                      std::vector<int>* lines) const {
    const YAML::Node& v = f.value;
    const int line = f.line;
    if (!v.IsSequence())
      Fail(line, field, fmt::format("expected a list of [x, y] points, got {}", Describe(v)));
    std::vector<Eigen::Vector2d> out;
    for (size_t i = 0; i < v.size(); ++i) {
      const YAML::Node p = v[i];
      const std::string name = fmt::format("{}[{}]", field, i);
      const int pl = ValueLine(p, line);
      if (!p.IsSequence() || p.size() != 2)
        Fail(pl, name, fmt::format("expected a point [x, y] (two numbers in metres), got {}{}",
                                   Describe(p),
                                   p.IsSequence() ? fmt::format(" of {} items", p.size()) : ""));
      Eigen::Vector2d xy;
      for (int k = 0; k < 2; ++k)
        xy[k] = Number(Field{pl, p[k]}, fmt::format("{}[{}]", name, k));
      out.push_back(xy);
      lines->push_back(pl);
    }
    return out;
  }

 private:
  static size_t EditDistance(const std::string& a, const std::string& b) {
    std::vector<size_t> d(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) d[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
      size_t prev = d[0];
      d[0] = i;
      for (size_t j = 1; j <= b.size(); ++j) {
        const size_t cur = d[j];
        d[j] = std::min({d[j] + 1, d[j - 1] + 1, prev + (a[i - 1] == b[j - 1] ? 0 : 1)});
        prev = cur;
      }
    }
    return d[b.size()];
  }
  static std::string UnknownKeyMessage(const std::string& key, const std::vector<std::string>& all) {
    std::string best;
    size_t best_d = 3;  // suggest only close spellings
    for (const auto& k : all) {
      const size_t d = EditDistance(key, k);
      if (d < best_d) {
        best_d = d;
        best = k;
      }
    }
    std::string msg = "unknown field";
    if (!best.empty()) msg += fmt::format(" (did you mean '{}'?)", best);
    std::string list;
    for (const auto& k : all) list += (list.empty() ? "" : ", ") + k;
    return msg + "; known fields: " + list;
  }

  std::string source_;
};

PathSpec ReadSpec(std::string_view text, const std::string& source, PathFileLines* lines) {
  const Reader rd(source);
  CheckYamlText(std::string(text), source);
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(std::string(text));
  } catch (const YAML::Exception& e) {
    rd.Fail(e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "YAML syntax error: " + e.msg);
  }
  if (docs.empty() || docs[0].IsNull())
    rd.Fail(0, "", "empty file: expected a mapping with width_m, centreline and start");
  if (docs.size() > 1) rd.Fail(Reader::Line(docs[1], 0), "", "expected one YAML document, got several");
  const YAML::Node& root = docs[0];

  const auto top = rd.Mapping(root, "", Reader::Line(root, 1), {"width_m", "centreline", "start"},
                              {"name", "description", "goal_radius_m", "time_limit_s"});
  PathSpec spec;
  // Field-level problems point at the key, where the field is named.
  auto line_of = [](const Reader::Field& f) { return f.line; };
  if (top.count("name")) spec.name = rd.Text(top.at("name"), "name");
  if (top.count("description")) spec.description = rd.Text(top.at("description"), "description");
  spec.width_m = rd.Number(top.at("width_m"), "width_m");
  lines->field["width_m"] = line_of(top.at("width_m"));

  const Reader::Field& cl = top.at("centreline");
  lines->field["centreline"] = cl.line;
  const auto c = rd.Mapping(cl.value, "centreline", line_of(cl), {},
                            {"points", "control_points", "resolution_m"});
  const bool poly = c.count("points") > 0, smooth = c.count("control_points") > 0;
  if (poly == smooth)
    rd.Fail(cl.line, "centreline",
            poly ? "give either points (a polyline) or control_points (a smooth curve), not both"
                 : "missing required field: points (a polyline) or control_points (a smooth curve)");
  spec.kind = poly ? CentrelineKind::kPolyline : CentrelineKind::kCatmullRom;
  lines->points_field = poly ? "centreline.points" : "centreline.control_points";
  const Reader::Field& pts = c.at(poly ? "points" : "control_points");
  lines->field["centreline"] = line_of(pts);
  spec.points = rd.Points(pts, lines->points_field, &lines->point);
  if (c.count("resolution_m")) {
    if (poly)
      rd.Fail(c.at("resolution_m").line, "centreline.resolution_m",
              "applies only to control_points; a polyline is used as given");
    spec.resolution_m = rd.Number(c.at("resolution_m"), "centreline.resolution_m");
    lines->field["centreline.resolution_m"] = line_of(c.at("resolution_m"));
  }

  const Reader::Field& st = top.at("start");
  lines->field["start"] = line_of(st);
  const auto s = rd.Mapping(st.value, "start", line_of(st), {"x", "y", "yaw_deg"}, {});
  spec.start.xy = {rd.Number(s.at("x"), "start.x"), rd.Number(s.at("y"), "start.y")};
  const double yaw_deg = rd.Number(s.at("yaw_deg"), "start.yaw_deg");
  if (std::abs(yaw_deg) > 360)
    rd.Fail(line_of(s.at("yaw_deg")), "start.yaw_deg",
            fmt::format("must be in [-360, 360] degrees, got {}", yaw_deg));
  spec.start.yaw_rad = yaw_deg * kPi / 180.0;

  if (top.count("goal_radius_m")) {
    spec.goal_radius_m = rd.Number(top.at("goal_radius_m"), "goal_radius_m");
    lines->field["goal_radius_m"] = line_of(top.at("goal_radius_m"));
  }
  if (top.count("time_limit_s")) {
    spec.time_limit_s = rd.Number(top.at("time_limit_s"), "time_limit_s");
    lines->field["time_limit_s"] = line_of(top.at("time_limit_s"));
  }
  if (spec.name.empty()) spec.name = std::filesystem::path(source).stem().string();
  return spec;
}

}  // namespace

std::shared_ptr<const Path> ParsePathYaml(std::string_view text, const std::string& source) {
  PathFileLines lines;
  PathSpec spec = ReadSpec(text, source, &lines);
  PathSpecProblem problem;
  auto path = Path::TryCreate(std::move(spec), &problem);
  if (path) return path;
  // Name the file's line and field of what the geometry check found.
  std::string field = problem.field;
  int line = 0;
  std::string message = problem.message;
  if (problem.point >= 0) {
    field = fmt::format("{}[{}]", lines.points_field, problem.point);
    line = lines.point.at(problem.point);
    if (problem.other_point >= 0 && problem.other_point != problem.point)
      message += fmt::format(" (point {} is on line {})", problem.other_point,
                             lines.point.at(problem.other_point));
  } else {
    if (field == "centreline" && !lines.points_field.empty()) field = lines.points_field;
    const auto it = lines.field.find(problem.field);
    line = it != lines.field.end() ? it->second : 0;
  }
  throw InputError(source, line, field, message);
}

std::shared_ptr<const Path> LoadPathFile(const std::filesystem::path& file) {
  return ParsePathYaml(ReadFileOrThrow(file), file.string());
}

}  // namespace hrlq
