#include "control/linear_policy.h"

#include <fmt/format.h>

#include "core/error.h"

namespace hrlq {

void NormaliseObservation(const Eigen::Ref<const Eigen::VectorXd>& o, const Eigen::Ref<const Eigen::VectorXd>& mean,
                          const Eigen::Ref<const Eigen::VectorXd>& std, Eigen::Ref<Eigen::VectorXd> out) {
  HRLQ_CHECK(o.size() == out.size() && mean.size() == out.size() && std.size() == out.size(),
             fmt::format("normalisation sizes: observation {}, mean {}, std {}, output {}", o.size(), mean.size(),
                         std.size(), out.size()));
  out.array() = (o.array() - mean.array()) / std.array();
}

LinearPolicy::LinearPolicy(int inputs, int outputs, bool has_bias)
    : weights_(RowMatrixXd::Zero(outputs, inputs)), bias_(Eigen::VectorXd::Zero(outputs)), has_bias_(has_bias) {
  HRLQ_CHECK(inputs >= 0 && outputs >= 0, fmt::format("shape {} x {}", outputs, inputs));
}

void LinearPolicy::SetWeights(const RowMatrixXd& w) {
  HRLQ_CHECK(
      w.rows() == weights_.rows() && w.cols() == weights_.cols(),
      fmt::format("weights: expected {} x {}, got {} x {}", weights_.rows(), weights_.cols(), w.rows(), w.cols()));
  weights_ = w;
}

void LinearPolicy::SetBias(const Eigen::VectorXd& b) {
  HRLQ_CHECK(has_bias_, "SetBias on a policy without bias");
  HRLQ_CHECK(b.size() == bias_.size(), fmt::format("bias: expected {} values, got {}", bias_.size(), b.size()));
  bias_ = b;
}

void LinearPolicy::GetParameters(Eigen::Ref<Eigen::VectorXd> out) const {
  HRLQ_CHECK(out.size() == NumParameters(),
             fmt::format("parameters: expected {} values, got {}", NumParameters(), out.size()));
  const Eigen::Index n = weights_.size();
  out.head(n) = Eigen::Map<const Eigen::VectorXd>(weights_.data(), n);
  if (has_bias_) out.tail(outputs()) = bias_;
}

void LinearPolicy::SetParameters(const Eigen::Ref<const Eigen::VectorXd>& p) {
  HRLQ_CHECK(p.size() == NumParameters(),
             fmt::format("parameters: expected {} values, got {}", NumParameters(), p.size()));
  const Eigen::Index n = weights_.size();
  // Row-major storage: the flat order is the storage order.
  Eigen::Map<Eigen::VectorXd>(weights_.data(), n) = p.head(n);
  if (has_bias_) bias_ = p.tail(outputs());
}

void LinearPolicy::Apply(const Eigen::Ref<const Eigen::VectorXd>& z, Eigen::Ref<Eigen::VectorXd> y) const {
  HRLQ_CHECK(z.size() == inputs() && y.size() == outputs(),
             fmt::format("policy {} x {}: input {} values, output {} values", outputs(), inputs(), z.size(), y.size()));
  y.noalias() = weights_ * z;
  if (has_bias_) y += bias_;
}

void ParameterLayout::Append(const std::string& name, int size) {
  HRLQ_CHECK(size >= 0 && Find(name) == nullptr, "parameter block " + name);
  blocks_.push_back({name, size_, size});
  size_ += size;
}

const ParameterBlock* ParameterLayout::Find(const std::string& name) const {
  for (const auto& b : blocks_)
    if (b.name == name) return &b;
  return nullptr;
}

namespace {
bool Matches(const std::string& name, const std::string& prefix) {
  return name == prefix ||
         (name.size() > prefix.size() && name.compare(0, prefix.size(), prefix) == 0 && name[prefix.size()] == '.');
}
}  // namespace

Eigen::VectorXd ParameterLayout::MaskOf(const std::vector<std::string>& prefixes) const {
  Eigen::VectorXd m = Eigen::VectorXd::Zero(size_);
  for (const auto& b : blocks_)
    for (const auto& p : prefixes)
      if (Matches(b.name, p)) m.segment(b.offset, b.size).setOnes();
  return m;
}

Eigen::VectorXd ParameterLayout::FreeMask(const std::vector<std::string>& frozen_prefixes) const {
  return Eigen::VectorXd::Ones(size_) - MaskOf(frozen_prefixes);
}

}  // namespace hrlq
