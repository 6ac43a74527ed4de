#include "learner/init.h"

#include <Eigen/QR>
#include <algorithm>

namespace truav::learner {

void OrthogonalInit(const policy::MlpShape& shape, double hidden_gain, double output_gain,
                    random::Rng& rng, float* params) {
  for (int l = 0; l < shape.layers(); ++l) {
    const int rows = shape.sizes()[l + 1], cols = shape.sizes()[l];
    const int big = std::max(rows, cols), small = std::min(rows, cols);
    // Q of the QR of a Gaussian big x small matrix, signs fixed by diag(R) so that Q is Haar.
    Eigen::MatrixXd g(big, small);
    rng.FillNormal(g.data(), static_cast<int>(g.size()));
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(g);
    Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(big, small);
    const Eigen::MatrixXd& r = qr.matrixQR();
    for (int j = 0; j < small; ++j) {
      if (r(j, j) < 0) q.col(j) *= -1.0;
    }
    const double gain = l + 1 == shape.layers() ? output_gain : hidden_gain;
    Eigen::MatrixXd w = rows >= cols ? Eigen::MatrixXd(q) : Eigen::MatrixXd(q.transpose());
    Eigen::Map<policy::Mat<float>>(params + shape.weight_offset(l), rows, cols) =
        (gain * w).cast<float>();
    Eigen::Map<policy::Vec<float>>(params + shape.bias_offset(l), rows).setZero();
  }
}

}  // namespace truav::learner
