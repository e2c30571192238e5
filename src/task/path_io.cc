#include "task/path_io.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>
#include <numbers>

#include <cmath>
#include <map>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "io/yaml_fields.h"

namespace hrlq {
namespace {

// Where each value of the file came from, to name lines in geometric errors.
struct PathFileLines {
  std::map<std::string, int> field;  // "width_m" -> line, ...
  std::vector<int> point;            // line of each centreline point
  std::string points_field;          // "centreline.points" or "centreline.control_points"
};

// A value's line: its own, or `fallback` for a missing value (yaml-cpp marks
// those oddly).
int ValueLine(const YAML::Node& v, int fallback) {
  return v.IsNull() || v.Mark().line < 0 ? fallback : v.Mark().line + 1;
}

// A list of [x, y] pairs; records the line of each.
std::vector<Eigen::Vector2d> ReadPoints(YamlFields& f, const char* key, const std::string& field,
                                        std::vector<int>* lines) {
  const YAML::Node v = f.Raw(key);
  const int line = f.LineOf(key);
  if (!v.IsSequence()) f.Fail(key, fmt::format("expected a list of [x, y] points, got {}", DescribeYaml(v)));
  std::vector<Eigen::Vector2d> out;
  for (size_t i = 0; i < v.size(); ++i) {
    const YAML::Node p = v[i];
    const std::string name = fmt::format("{}[{}]", field, i);
    const int pl = ValueLine(p, line);
    if (!p.IsSequence() || p.size() != 2)
      throw InputError(f.source(), pl, name,
                       fmt::format("expected a point [x, y] (two numbers in metres), got {}{}", DescribeYaml(p),
                                   p.IsSequence() ? fmt::format(" of {} items", p.size()) : ""));
    Eigen::Vector2d xy;
    for (int k = 0; k < 2; ++k)
      xy[k] = YamlNumber(p[k], f.source(), ValueLine(p[k], pl), fmt::format("{}[{}]", name, k));
    out.push_back(xy);
    lines->push_back(pl);
  }
  return out;
}

PathSpec ReadSpec(std::string_view text, const std::string& source, PathFileLines* lines) {
  // One document, no aliases, no repeated keys: LoadYamlString's checks.
  const YAML::Node root = LoadYamlString(std::string(text), source);
  if (!root || root.IsNull())
    throw InputError(source, 0, "", "empty file: expected a mapping with width_m, centreline and start");
  if (!root.IsMap())
    throw InputError(source, root.Mark().line + 1, "", "expected a mapping of fields, got " + DescribeYaml(root));
  YamlFields top(root, source, "");
  top.Keys({"width_m", "centreline", "start"}, {"name", "description", "goal_radius_m", "time_limit_s"});
  PathSpec spec;
  top.Field("name", &spec.name);
  top.Field("description", &spec.description);
  top.Field("width_m", &spec.width_m);
  lines->field["width_m"] = top.LineOf("width_m");

  lines->field["centreline"] = top.LineOf("centreline");
  top.Section("centreline", [&](YamlFields& c) {
    c.Keys({}, {"points", "control_points", "resolution_m"});
    const bool poly = c.Has("points"), smooth = c.Has("control_points");
    if (poly == smooth)
      top.Fail("centreline", poly ? "give either points (a polyline) or control_points (a smooth curve), not both"
                                  : "missing required field: points (a polyline) or control_points (a smooth curve)");
    spec.kind = poly ? CentrelineKind::kPolyline : CentrelineKind::kCatmullRom;
    const char* key = poly ? "points" : "control_points";
    lines->points_field = poly ? "centreline.points" : "centreline.control_points";
    lines->field["centreline"] = c.LineOf(key);
    spec.points = ReadPoints(c, key, lines->points_field, &lines->point);
    if (c.Has("resolution_m")) {
      if (poly) c.Fail("resolution_m", "applies only to control_points; a polyline is used as given");
      c.Field("resolution_m", &spec.resolution_m);
      lines->field["centreline.resolution_m"] = c.LineOf("resolution_m");
    }
  });

  lines->field["start"] = top.LineOf("start");
  top.Section("start", [&](YamlFields& s) {
    s.Keys({"x", "y", "yaw_deg"}, {});
    double yaw_deg = 0;
    s.Field("x", &spec.start.xy.x());
    s.Field("y", &spec.start.xy.y());
    s.Field("yaw_deg", &yaw_deg);
    if (std::abs(yaw_deg) > 360) s.Fail("yaw_deg", fmt::format("must be in [-360, 360] degrees, got {}", yaw_deg));
    spec.start.yaw_rad = yaw_deg * std::numbers::pi / 180.0;
  });

  for (const char* key : {"goal_radius_m", "time_limit_s"})
    if (top.Has(key)) lines->field[key] = top.LineOf(key);
  if (top.Has("goal_radius_m")) {
    double r = 0;
    top.Field("goal_radius_m", &r);
    spec.goal_radius_m = r;
  }
  top.Field("time_limit_s", &spec.time_limit_s);
  top.Finish();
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
      message += fmt::format(" (point {} is on line {})", problem.other_point, lines.point.at(problem.other_point));
  } else {
    if (field == "centreline" && !lines.points_field.empty()) field = lines.points_field;
    const auto it = lines.field.find(problem.field);
    line = it != lines.field.end() ? it->second : 0;
  }
  throw InputError(source, line, field, message);
}

std::shared_ptr<const Path> LoadPathFile(const std::filesystem::path& file) {
  return ParsePathYaml(ReadFileOrThrow(file, InputKind::kConfig), file.string());
}

}  // namespace hrlq
