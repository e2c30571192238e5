#include "latent/latent_sweep.h"

#include <fmt/format.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <exception>
#include <memory>
#include <numbers>
#include <sstream>

#include "control/rollout.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/progress_line.h"
#include "core/random.h"
#include "core/seed_tags.h"
#include "sim/minitaur_sim.h"

namespace hrlq::latent {
namespace {

double WrapPi(double a) { return std::remainder(a, 2 * std::numbers::pi); }

struct EpisodeOutcome {
  double forward_m = 0, left_m = 0, heading_change_rad = 0, path_length_m = 0, duration_s = 0;
  bool fell = false;
  std::vector<Eigen::Vector2d> track;
};

EpisodeOutcome Measure(const FixedCommandEpisode& e, const Pose2& start, int every) {
  EpisodeOutcome o;
  o.fell = e.fell;
  const Eigen::Vector2d origin = e.trajectory.front().com;
  const double c = std::cos(start.yaw_rad), s = std::sin(start.yaw_rad);
  auto to_start_frame = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d d = p - origin;
    return Eigen::Vector2d(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  };
  double yaw_prev = e.trajectory.front().rpy[2];
  for (size_t i = 0; i < e.trajectory.size(); ++i) {
    const TrajectorySample& t = e.trajectory[i];
    if (i > 0) {
      o.path_length_m += (t.com - e.trajectory[i - 1].com).norm();
      o.heading_change_rad += WrapPi(t.rpy[2] - yaw_prev);
      yaw_prev = t.rpy[2];
    }
    if (static_cast<int>(i) % every == 0 || i + 1 == e.trajectory.size()) o.track.push_back(to_start_frame(t.com));
  }
  const Eigen::Vector2d end = to_start_frame(e.trajectory.back().com);
  o.forward_m = end.x();
  o.left_m = end.y();
  o.duration_s = e.trajectory.back().t_s - e.trajectory.front().t_s;
  return o;
}

// Principal directions of displacement: least squares D ~ A [latent; 1]
// (D the n x 2 displacements), then the right singular vectors of A's 2 x k
// latent block. Returns the two directions and the R^2 of the fit.
void PrincipalDirections(const std::vector<const SweepPoint*>& pts, int k, Eigen::VectorXd* d1, Eigen::VectorXd* d2,
                         double* r2) {
  const int n = static_cast<int>(pts.size());
  Eigen::MatrixXd X(n, k + 1), D(n, 2);
  for (int i = 0; i < n; ++i) {
    X.row(i).head(k) = pts[i]->latent.transpose();
    X(i, k) = 1.0;
    D(i, 0) = pts[i]->forward_m;
    D(i, 1) = pts[i]->left_m;
  }
  const Eigen::MatrixXd B = X.colPivHouseholderQr().solve(D);  // (k + 1) x 2
  const Eigen::MatrixXd A = B.topRows(k).transpose();          // 2 x k
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  *d1 = svd.matrixV().col(0);
  *d2 = k > 1 ? Eigen::VectorXd(svd.matrixV().col(1)) : Eigen::VectorXd::Zero(k);
  // A fixed sign, so that runs agree: the largest component positive.
  for (Eigen::VectorXd* d : {d1, d2}) {
    Eigen::Index imax = 0;
    d->cwiseAbs().maxCoeff(&imax);
    if ((*d)(imax) < 0) *d = -*d;
  }
  const Eigen::MatrixXd resid = D - X * B;
  const Eigen::RowVector2d mean = D.colwise().mean();
  const double ss_tot = (D.rowwise() - mean).squaredNorm();
  *r2 = ss_tot > 0 ? 1.0 - resid.squaredNorm() / ss_tot : 0.0;
}

}  // namespace

const char* ToString(SweepSet s) { return s == SweepSet::kSlice ? "slice" : "cube"; }

std::string SweepOptions::Problem(int k) const {
  if (grid < 2 || grid > 101) return fmt::format("--grid: {} is not in [2, 101]", grid);
  if (steps < 1 || steps > kMaxSweepSteps) return fmt::format("--steps: {} is not in [1, {}]", steps, kMaxSweepSteps);
  if (starts < 1 || starts > 64) return fmt::format("--starts: {} is not in [1, 64]", starts);
  if (cube_samples < 0 || cube_samples > kMaxSweepSamples)
    return fmt::format("--samples: {} is not in [0, {}]", cube_samples, kMaxSweepSamples);
  if (corners && k > 10) return fmt::format("--corners: 2^{} vertices are too many (k <= 10)", k);
  if (trajectory_every < 1) return "trajectory_every must be >= 1";
  if (threads < 0 || threads > 1024) return fmt::format("--threads: {} is not in [0, 1024]", threads);
  // Memory: every episode's kept track, bounded before anything is allocated.
  const int64_t commands = int64_t{grid} * grid + (k > 2 ? cube_samples + (corners ? int64_t{1} << k : 0) : 0);
  const int64_t points = commands * starts * (steps / trajectory_every + 1);
  if (points > kMaxSweepTrackPoints)
    return fmt::format(
        "--steps: {} commands x {} starts x {} steps keep {} track points, more than {} (fewer "
        "--samples, --grid, --starts or --steps)",
        commands, starts, steps, points, kMaxSweepTrackPoints);
  for (int a : axes)
    if (k > 1 && (a < 0 || a >= k))
      return fmt::format("--axes: axis {} is past the policy's latent dimension k = {} (axes are 0 .. {})", a, k,
                         k - 1);
  if (k > 1 && axes[0] == axes[1]) return fmt::format("--axes: {},{} are not two different axes", axes[0], axes[1]);
  return "";
}

SweepResult RunLatentSweep(const HierarchicalPolicy& policy, const SweepOptions& o) {
  if (policy.method() != PolicyMethod::kLatent && policy.method() != PolicyMethod::kExpert)
    throw InputError("--policy", 0, "method",
                     fmt::format("a {} policy has no low-level command; the sweep needs a latent or expert policy",
                                 MethodName(policy.method())));
  const int k = policy.spec().CommandDim();
  const std::string problem = o.Problem(k);
  if (!problem.empty()) {
    const FieldProblem fp = SplitFieldProblem(problem);  // "--flag: problem"
    throw InputError(fp.field, 0, "", fp.problem);
  }

  SweepResult r;
  r.latent_dim = k;
  r.steps = o.steps;
  r.episode_s = o.steps * o.sim.control_period_s;
  r.axes = o.axes;
  // k = 1 (the expert's steering input): one row, u = the input, v = 0.
  for (int j = 0; j < (k == 1 ? 1 : o.grid); ++j)  // rows: v from -1 up; columns: u from -1 right
    for (int i = 0; i < o.grid; ++i) {
      SweepPoint p;
      p.set = SweepSet::kSlice;
      p.u = -1.0 + 2.0 * i / (o.grid - 1);
      p.v = k == 1 ? 0.0 : -1.0 + 2.0 * j / (o.grid - 1);
      p.latent = Eigen::VectorXd::Zero(k);
      if (k == 1) {
        p.latent[0] = p.u;
      } else {
        p.latent[o.axes[0]] = p.u;
        p.latent[o.axes[1]] = p.v;
      }
      r.points.push_back(std::move(p));
    }
  if (k > 2) {
    Rng rng(DeriveSeed(o.seed, {seed_tags::kSweepCube}));
    for (int n = 0; n < o.cube_samples; ++n) {
      SweepPoint p;
      p.set = SweepSet::kCube;
      p.latent.resize(k);
      for (int i = 0; i < k; ++i) p.latent[i] = rng.Uniform(-1.0, 1.0);
      r.points.push_back(std::move(p));
    }
    if (o.corners)
      for (int v = 0; v < (1 << k); ++v) {
        SweepPoint p;
        p.set = SweepSet::kCube;
        p.latent.resize(k);
        for (int i = 0; i < k; ++i) p.latent[i] = (v >> i) & 1 ? 1.0 : -1.0;
        r.points.push_back(std::move(p));
      }
  }

  // Every (command, start) episode on its own simulation; results by index.
  const int n_eps = static_cast<int>(r.points.size()) * o.starts;
  std::vector<EpisodeOutcome> outcomes(n_eps);
  const auto model = RobotModel::Create(o.sim.model);
  const ObsNormalisation norm = policy.normalisation();
  int done = 0;
  ProgressLine progress("latent sweep: episodes", n_eps);
  // An exception must not leave the OpenMP region: each is kept with its
  // episode and the first by index rethrown after it.
  std::vector<std::exception_ptr> errors(n_eps);
#pragma omp parallel num_threads(std::max(1, o.threads))
  {
    std::unique_ptr<MinitaurSim> sim;
#pragma omp for schedule(dynamic, 1)
    for (int e = 0; e < n_eps; ++e) {
      try {
        if (!sim) sim = std::make_unique<MinitaurSim>(model, o.sim);
        const int c = e / o.starts, s = e % o.starts;
        Pose2 start;
        start.yaw_rad = WrapPi(2 * std::numbers::pi * s / o.starts);
        const FixedCommandEpisode ep = RunFixedCommandEpisode(
            policy, norm, *sim, r.points[c].latent, o.steps, start,
            DeriveSeed(o.seed, {seed_tags::kSweepNoise, static_cast<uint64_t>(c), static_cast<uint64_t>(s)}));
        outcomes[e] = Measure(ep, start, o.trajectory_every);
#pragma omp critical
        {
          ++done;
          progress.Report(done, std::max(1, n_eps / 20));
        }
      } catch (...) {
        errors[e] = std::current_exception();
      }
    }
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);

  for (size_t c = 0; c < r.points.size(); ++c) {
    SweepPoint& p = r.points[c];
    double duration = 0;
    for (int s = 0; s < o.starts; ++s) {
      const EpisodeOutcome& e = outcomes[c * o.starts + s];
      p.forward_m += e.forward_m / o.starts;
      p.left_m += e.left_m / o.starts;
      p.heading_change_rad += e.heading_change_rad / o.starts;
      p.path_length_m += e.path_length_m / o.starts;
      p.fell_fraction += (e.fell ? 1.0 : 0.0) / o.starts;
      duration += e.duration_s / o.starts;
      p.tracks.push_back(e.track);
    }
    p.mean_speed_mps = duration > 0 ? p.path_length_m / duration : 0.0;
    p.turning_rate_radps = duration > 0 ? p.heading_change_rad / duration : 0.0;
    p.curvature_per_m = p.path_length_m > 0 ? p.heading_change_rad / p.path_length_m : 0.0;
  }
  r.summaries.push_back(Summarise(r.points, SweepSet::kSlice, o.turn_threshold_radps));
  if (k > 2 && (o.cube_samples > 0 || o.corners)) {
    SweepSummary cube = Summarise(r.points, SweepSet::kCube, o.turn_threshold_radps);
    std::vector<const SweepPoint*> pts;
    for (const SweepPoint& p : r.points)
      if (p.set == SweepSet::kCube) pts.push_back(&p);
    if (static_cast<int>(pts.size()) > k + 1) {
      PrincipalDirections(pts, k, &cube.direction_1, &cube.direction_2, &cube.linear_r2);
      // The plane of the figure: coordinates along the directions, scaled to
      // [-1, 1] by the cube's half-diagonal along them (|d| = 1, so |u| <= sqrt k).
      for (SweepPoint& p : r.points)
        if (p.set == SweepSet::kCube) {
          p.u = p.latent.dot(cube.direction_1) / std::sqrt(static_cast<double>(k)) * std::numbers::sqrt2;
          p.v = p.latent.dot(cube.direction_2) / std::sqrt(static_cast<double>(k)) * std::numbers::sqrt2;
        }
    }
    r.summaries.push_back(cube);
  }
  return r;
}

SweepSummary Summarise(const std::vector<SweepPoint>& points, SweepSet set, double thr) {
  SweepSummary s;
  s.set = set;
  bool first = true;
  int left = 0, right = 0, straight = 0;
  for (const SweepPoint& p : points) {
    if (p.set != set) continue;
    ++s.commands;
    if (p.fell_fraction >= 0.5) {
      ++s.fallen;
      continue;
    }
    if (first) {
      s.turning_rate_min_radps = s.turning_rate_max_radps = p.turning_rate_radps;
      s.speed_min_mps = s.speed_max_mps = p.mean_speed_mps;
      s.curvature_min_per_m = s.curvature_max_per_m = p.curvature_per_m;
      first = false;
    }
    s.turning_rate_min_radps = std::min(s.turning_rate_min_radps, p.turning_rate_radps);
    s.turning_rate_max_radps = std::max(s.turning_rate_max_radps, p.turning_rate_radps);
    s.speed_min_mps = std::min(s.speed_min_mps, p.mean_speed_mps);
    s.speed_max_mps = std::max(s.speed_max_mps, p.mean_speed_mps);
    s.curvature_min_per_m = std::min(s.curvature_min_per_m, p.curvature_per_m);
    s.curvature_max_per_m = std::max(s.curvature_max_per_m, p.curvature_per_m);
    if (p.turning_rate_radps > thr)
      ++left;
    else if (p.turning_rate_radps < -thr)
      ++right;
    else
      ++straight;
  }
  if (s.commands > 0) {
    s.share_left = static_cast<double>(left) / s.commands;
    s.share_right = static_cast<double>(right) / s.commands;
    s.share_straight = static_cast<double>(straight) / s.commands;
  }
  return s;
}

std::string SweepCsv(const SweepResult& r) {
  std::string out = "set,index,u,v";
  for (int i = 0; i < r.latent_dim; ++i) out += fmt::format(",latent_{}", i);
  out +=
      ",forward_m,left_m,heading_change_rad,path_length_m,mean_speed_mps,turning_rate_radps,fell_fraction,"
      "curvature_per_m\n";
  for (size_t i = 0; i < r.points.size(); ++i) {
    const SweepPoint& p = r.points[i];
    out += fmt::format("{},{},{},{}", ToString(p.set), i, FormatDouble(p.u), FormatDouble(p.v));
    for (int j = 0; j < r.latent_dim; ++j) out += "," + FormatDouble(p.latent[j]);
    for (double v : {p.forward_m, p.left_m, p.heading_change_rad, p.path_length_m, p.mean_speed_mps,
                     p.turning_rate_radps, p.fell_fraction, p.curvature_per_m})
      out += "," + FormatDouble(v);
    out += "\n";
  }
  return out;
}

std::string TracksCsv(const SweepResult& r) {
  std::ostringstream s;
  CsvWriter w(s, {"index", "start", "sample", "forward_m", "left_m"});
  for (size_t i = 0; i < r.points.size(); ++i)
    for (size_t st = 0; st < r.points[i].tracks.size(); ++st) {
      const auto& t = r.points[i].tracks[st];
      for (size_t n = 0; n < t.size(); ++n) {
        const double row[5] = {static_cast<double>(i), static_cast<double>(st), static_cast<double>(n), t[n].x(),
                               t[n].y()};
        w.Row(row);
      }
    }
  return s.str();
}

std::string SummaryCsv(const SweepResult& r) {
  std::string out =
      "set,commands,fallen,turning_rate_min_radps,turning_rate_max_radps,speed_min_mps,speed_max_mps,"
      "share_left,share_right,share_straight,linear_r2,curvature_min_per_m,curvature_max_per_m\n";
  for (const SweepSummary& s : r.summaries) {
    out += fmt::format("{},{},{}", ToString(s.set), s.commands, s.fallen);
    for (double v : {s.turning_rate_min_radps, s.turning_rate_max_radps, s.speed_min_mps, s.speed_max_mps, s.share_left,
                     s.share_right, s.share_straight})
      out += "," + FormatDouble(v);
    out += "," + (s.set == SweepSet::kCube ? FormatDouble(s.linear_r2) : std::string("NaN"));
    out += "," + FormatDouble(s.curvature_min_per_m) + "," + FormatDouble(s.curvature_max_per_m);
    out += "\n";
  }
  return out;
}

std::string SummaryText(const SweepResult& r) {
  std::string out;
  for (const SweepSummary& s : r.summaries) {
    out += fmt::format(
        "{:5} ({} commands): turning rate {:+.3f} .. {:+.3f} rad/s, speed {:.3f} .. {:.3f} m/s, "
        "curvature {:+.3f} .. {:+.3f} 1/m, left {:.0f}% / right {:.0f}% / straight {:.0f}% of the commands, {} fall\n",
        ToString(s.set), s.commands, s.turning_rate_min_radps, s.turning_rate_max_radps, s.speed_min_mps,
        s.speed_max_mps, s.curvature_min_per_m, s.curvature_max_per_m, 100 * s.share_left, 100 * s.share_right,
        100 * s.share_straight, s.fallen);
    if (s.set == SweepSet::kCube && s.direction_1.size() > 0) {
      auto vec = [](const Eigen::VectorXd& d) {
        std::string t;
        for (int i = 0; i < d.size(); ++i) t += fmt::format("{}{:+.2f}", i ? " " : "", d[i]);
        return t;
      };
      out += fmt::format("      principal directions of displacement: [{}], [{}] (linear fit R^2 {:.2f})\n",
                         vec(s.direction_1), vec(s.direction_2), s.linear_r2);
    }
  }
  return out;
}

}  // namespace hrlq::latent
