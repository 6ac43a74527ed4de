// Running mean and variance of observations (Chan, Golub & LeVeque's parallel update), and the
// normalisation x_n = clip((x - mean) / sqrt(var + 1e-8), -clip, clip) applied at the policy and
// value inputs. Statistics are kept in double; Update() is called by the learner only, so an
// actor's (or an evaluation's) copy is frozen.
#pragma once

#include <Eigen/Core>

#include "common/policy/mlp.h"

namespace truav::policy {

class ObsNormalizer {
 public:
  ObsNormalizer() = default;
  // Disabled: the identity (no centring, scaling or clipping).
  ObsNormalizer(int dim, bool enabled, double clip);

  // Adds n observations, row-major n x dim. No-op when disabled.
  void Update(const double* obs, int n);
  // out (dim x n, column-major floats) = normalised obs (row-major n x dim). out must be sized.
  void Apply(const double* obs, int n, Mat<float>* out) const;

  int dim() const { return static_cast<int>(mean_.size()); }
  bool enabled() const { return enabled_; }
  double count() const { return count_; }
  double clip() const { return clip_; }
  const Eigen::VectorXd& mean() const { return mean_; }
  const Eigen::VectorXd& var() const { return var_; }
  // What Apply computes with, in float: (obs - shift) * scale, clipped to +-clip when enabled
  // (the identity when disabled).
  const Eigen::VectorXf& shift() const { return shift_; }
  const Eigen::VectorXf& scale() const { return scale_; }
  // Restores saved statistics (sizes must equal dim(); checked by the caller).
  void Set(double count, const Eigen::VectorXd& mean, const Eigen::VectorXd& var);

  static constexpr double kVarEpsilon = 1e-8;

 private:
  void Refresh();
  bool enabled_ = false;
  double clip_ = 0;
  double count_ = 0;
  Eigen::VectorXd mean_, var_;
  Eigen::VectorXf shift_, scale_;           // float copies used by Apply: mean, 1 / sqrt(var + eps)
  Eigen::VectorXd batch_mean_, batch_var_;  // scratch of Update
};

}  // namespace truav::policy
