#include "task/taut_curve.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hrlq {
namespace {

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

double WrapAngle(double a) {
  a = std::fmod(a + std::numbers::pi, 2 * std::numbers::pi);
  if (a < 0) a += 2 * std::numbers::pi;
  return a - std::numbers::pi;
}

// Portal ends built in different ways (a station's inner end and the mitre
// point) can differ in the last bits; closer than a nanometre counts as the
// same point, so that a degenerate side of the funnel is recognised.
bool Same(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return (a - b).squaredNorm() < 1e-18; }

Eigen::Vector2d Perp(const Eigen::Vector2d& t) { return {-t.y(), t.x()}; }

Eigen::Vector2d Rotate(const Eigen::Vector2d& v, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

struct Portal {
  Eigen::Vector2d left, right;  // ends, to the left and right of the direction of travel
};

// The shortest path through the portals, from the first (a point) to the
// last (a point): the funnel algorithm ("simple stupid funnel", as in
// Recast/Detour), O(portals) but for restarts.
std::vector<Eigen::Vector2d> Funnel(const std::vector<Portal>& portals) {
  std::vector<Eigen::Vector2d> path = {portals.front().left};
  Eigen::Vector2d apex = portals.front().left, left = apex, right = apex;
  int apex_i = 0, left_i = 0, right_i = 0;
  // A funnel corner is on the path: it becomes the apex of a new funnel,
  // scanned again from its portal (returned).
  auto restart_at = [&](Eigen::Vector2d corner, int corner_i) {
    path.push_back(corner);
    apex = left = right = corner;
    apex_i = left_i = right_i = corner_i;
    return apex_i;
  };
  for (int i = 1; i < static_cast<int>(portals.size()); ++i) {
    const Eigen::Vector2d& pl = portals[i].left;
    const Eigen::Vector2d& pr = portals[i].right;
    // The right side: tighten the funnel if pr is not to its right.
    if (Cross(right - apex, pr - apex) >= 0) {
      if (Same(apex, right) || Same(apex, left) || Cross(left - apex, pr - apex) < 0) {
        right = pr;
        right_i = i;
      } else {  // crosses the left side: the left corner is on the path
        i = restart_at(left, left_i);
        continue;
      }
    }
    // The left side, mirrored.
    if (Cross(left - apex, pl - apex) <= 0) {
      if (Same(apex, left) || Same(apex, right) || Cross(right - apex, pl - apex) > 0) {
        left = pl;
        left_i = i;
      } else {
        i = restart_at(right, right_i);
        continue;
      }
    }
  }
  if (!Same(path.back(), portals.back().left)) path.push_back(portals.back().left);
  return path;
}

}  // namespace

TautCurve ComputeTautCurve(const Path& path) {
  const auto& v = path.samples();
  const auto& sv = path.arc_length();
  const Eigen::Vector2d start = path.start().xy;
  const Eigen::Vector2d goal = path.goal();
  const double r_goal = path.goal_radius_m();
  const double h = path.half_width_m();
  const double s0 = path.Project(start).s_m;
  const int n = static_cast<int>(v.size());
  // Cross-sections every 2 cm (a quarter of the half-width on narrow paths),
  // farther apart on a path so long that they would pass kMaxPortals: the
  // work and memory scale with the path up to that bound (a straight stretch
  // needs none between its ends; the shipped paths have about 500).
  constexpr double kMaxPortals = 2e6;
  const double ds = std::max(std::min(0.02, h / 4), path.Length() / kMaxPortals);
  constexpr double kFanStep = 5 * std::numbers::pi / 180;

  std::vector<Eigen::Vector2d> t(n - 1);
  for (int i = 0; i + 1 < n; ++i) t[i] = (v[i + 1] - v[i]).normalized();
  // Signed turn at each vertex (+ left) and how far before and after it the
  // inner offset lines meet (the mitre point's inset).
  std::vector<double> turn(n, 0.0), inset(n, 0.0);
  for (int k = 1; k + 1 < n; ++k) {
    turn[k] = std::atan2(Cross(t[k - 1], t[k]), t[k - 1].dot(t[k]));
    inset[k] = h * std::tan(0.5 * std::abs(turn[k]));
  }
  auto keep = [&](double s, const Eigen::Vector2d& q) { return s > s0 + 1e-9 && (q - goal).norm() > r_goal; };

  std::vector<Portal> portals = {{start, start}};
  for (int i = 0; i + 1 < n; ++i) {
    const double len = sv[i + 1] - sv[i];
    const Eigen::Vector2d nrm = Perp(t[i]);
    // Cross-sections of segment i, clear of the mitre zones at its ends.
    const double a = inset[i], b = len - inset[i + 1];
    if (a <= b) {
      const int m = std::max(1, static_cast<int>(std::ceil((b - a) / ds)));
      for (int k = 0; k <= m; ++k) {
        const double u = a + (b - a) * k / m;
        const Eigen::Vector2d q = v[i] + u * t[i];
        if (keep(sv[i] + u, q)) portals.push_back({q + h * nrm, q - h * nrm});
      }
    }
    // The fan at vertex i + 1: from its inner mitre point to the outer arc.
    const int k = i + 1;
    if (k + 1 < n && turn[k] != 0 && keep(sv[k], v[k])) {
      const double side = turn[k] > 0 ? 1 : -1;  // the inner side: + left
      const Eigen::Vector2d mitre = v[k] - inset[k] * t[k - 1] + side * h * nrm;
      const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(turn[k]) / kFanStep)));
      for (int f = 0; f <= steps; ++f) {
        const Eigen::Vector2d outer = v[k] - side * h * Rotate(nrm, turn[k] * f / steps);
        portals.push_back(side > 0 ? Portal{mitre, outer} : Portal{outer, mitre});
      }
    }
  }
  portals.push_back({goal, goal});

  TautCurve out;
  out.portals = static_cast<int>(portals.size());
  std::vector<Eigen::Vector2d> full = Funnel(portals);
  // The shortest path to the goal disc: the one to its centre, up to where
  // it enters the disc.
  out.points.push_back(full.front());
  for (size_t k = 0; k + 1 < full.size(); ++k) {
    const Eigen::Vector2d p = full[k], q = full[k + 1];
    if ((q - goal).norm() > r_goal) {
      out.points.push_back(q);
      continue;
    }
    // Entry of segment p -> q into the disc: |p + x (q - p) - goal| = r_goal.
    const Eigen::Vector2d d = q - p, w = p - goal;
    const double A = d.squaredNorm(), B = 2 * w.dot(d), C = w.squaredNorm() - r_goal * r_goal;
    double x = 0;
    if (A > 0 && C > 0) x = (-B - std::sqrt(std::max(0.0, B * B - 4 * A * C))) / (2 * A);
    out.points.push_back(p + std::clamp(x, 0.0, 1.0) * d);
    break;
  }

  // Length and turning, from the start heading, over legs longer than a
  // micrometre.
  double heading = path.start().yaw_rad;
  double left = 0, right = 0;
  for (size_t k = 0; k + 1 < out.points.size(); ++k) {
    const Eigen::Vector2d d = out.points[k + 1] - out.points[k];
    const double len = d.norm();
    out.length_m += len;
    if (len < 1e-6) continue;
    const double next = std::atan2(d.y(), d.x());
    const double dh = WrapAngle(next - heading);
    if (dh > 0)
      left += dh;
    else
      right -= dh;
    heading = next;
  }
  out.left_turn_deg = left * 180 / std::numbers::pi;
  out.right_turn_deg = right * 180 / std::numbers::pi;
  out.final_heading_deg = WrapAngle(heading) * 180 / std::numbers::pi;
  return out;
}

}  // namespace hrlq
