#include "replay/align.h"

#include <ceres/ceres.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "replay/solve.h"

namespace hrlq::replay {

bool AlignmentOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* name, double v) {
    *error = fmt::format("{} must be > 0, got {}", name, v);
    return false;
  };
  if (!(offset_grid_s > 0)) return fail("offset_grid_s", offset_grid_s);
  if (!(tilt_sigma_rad > 0)) return fail("tilt_sigma_rad", tilt_sigma_rad);
  if (!(yaw_sigma_rad > 0)) return fail("yaw_sigma_rad", yaw_sigma_rad);
  if (!(start_sigma_m > 0)) return fail("start_sigma_m", start_sigma_m);
  if (!(huber > 0)) return fail("huber", huber);
  if (!(max_gap_s > 0)) return fail("max_gap_s", max_gap_s);
  if (sample_stride < 1) return fail("sample_stride", sample_stride);
  if (!(kernel_periods >= 0 && kernel_periods <= 10)) {
    *error = fmt::format("kernel_periods must be in [0, 10], got {}", kernel_periods);
    return false;
  }
  if (offset_min_s && offset_max_s && !(*offset_min_s <= *offset_max_s)) {
    *error = fmt::format("offset range [{}, {}] is empty", *offset_min_s, *offset_max_s);
    return false;
  }
  return true;
}

Eigen::Vector2d AlignmentResult::ToPath(const Eigen::Vector2d& xy) const {
  return Eigen::Rotation2Dd(frame_yaw_rad) * xy + frame_shift_m;
}

namespace {

double Scalar(double x) { return x; }
template <class J>
double Scalar(const J& j) {
  return j.a;
}

// A pose signal as series (the robot log's valid steps, or the capture's
// valid poses); yaw unwrapped so that interpolation never crosses the +-pi
// cut. Linear interpolation, none across gaps longer than max_gap.
struct Series {
  std::vector<double> t, roll, pitch, yaw, x, y;
  double max_gap = 0.05;

  void Push(double time, const Eigen::Vector3d& rpy, const Eigen::Vector2d& xy) {
    t.push_back(time);
    roll.push_back(rpy[0]);
    pitch.push_back(rpy[1]);
    yaw.push_back(yaw.empty() ? rpy[2] : yaw.back() + std::remainder(rpy[2] - yaw.back(), 2 * M_PI));
    x.push_back(xy.x());
    y.push_back(xy.y());
  }
  int Bracket(double tm) const {
    if (t.size() < 2 || tm < t.front() || tm >= t.back()) return -1;
    const int i = static_cast<int>(std::upper_bound(t.begin(), t.end(), tm) - t.begin()) - 1;
    if (t[i + 1] - t[i] > max_gap) return -1;
    return i;
  }
  // out: roll, pitch, yaw, x, y at time tm. False where not covered.
  // With kernel_s > 0: Gaussian kernel smoothing of that width over the
  // neighbouring samples, else linear interpolation. Linear interpolation
  // of a noisy signal has a noise variance that depends on where between two
  // samples tm falls (half as large half-way), which biases a clock fit by up
  // to half a sample period; a kernel a sample period wide has nearly
  // constant variance, and being symmetric it shifts no phase.
  template <class T>
  bool At(const T& tm, T out[5]) const {
    const int i = Bracket(Scalar(tm));
    if (i < 0) return false;
    const std::vector<double>* v[5] = {&roll, &pitch, &yaw, &x, &y};
    if (kernel_s <= 0) {
      const T a = (tm - t[i]) / (t[i + 1] - t[i]);
      for (int k = 0; k < 5; ++k) out[k] = (*v[k])[i] + a * ((*v[k])[i + 1] - (*v[k])[i]);
      return true;
    }
    T wsum(0);
    for (int k = 0; k < 5; ++k) out[k] = T(0);
    const int n = static_cast<int>(t.size());
    for (int j = std::max(0, i - 4); j <= std::min(n - 1, i + 5); ++j) {
      const double d = Scalar(tm) - t[j];
      if (std::abs(d) > 4 * kernel_s) continue;
      const T u = (tm - t[j]) / kernel_s;
      const T w = exp(T(-0.5) * u * u);
      wsum += w;
      for (int k = 0; k < 5; ++k) out[k] += w * (*v[k])[j];
    }
    for (int k = 0; k < 5; ++k) out[k] /= wsum;
    return true;
  }
  double kernel_s = 0;
};

// One capture frame's orientation against the robot log resampled at the
// frame's robot time (the log, not the capture, is resampled: it is the
// faster and less noisy signal; see Series::At).
// clock = {offset, drift}; frame = {yaw, shift x, shift y}.
struct FrameResidual {
  const Series* robot;
  double tm, roll, pitch, yaw;
  double tilt_w, yaw_w;
  template <class T>
  bool operator()(const T* clock, const T* frame, T* r) const {
    const T tr = (T(tm) - clock[0]) / (T(1) + clock[1]);
    T v[5];
    if (!robot->At(tr, v)) {
      r[0] = r[1] = r[2] = T(0);
      return true;
    }
    r[0] = (T(roll) - v[0]) * T(tilt_w);
    r[1] = (T(pitch) - v[1]) * T(tilt_w);
    T e = T(yaw) + frame[0] - v[2];
    e -= T(2 * M_PI * std::round(Scalar(e) / (2 * M_PI)));
    r[2] = e * T(yaw_w);
    return true;
  }
};

// Without a recorded position: the capture's position at the robot's t = 0,
// mapped to the path frame, is the path's start.
struct StartResidual {
  const Series* mocap;
  Eigen::Vector2d start;
  double w;
  template <class T>
  bool operator()(const T* clock, const T* frame, T* r) const {
    T v[5];
    if (!mocap->At(clock[0], v)) {
      r[0] = r[1] = T(0);
      return true;
    }
    const T c = cos(frame[0]), sn = sin(frame[0]);
    r[0] = (c * v[3] - sn * v[4] + frame[1] - T(start.x())) * T(w);
    r[1] = (sn * v[3] + c * v[4] + frame[2] - T(start.y())) * T(w);
    return true;
  }
};

double Wrap(double a) { return std::remainder(a, 2 * M_PI); }

}  // namespace

AlignmentResult AlignClocksAndFrames(const logs::RobotLog& robot_log, const std::vector<MarkerPose>& mocap,
                                     const std::string& mocap_source, const AlignmentOptions& o) {
  std::string err;
  if (!o.IsValid(&err)) throw InputError("alignment options", 0, "", err);
  Series ms;  // capture, for the start anchor and the search range
  ms.max_gap = o.max_gap_s;
  struct Frame {
    double t;
    Eigen::Vector3d rpy;
    Eigen::Vector2d xy;
  };
  std::vector<Frame> frames;
  int valid_index = 0;
  for (const MarkerPose& p : mocap) {
    if (!p.valid) continue;
    ms.Push(p.t_s, p.rpy, p.position.head<2>());
    if (valid_index++ % o.sample_stride == 0) frames.push_back({p.t_s, p.rpy, p.position.head<2>()});
  }
  if (frames.size() < 2) throw InputError(mocap_source, 0, "", "fewer than 2 frames with a pose: nothing to align");
  Series robot;
  robot.max_gap = o.max_gap_s;
  for (const auto& s : robot_log.steps)
    if (s.valid) robot.Push(s.t_s, s.base_rpy, s.base_position.head<2>());
  if (robot.t.size() < 2) throw InputError(robot_log.source, 0, "", "fewer than 2 valid steps: nothing to align");
  {
    std::vector<double> dt;
    for (size_t i = 1; i < robot.t.size(); ++i) dt.push_back(robot.t[i] - robot.t[i - 1]);
    std::nth_element(dt.begin(), dt.begin() + dt.size() / 2, dt.end());
    robot.kernel_s = o.kernel_periods * dt[dt.size() / 2];
  }
  const double tr0 = robot.t.front(), tr1 = robot.t.back(), span = tr1 - tr0;
  const double lo = o.offset_min_s.value_or(ms.t.front() - tr0 - 0.5 * span);
  const double hi = o.offset_max_s.value_or(ms.t.back() - tr1 + 0.5 * span);

  // Grid search of the offset (drift 0) on a uniform resampling of the robot log.
  const double h = o.offset_grid_s;
  const int grid = static_cast<int>(std::floor(span / h)) + 1;
  std::vector<double> groll(grid, NAN), gpitch(grid, NAN), gyaw(grid, NAN);
  for (int g = 0; g < grid; ++g) {
    double v[5];
    if (robot.At(tr0 + g * h, v)) {
      groll[g] = v[0];
      gpitch[g] = v[1];
      gyaw[g] = v[2];
    }
  }
  const double tw = 1 / (o.tilt_sigma_rad * o.tilt_sigma_rad), yw = 2 / (o.yaw_sigma_rad * o.yaw_sigma_rad);
  double best_cost = std::numeric_limits<double>::infinity(), best_offset = NAN, best_yaw = 0;
  const int candidates = static_cast<int>(std::floor((hi - lo) / h)) + 1;
  // Frames that could overlap: at most those within the robot's span for some offset.
  const int min_overlap = std::max(3, static_cast<int>(0.5 * span / std::max(1e-9, (ms.t.back() - ms.t.front())) *
                                                       static_cast<double>(frames.size())));
  for (int c = 0; c < candidates; ++c) {
    const double off = lo + c * h;
    double cost = 0, sc = 0, ss = 0;
    int n = 0;
    // Only the frames within the robot log's span at this offset (frames are
    // in time order): the search costs candidates x frames in one robot-log
    // span, linear in the capture's length, not quadratic.
    const double first_t = off + tr0 - h, last_t = off + tr0 + grid * h;
    const auto begin =
        std::lower_bound(frames.begin(), frames.end(), first_t, [](const Frame& f, double t) { return f.t < t; });
    for (auto it = begin; it != frames.end() && it->t <= last_t; ++it) {
      const Frame& f = *it;
      const long g = std::lround((f.t - off - tr0) / h);
      if (g < 0 || g >= grid || std::isnan(groll[g])) continue;
      const double dr = f.rpy[0] - groll[g], dp = f.rpy[1] - gpitch[g];
      cost += tw * (dr * dr + dp * dp);
      sc += std::cos(gyaw[g] - f.rpy[2]);
      ss += std::sin(gyaw[g] - f.rpy[2]);
      ++n;
    }
    if (n < min_overlap) continue;
    const double resultant = std::hypot(sc, ss) / n;
    cost = (cost + yw * n * (1 - resultant)) / n;
    if (cost < best_cost) {
      best_cost = cost;
      best_offset = off;
      best_yaw = std::atan2(ss, sc);
    }
  }
  if (std::isnan(best_offset))
    throw InputError(mocap_source, 0, "",
                     fmt::format("the capture does not overlap the robot log ({} s to {} s) for any clock offset in "
                                 "[{:.3f}, {:.3f}] s",
                                 tr0, tr1, lo, hi));

  double clock[2] = {best_offset, 0};
  double frame[3] = {best_yaw, 0, 0};
  const bool use_position = robot_log.position_measured;
  // The anchor: where the robot was at its t = 0, in the path frame (its
  // logged position if it has one, else the path's start).
  const Eigen::Vector2d anchor = use_position ? Eigen::Vector2d(robot.x.front(), robot.y.front()) : o.start.xy;
  {
    double v[5];
    const double tm = std::clamp(best_offset, ms.t.front(), ms.t.back() - 1e-9);
    if (!ms.At(tm, v)) {
      v[3] = frames.front().xy.x();
      v[4] = frames.front().xy.y();
    }
    const Eigen::Vector2d shift = anchor - Eigen::Rotation2Dd(best_yaw) * Eigen::Vector2d(v[3], v[4]);
    frame[1] = shift.x();
    frame[2] = shift.y();
  }

  constexpr int kMaxIterations = 100;
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::HuberLoss loss(o.huber);
  auto residual = [&](const Frame& f) {
    return FrameResidual{&robot, f.t, f.rpy[0], f.rpy[1], f.rpy[2], 1 / o.tilt_sigma_rad, 1 / o.yaw_sigma_rad};
  };
  // Stage 1, the clock and the frame's yaw from orientation alone.
  ceres::Problem p1(po);
  for (const auto& f : frames)
    p1.AddResidualBlock(new ceres::AutoDiffCostFunction<FrameResidual, 3, 2, 3>(new FrameResidual(residual(f))), &loss,
                        clock, frame);
  p1.SetManifold(frame, new ceres::SubsetManifold(3, {1, 2}));
  const bool fit_drift = o.fit_drift && span >= o.min_span_for_drift_s;
  if (!fit_drift) p1.SetManifold(clock, new ceres::SubsetManifold(2, {1}));
  const ceres::Solver::Summary s1 = SolveSmallProblem(&p1, kMaxIterations);
  // Stage 2, the frame (yaw and shift) with the clock held: the yaw residuals
  // and the start anchor.
  ceres::Problem p2(po);
  for (const auto& f : frames)
    p2.AddResidualBlock(new ceres::AutoDiffCostFunction<FrameResidual, 3, 2, 3>(new FrameResidual(residual(f))), &loss,
                        clock, frame);
  p2.AddResidualBlock(
      new ceres::AutoDiffCostFunction<StartResidual, 2, 2, 3>(new StartResidual{&ms, anchor, 1 / o.start_sigma_m}),
      nullptr, clock, frame);
  p2.SetParameterBlockConstant(clock);
  const ceres::Solver::Summary summary = SolveSmallProblem(&p2, kMaxIterations);

  AlignmentResult a;
  a.clock_offset_s = clock[0];
  a.clock_drift = clock[1];
  a.frame_yaw_rad = Wrap(frame[0]);
  a.frame_shift_m = {frame[1], frame[2]};
  a.iterations = static_cast<int>(s1.iterations.size() + summary.iterations.size());
  a.initial_cost = s1.initial_cost;
  a.final_cost = summary.final_cost;
  a.termination = ceres::TerminationTypeToString(summary.termination_type);
  a.termination = ceres::TerminationTypeToString(s1.termination_type) + std::string(", ") + a.termination;
  a.brief_report = s1.BriefReport() + "; " + summary.BriefReport();
  a.used_position = use_position;
  a.drift_fitted = fit_drift;

  // Residual statistics, unweighted.
  double st = 0, sy = 0, sp = 0;
  for (const auto& f : frames) {
    double v[5];
    if (!robot.At(a.RobotTime(f.t), v)) continue;
    ++a.samples;
    st += std::pow(f.rpy[0] - v[0], 2) + std::pow(f.rpy[1] - v[1], 2);
    sy += std::pow(Wrap(f.rpy[2] + frame[0] - v[2]), 2);
    if (use_position) sp += (a.ToPath(f.xy) - Eigen::Vector2d(v[3], v[4])).squaredNorm();
  }
  if (a.samples) {
    a.tilt_rms_rad = std::sqrt(st / (2 * a.samples));
    a.yaw_rms_rad = std::sqrt(sy / a.samples);
    if (use_position) a.position_rms_m = std::sqrt(sp / a.samples);
  }

  // Uncertainties: the clock's and the frame yaw's from stage 1 by the
  // block bootstrap (the residuals of neighbouring frames are correlated:
  // the gait's oscillation, the capture's occlusions; solve.h), the shift's
  // from stage 2 (given the clock: it rests on the start anchor, one
  // residual, nothing to resample) by Ceres' covariance scaled by its
  // reduced chi-square. Ceres' independent-residual sigmas of the clock and
  // yaw are kept for comparison.
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = -1;
  {
    ceres::Covariance cov(co);
    const std::vector<std::pair<const double*, const double*>> blocks = {{clock, clock}};
    if (cov.Compute(blocks, &p1)) {
      const double chi2 = 2 * s1.final_cost / std::max(1, s1.num_residuals_reduced - (fit_drift ? 3 : 2));
      double cc[4];
      cov.GetCovarianceBlock(clock, clock, cc);
      a.clock_offset_std_s = std::sqrt(chi2 * cc[0]);
      a.clock_drift_std = std::sqrt(chi2 * cc[3]);
    }
  }
  {
    ceres::Covariance cov(co);
    const std::vector<std::pair<const double*, const double*>> blocks = {{frame, frame}};
    if (cov.Compute(blocks, &p2)) {
      const double chi2 = 2 * summary.final_cost / std::max(1, summary.num_residuals_reduced - 3);
      double cf[9];
      cov.GetCovarianceBlock(frame, frame, cf);
      a.frame_yaw_std_rad = std::sqrt(chi2 * cf[0]);
      a.frame_shift_std_m = {std::sqrt(chi2 * cf[4]), std::sqrt(chi2 * cf[8])};
    }
  }
  a.clock_offset_std_iid_s = a.clock_offset_std_s;
  a.clock_drift_std_iid = a.clock_drift_std;
  a.frame_yaw_std_iid_rad = a.frame_yaw_std_rad;
  {
    std::vector<int> step_of(3 * frames.size());
    for (size_t i = 0; i < step_of.size(); ++i) step_of[i] = static_cast<int>(i / 3);
    const BlockBootstrap b = BlockBootstrapStd(&p1, step_of, 400, 1, {clock, frame});
    // Columns: the clock's tangent (offset, and drift when fitted), then the yaw.
    if (b.std.size() == (fit_drift ? 3u : 2u)) {
      a.bootstrap_block_frames = b.block_steps;
      a.clock_offset_std_s = b.std[0];
      if (fit_drift) a.clock_drift_std = b.std[1];
      a.frame_yaw_std_rad = b.std.back();
    }
  }
  return a;
}

std::string FormatAlignment(const AlignmentResult& a) {
  std::string o;
  o += fmt::format("clock_offset_s: {:.6f}  # +- {:.6f} (1 sigma, block bootstrap; {:.6f} for independent residuals)\n",
                   a.clock_offset_s, a.clock_offset_std_s, a.clock_offset_std_iid_s);
  if (a.drift_fitted)
    o += fmt::format("clock_drift: {:.3e}  # +- {:.3e}\n", a.clock_drift, a.clock_drift_std);
  else
    o += "clock_drift: 0  # held: the log is too short to observe it\n";
  o += fmt::format("frame_yaw_rad: {:.6f}  # +- {:.6f} ({:.6f} for independent residuals)\n", a.frame_yaw_rad,
                   a.frame_yaw_std_rad, a.frame_yaw_std_iid_rad);
  o += fmt::format("bootstrap_block_frames: {}\n", a.bootstrap_block_frames);
  o += fmt::format("frame_shift_m: [{:.5f}, {:.5f}]  # +- [{:.5f}, {:.5f}]\n", a.frame_shift_m.x(), a.frame_shift_m.y(),
                   a.frame_shift_std_m.x(), a.frame_shift_std_m.y());
  o += fmt::format("samples: {}\n", a.samples);
  o += fmt::format("tilt_rms_rad: {:.5f}\nyaw_rms_rad: {:.5f}\n", a.tilt_rms_rad, a.yaw_rms_rad);
  o += fmt::format("position_rms_m: {}\n", a.used_position ? fmt::format("{:.5f}", a.position_rms_m) : "n/a");
  o += fmt::format("anchor: {}\n", a.used_position ? "robot log base position" : "path start pose");
  o += fmt::format("ceres: {{iterations: {}, initial_cost: {:.6g}, final_cost: {:.6g}, termination: {}}}\n",
                   a.iterations, a.initial_cost, a.final_cost, a.termination);
  return o;
}

}  // namespace hrlq::replay
