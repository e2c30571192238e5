#pragma once
// Linear policies (ARS, Mania et al. 2018): y = W z (+ b), with z the policy's
// input after observation normalisation, W of shape (outputs x inputs).
//
// Parameters. A search method sees all parameters of a policy (both levels of
// a hierarchy) as one flat Eigen::VectorXd. A LinearPolicy contributes its
// weights in row-major order (index r * inputs + c holds W(r, c)) followed by
// its bias, if it has one (outputs entries). ParameterLayout names the blocks
// of the flat vector (e.g. "high_level.weights" at offset 0, size 20), so that
// a trainer can freeze a block (FreeMask) or read one out.
//
// Normalisation (ARS V2): z = (o - mean) / std elementwise, for the inputs
// that come from the environment. Commands passed between levels (latent,
// steering) are already in [-1, 1] and enter z unnormalised.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace hrlq {

using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// z = (o - mean) / std. All three must have the size of `out`; std > 0.
void NormaliseObservation(const Eigen::Ref<const Eigen::VectorXd>& o, const Eigen::Ref<const Eigen::VectorXd>& mean,
                          const Eigen::Ref<const Eigen::VectorXd>& std, Eigen::Ref<Eigen::VectorXd> out);

class LinearPolicy {
 public:
  LinearPolicy() = default;
  // Zero weights (and bias): the policy outputs 0 whatever it sees.
  LinearPolicy(int inputs, int outputs, bool has_bias);

  int inputs() const { return static_cast<int>(weights_.cols()); }
  int outputs() const { return static_cast<int>(weights_.rows()); }
  bool has_bias() const { return has_bias_; }
  // outputs * inputs (+ outputs with a bias).
  int NumParameters() const { return outputs() * inputs() + (has_bias_ ? outputs() : 0); }

  const RowMatrixXd& weights() const { return weights_; }
  const Eigen::VectorXd& bias() const { return bias_; }  // size outputs, zero if !has_bias
  // Abort (programmer error) on a shape mismatch, naming both shapes.
  void SetWeights(const RowMatrixXd& w);
  void SetBias(const Eigen::VectorXd& b);  // requires has_bias()

  // Flat parameters (NumParameters()): weights row-major, then the bias.
  void GetParameters(Eigen::Ref<Eigen::VectorXd> out) const;
  void SetParameters(const Eigen::Ref<const Eigen::VectorXd>& params);

  // y = W z + b; z of size inputs(), y of size outputs(). No allocation.
  void Apply(const Eigen::Ref<const Eigen::VectorXd>& z, Eigen::Ref<Eigen::VectorXd> y) const;

 private:
  RowMatrixXd weights_;
  Eigen::VectorXd bias_;
  bool has_bias_ = false;
};

// A named block of a flat parameter vector.
struct ParameterBlock {
  std::string name;  // e.g. "low_level.weights"
  int offset = 0;
  int size = 0;
};

class ParameterLayout {
 public:
  // Appends a block after the last one.
  void Append(const std::string& name, int size);

  const std::vector<ParameterBlock>& blocks() const { return blocks_; }
  int size() const { return size_; }
  // nullptr if absent.
  const ParameterBlock* Find(const std::string& name) const;
  // 1 for every parameter in a block whose name starts with one of `prefixes`
  // ("low_level" matches "low_level.weights" and "low_level.bias"), else 0.
  Eigen::VectorXd MaskOf(const std::vector<std::string>& prefixes) const;
  // 1 everywhere except in the blocks matched by `frozen_prefixes` (what
  // Problem::FreeMask returns for a transferred, frozen low level).
  Eigen::VectorXd FreeMask(const std::vector<std::string>& frozen_prefixes) const;

 private:
  std::vector<ParameterBlock> blocks_;
  int size_ = 0;
};

}  // namespace hrlq
