// Adam (Kingma & Ba 2015) over one flat parameter vector, and global gradient-norm clipping.
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace truav::learner {

class Adam {
 public:
  Adam() = default;
  Adam(int num_params, double beta1, double beta2, double epsilon);

  // One step with learning rate lr on params[0, n) given grad[0, n):
  //   m = b1 m + (1 - b1) g,  v = b2 v + (1 - b2) g^2,  t = t + 1
  //   p -= lr * (m / (1 - b1^t)) / (sqrt(v / (1 - b2^t)) + eps)
  void Step(float* params, const float* grad, double lr);

  int64_t steps() const { return t_; }
  const Eigen::VectorXf& m() const { return m_; }
  const Eigen::VectorXf& v() const { return v_; }
  // Restores saved moments (sizes must equal the parameter count; checked by the caller).
  void Set(int64_t steps, const Eigen::VectorXf& m, const Eigen::VectorXf& v);

 private:
  double beta1_ = 0.9, beta2_ = 0.999, eps_ = 1e-8;
  int64_t t_ = 0;
  Eigen::VectorXf m_, v_;
};

// Scales grad[0, n) so that its L2 norm is at most max_norm (unchanged when the norm is at or
// below it). Returns the norm before clipping.
double ClipGradNorm(float* grad, int n, double max_norm);

}  // namespace truav::learner
