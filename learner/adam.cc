#include "learner/adam.h"

#include <cmath>

namespace truav::learner {

Adam::Adam(int num_params, double beta1, double beta2, double epsilon)
    : beta1_(beta1),
      beta2_(beta2),
      eps_(epsilon),
      m_(Eigen::VectorXf::Zero(num_params)),
      v_(Eigen::VectorXf::Zero(num_params)) {}

void Adam::Set(int64_t steps, const Eigen::VectorXf& m, const Eigen::VectorXf& v) {
  t_ = steps;
  m_ = m;
  v_ = v;
}

void Adam::Step(float* params, const float* grad, double lr) {
  ++t_;
  Eigen::Map<Eigen::VectorXf> p(params, m_.size());
  Eigen::Map<const Eigen::VectorXf> g(grad, m_.size());
  const float b1 = static_cast<float>(beta1_), b2 = static_cast<float>(beta2_);
  m_ = b1 * m_ + (1.0f - b1) * g;
  v_ = b2 * v_ + (1.0f - b2) * g.cwiseProduct(g);
  // Bias corrections folded into the step size and epsilon:
  // lr m_hat / (sqrt(v_hat) + eps) = (lr / c1) m / (sqrt(v) / sqrt(c2) + eps).
  const double c1 = 1.0 - std::pow(beta1_, static_cast<double>(t_));
  const double c2 = 1.0 - std::pow(beta2_, static_cast<double>(t_));
  const float step = static_cast<float>(lr / c1);
  const float inv_sqrt_c2 = static_cast<float>(1.0 / std::sqrt(c2));
  const float eps = static_cast<float>(eps_);
  p.array() -= step * m_.array() / (v_.array().sqrt() * inv_sqrt_c2 + eps);
}

double ClipGradNorm(float* grad, int n, double max_norm) {
  Eigen::Map<Eigen::VectorXf> g(grad, n);
  const double norm = std::sqrt(g.cast<double>().squaredNorm());
  if (norm > max_norm) g *= static_cast<float>(max_norm / norm);
  return norm;
}

}  // namespace truav::learner
