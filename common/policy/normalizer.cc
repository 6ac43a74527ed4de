#include "common/policy/normalizer.h"

#include <cmath>
#include <limits>

namespace truav::policy {

ObsNormalizer::ObsNormalizer(int dim, bool enabled, double clip)
    : enabled_(enabled),
      clip_(clip),
      mean_(Eigen::VectorXd::Zero(dim)),
      var_(Eigen::VectorXd::Ones(dim)) {
  Refresh();
}

void ObsNormalizer::Set(double count, const Eigen::VectorXd& mean, const Eigen::VectorXd& var) {
  count_ = count;
  mean_ = mean;
  var_ = var;
  Refresh();
}

void ObsNormalizer::Refresh() {
  if (enabled_) {
    shift_ = mean_.cast<float>();
    scale_ = (var_.array() + kVarEpsilon).rsqrt().matrix().cast<float>();
  } else {
    shift_ = Eigen::VectorXf::Zero(dim());
    scale_ = Eigen::VectorXf::Ones(dim());
  }
}

void ObsNormalizer::Update(const double* obs, int n) {
  if (!enabled_ || n <= 0) return;
  // Row-major n x dim is column-major dim x n: one column per observation.
  Eigen::Map<const Eigen::MatrixXd> x(obs, dim(), n);
  batch_mean_ = x.rowwise().mean();
  batch_var_ = (x.colwise() - batch_mean_).array().square().rowwise().mean();
  // Parallel combination of (count_, mean_, var_) with (n, batch_mean_, batch_var_).
  const double total = count_ + n;
  const Eigen::VectorXd delta = batch_mean_ - mean_;
  mean_ += delta * (n / total);
  var_ =
      (var_ * count_ + batch_var_ * n + delta.cwiseProduct(delta) * (count_ * n / total)) / total;
  count_ = total;
  Refresh();
}

void ObsNormalizer::Apply(const double* obs, int n, Mat<float>* out) const {
  Eigen::Map<const Eigen::MatrixXd> x(obs, dim(), n);
  const float c = enabled_ ? static_cast<float>(clip_) : std::numeric_limits<float>::infinity();
  out->array() =
      ((x.cast<float>().colwise() - shift_).array().colwise() * scale_.array()).max(-c).min(c);
}

}  // namespace truav::policy
