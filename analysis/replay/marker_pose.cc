#include "replay/marker_pose.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <fmt/format.h>

#include <Eigen/SVD>
#include <cmath>

#include "core/error.h"
#include "replay/solve.h"
#include "sim/world.h"

namespace hrlq::replay {

bool MarkerPoseOptions::IsValid(std::string* error) const {
  if (!(huber_m > 0 && std::isfinite(huber_m))) {
    *error = fmt::format("huber_m must be > 0, got {}", huber_m);
    return false;
  }
  if (max_iterations < 0) {
    *error = fmt::format("max_iterations must be >= 0, got {}", max_iterations);
    return false;
  }
  if (!(outlier_m > 0)) {
    *error = fmt::format("outlier_m must be > 0, got {}", outlier_m);
    return false;
  }
  return true;
}

namespace {

// One marker: R b + t - m, with R as angle-axis pose[0..2], t = pose[3..5].
struct MarkerResidual {
  MarkerResidual(const Eigen::Vector3d& body, const Eigen::Vector3d& measured) : b(body), m(measured) {}
  template <class T>
  bool operator()(const T* pose, T* r) const {
    const T bb[3] = {T(b.x()), T(b.y()), T(b.z())};
    T p[3];
    ceres::AngleAxisRotatePoint(pose, bb, p);
    for (int k = 0; k < 3; ++k) r[k] = p[k] + pose[3 + k] - T(m[k]);
    return true;
  }
  Eigen::Vector3d b, m;
};

// Closed-form least squares (Kabsch): R, t minimising sum |R b + t - m|^2.
void Kabsch(const std::vector<Eigen::Vector3d>& b, const std::vector<Eigen::Vector3d>& m, Eigen::Matrix3d* R,
            Eigen::Vector3d* t) {
  Eigen::Vector3d cb = Eigen::Vector3d::Zero(), cm = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < b.size(); ++i) {
    cb += b[i];
    cm += m[i];
  }
  cb /= static_cast<double>(b.size());
  cm /= static_cast<double>(m.size());
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < b.size(); ++i) H += (b[i] - cb) * (m[i] - cm).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
  *R = svd.matrixV() * D * svd.matrixU().transpose();
  *t = cm - *R * cb;
}

}  // namespace

MarkerPose SolveMarkerPose(const logs::MocapFrame& frame, const logs::MarkerLayout& layout,
                           const MarkerPoseOptions& options) {
  MarkerPose out;
  out.t_s = frame.t_s;
  std::vector<Eigen::Vector3d> b, m;
  for (const auto& obs : frame.markers) {
    const int k = layout.IndexOf(obs.id);
    if (k < 0) continue;  // the reader checked ids when given the layout
    b.push_back(layout.body_positions[k]);
    m.push_back(obs.position);
  }
  out.markers = static_cast<int>(b.size());
  if (out.markers < layout.min_markers) return out;
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  Kabsch(b, m, &R, &t);
  double pose[6];
  Eigen::Quaterniond q0(R);
  ceres::QuaternionToAngleAxis(Eigen::Vector4d(q0.w(), q0.x(), q0.y(), q0.z()).data(), pose);
  for (int k = 0; k < 3; ++k) pose[3 + k] = t[k];
  if (options.max_iterations > 0) {
    ceres::Problem::Options po;
    po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::HuberLoss loss(options.huber_m);
    ceres::Problem problem(po);
    for (size_t i = 0; i < b.size(); ++i)
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<MarkerResidual, 3, 6>(new MarkerResidual(b[i], m[i])),
                               &loss, pose);
    SolveSmallProblem(&problem, options.max_iterations);
  }
  double qv[4];
  ceres::AngleAxisToQuaternion(pose, qv);
  out.orientation = Eigen::Quaterniond(qv[0], qv[1], qv[2], qv[3]).normalized();
  out.position = Eigen::Vector3d(pose[3], pose[4], pose[5]);
  out.rpy = RollPitchYaw(out.orientation);
  const Eigen::Matrix3d Rs = out.orientation.toRotationMatrix();
  double sq = 0;
  int inliers = 0;
  for (size_t i = 0; i < b.size(); ++i) {
    const double e = (Rs * b[i] + out.position - m[i]).norm();
    if (e > options.outlier_m) {
      ++out.outliers;
    } else {
      sq += e * e;
      ++inliers;
    }
  }
  out.rms_m = inliers ? std::sqrt(sq / inliers) : 0;
  out.valid = out.markers - out.outliers >= layout.min_markers;
  return out;
}

std::vector<MarkerPose> SolveMarkerPoses(const logs::MocapLog& log, const logs::MarkerLayout* layout,
                                         const MarkerPoseOptions& options, MarkerPoseSummary* summary) {
  std::vector<MarkerPose> poses;
  poses.reserve(log.frames.size());
  MarkerPoseSummary s;
  for (const auto& f : log.frames) {
    MarkerPose p;
    if (log.kind == logs::MocapKind::kRigidBody) {
      p.t_s = f.t_s;
      p.valid = true;
      p.position = f.position;
      p.orientation = f.orientation;
      p.rpy = RollPitchYaw(f.orientation);
    } else {
      HRLQ_CHECK(layout != nullptr, "marker frames need a marker layout");
      p = SolveMarkerPose(f, *layout, options);
    }
    ++s.frames;
    if (p.valid) {
      ++s.solved;
      s.mean_rms_m += p.rms_m;
      s.outlier_markers += p.outliers;
    } else {
      ++s.too_few_markers;
    }
    poses.push_back(p);
  }
  if (s.solved) s.mean_rms_m /= s.solved;
  if (summary) *summary = s;
  return poses;
}

}  // namespace hrlq::replay
