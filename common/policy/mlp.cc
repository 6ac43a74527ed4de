#include "common/policy/mlp.h"

#include <cassert>

namespace truav::policy {

MlpShape::MlpShape(std::vector<int> sizes) : sizes_(std::move(sizes)) {
  assert(sizes_.size() >= 2);
  for (int l = 0; l < layers(); ++l) {
    assert(sizes_[l] >= 1 && sizes_[l + 1] >= 1);
    offsets_.push_back(num_params_);
    num_params_ += sizes_[l + 1] * sizes_[l] + sizes_[l + 1];
  }
}

MlpShape MlpShape::Make(int in, int hidden_width, int hidden_layers, int out) {
  std::vector<int> sizes{in};
  for (int l = 0; l < hidden_layers; ++l) sizes.push_back(hidden_width);
  sizes.push_back(out);
  return MlpShape(std::move(sizes));
}

template <class S>
void MlpWorkspace<S>::Resize(const MlpShape& shape, int batch) {
  act.resize(shape.layers());
  grad.resize(shape.layers());
  for (int l = 0; l < shape.layers(); ++l) {
    act[l].resize(shape.sizes()[l + 1], batch);  // no-op when the size is unchanged
    grad[l].resize(shape.sizes()[l + 1], batch);
  }
}

template <class S>
void MlpForward(const MlpShape& shape, const S* params, const Mat<S>& x, MlpWorkspace<S>* ws) {
  const int L = shape.layers();
  assert(x.rows() == shape.in() && x.cols() == ws->batch());
  for (int l = 0; l < L; ++l) {
    const Mat<S>& in = l == 0 ? x : ws->act[l - 1];
    Mat<S>& a = ws->act[l];
    a.noalias() = shape.W(params, l) * in;
    if (l + 1 < L) {
      a = (a.colwise() + shape.b(params, l)).cwiseMax(S(0));
    } else {
      a.colwise() += shape.b(params, l);
    }
  }
}

template <class S>
void MlpBackward(const MlpShape& shape, const S* params, const Mat<S>& x, MlpWorkspace<S>* ws,
                 S* grad) {
  for (int l = shape.layers() - 1; l >= 0; --l) {
    const Mat<S>& in = l == 0 ? x : ws->act[l - 1];
    const Mat<S>& d = ws->grad[l];
    Eigen::Map<Mat<S>> dW(grad + shape.weight_offset(l), shape.sizes()[l + 1], shape.sizes()[l]);
    Eigen::Map<Vec<S>> db(grad + shape.bias_offset(l), shape.sizes()[l + 1]);
    dW.noalias() = d * in.transpose();
    db.noalias() = d.rowwise().sum();
    if (l > 0) {
      Mat<S>& d_in = ws->grad[l - 1];
      d_in.noalias() = shape.W(params, l).transpose() * d;
      // ReLU: the pre-activation was > 0 exactly where the activation is.
      d_in = (ws->act[l - 1].array() > S(0)).select(d_in, S(0));
    }
  }
}

template struct MlpWorkspace<float>;
template struct MlpWorkspace<double>;
template void MlpForward<float>(const MlpShape&, const float*, const Mat<float>&,
                                MlpWorkspace<float>*);
template void MlpForward<double>(const MlpShape&, const double*, const Mat<double>&,
                                 MlpWorkspace<double>*);
template void MlpBackward<float>(const MlpShape&, const float*, const Mat<float>&,
                                 MlpWorkspace<float>*, float*);
template void MlpBackward<double>(const MlpShape&, const double*, const Mat<double>&,
                                  MlpWorkspace<double>*, double*);

}  // namespace truav::policy
