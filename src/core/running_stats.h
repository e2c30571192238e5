#pragma once
// Running mean and variance of vectors (Welford), mergeable (Chan et al.), as
// ARS V2 needs for observation normalisation. Merging partial statistics in a
// fixed order gives bit-identical results whatever the thread or rank count.
#include <Eigen/Core>
#include <cstdint>

namespace hrlq {

class RunningStats {
 public:
  RunningStats() = default;
  explicit RunningStats(int dim) : mean_(Eigen::VectorXd::Zero(dim)), m2_(Eigen::VectorXd::Zero(dim)) {}

  int dim() const { return static_cast<int>(mean_.size()); }
  int64_t count() const { return count_; }
  const Eigen::VectorXd& mean() const { return mean_; }
  // Sum of squared deviations from the mean (dim).
  const Eigen::VectorXd& m2() const { return m2_; }

  void Push(const Eigen::Ref<const Eigen::VectorXd>& x) {
    ++count_;
    const Eigen::VectorXd delta = x - mean_;
    mean_ += delta / static_cast<double>(count_);
    m2_.array() += delta.array() * (x - mean_).array();
  }

  // Adds the samples summarised by `other` (Chan's parallel formula).
  void Merge(const RunningStats& other) {
    if (other.count_ == 0) return;
    if (count_ == 0) {
      *this = other;
      return;
    }
    const double n1 = static_cast<double>(count_), n2 = static_cast<double>(other.count_);
    const double n = n1 + n2;
    const Eigen::VectorXd delta = other.mean_ - mean_;
    mean_ += delta * (n2 / n);
    m2_.array() += other.m2_.array() + delta.array().square() * (n1 * n2 / n);
    count_ += other.count_;
  }

  // Population variance (dim); zero where fewer than 2 samples.
  Eigen::VectorXd Variance() const {
    if (count_ < 2) return Eigen::VectorXd::Zero(dim());
    return m2_ / static_cast<double>(count_);
  }

  // Restores a state read from a file.
  void Set(int64_t count, Eigen::VectorXd mean, Eigen::VectorXd m2) {
    count_ = count;
    mean_ = std::move(mean);
    m2_ = std::move(m2);
  }

 private:
  int64_t count_ = 0;
  Eigen::VectorXd mean_;
  Eigen::VectorXd m2_;
};

}  // namespace hrlq
