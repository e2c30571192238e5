#pragma once
// Path specs for tests of the path code (task/path.h and what builds on it).
#include <Eigen/Core>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "task/path.h"
#include "task/path_io.h"

namespace hrlq::testing {

// A polyline centreline through `pts`, `width_m` wide, starting at the first
// point heading +x.
inline PathSpec Polyline(std::vector<Eigen::Vector2d> pts, double width_m = 0.5) {
  PathSpec s;
  s.kind = CentrelineKind::kPolyline;
  s.points = std::move(pts);
  s.width_m = width_m;
  s.start.xy = s.points[0];
  return s;
}

// A path file shipped in paths/ (e.g. "path1.yaml"), loaded.
inline std::shared_ptr<const Path> ShippedPath(const std::string& name) {
  return LoadPathFile(std::string(HRLQ_SOURCE_DIR) + "/paths/" + name);
}

}  // namespace hrlq::testing
