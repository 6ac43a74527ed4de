// Multilayer perceptrons over whole minibatches: fully connected ReLU hidden layers and a linear
// output, forward and backward passes as Eigen matrix products. Samples are COLUMNS (features x
// batch, column-major), so every layer is one product W (out x in) * X (in x batch).
//
// Parameters live in one flat array owned by the caller (so that Adam, gradient clipping and
// checkpoints see a single vector); MlpShape says where each layer's weights and biases are.
// Templated on the scalar: float for training and acting, double for the gradient checks.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace truav::policy {

template <class S>
using Mat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
template <class S>
using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;

// Layer sizes from input to output, e.g. {12, 128, 128, 4}. Weights of layer l (sizes[l+1] x
// sizes[l], column-major) then its biases, layer after layer.
class MlpShape {
 public:
  MlpShape() = default;
  // sizes.size() >= 2, every size >= 1 (asserted).
  explicit MlpShape(std::vector<int> sizes);
  static MlpShape Make(int in, int hidden_width, int hidden_layers, int out);

  int layers() const { return static_cast<int>(sizes_.size()) - 1; }  // weight layers
  bool empty() const { return sizes_.empty(); }  // default-constructed: no network yet
  int in() const { return sizes_.front(); }
  int out() const { return sizes_.back(); }
  const std::vector<int>& sizes() const { return sizes_; }
  int num_params() const { return num_params_; }
  int weight_offset(int l) const { return offsets_[l]; }
  int bias_offset(int l) const { return offsets_[l] + sizes_[l + 1] * sizes_[l]; }

  template <class S>
  Eigen::Map<const Mat<S>> W(const S* p, int l) const {
    return Eigen::Map<const Mat<S>>(p + weight_offset(l), sizes_[l + 1], sizes_[l]);
  }
  template <class S>
  Eigen::Map<const Vec<S>> b(const S* p, int l) const {
    return Eigen::Map<const Vec<S>>(p + bias_offset(l), sizes_[l + 1]);
  }
  bool operator==(const MlpShape& o) const { return sizes_ == o.sizes_; }

 private:
  std::vector<int> sizes_;
  std::vector<int> offsets_;
  int num_params_ = 0;
};

// Activations and gradients of one batch size. Resize() allocates only when the batch size
// changes, so a training loop with a fixed minibatch size allocates once.
template <class S>
struct MlpWorkspace {
  std::vector<Mat<S>> act;   // act[l]: output of layer l (after ReLU for hidden layers)
  std::vector<Mat<S>> grad;  // grad[l]: dLoss / d(pre-activation of layer l)
  void Resize(const MlpShape& shape, int batch);
  int batch() const { return act.empty() ? 0 : static_cast<int>(act[0].cols()); }
  const Mat<S>& output() const { return act.back(); }
  // The caller writes dLoss / d(output) here before MlpBackward.
  Mat<S>& output_grad() { return grad.back(); }
};

// act[l] = relu(W_l act[l-1] + b_l), output layer linear. x: shape.in() x ws->batch().
template <class S>
void MlpForward(const MlpShape& shape, const S* params, const Mat<S>& x, MlpWorkspace<S>* ws);

// Back-propagates ws->output_grad() (set by the caller, after MlpForward on the same x) and
// WRITES (not accumulates) dLoss / d(params) into grad[0, shape.num_params()).
template <class S>
void MlpBackward(const MlpShape& shape, const S* params, const Mat<S>& x, MlpWorkspace<S>* ws,
                 S* grad);

}  // namespace truav::policy
