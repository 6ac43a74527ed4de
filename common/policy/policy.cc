#include "common/policy/policy.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>

#include "common/policy/gaussian.h"

namespace truav::policy {

Policy::Policy(MlpShape shape, std::vector<float> params, std::vector<float> log_std,
               ObsNormalizer normalizer, uint64_t version)
    : shape_(std::move(shape)),
      params_(std::move(params)),
      log_std_(std::move(log_std)),
      normalizer_(std::move(normalizer)),
      version_(version) {
  assert(shape_.in() == kObsDim && shape_.out() == kActDim);
  assert(static_cast<int>(params_.size()) == shape_.num_params());
  assert(static_cast<int>(log_std_.size()) == kActDim && normalizer_.dim() == kObsDim);
}

void Policy::CopyFrom(const Policy& other) {
  assert(other.shape_ == shape_ || shape_.empty());
  shape_ = other.shape_;
  params_ = other.params_;
  log_std_ = other.log_std_;
  normalizer_ = other.normalizer_;
  version_ = other.version_;
}

void Policy::Forward(const double* obs, int n) {
  x_.resize(kObsDim, n);
  ws_.Resize(shape_, n);
  normalizer_.Apply(obs, n, &x_);
  MlpForward(shape_, params_.data(), x_, &ws_);
}

void Policy::Act(const double* obs, int n, random::Rng& rng, double* actions, double* log_prob) {
  Forward(obs, n);
  eps_.resize(kActDim, n);
  rng.FillNormal(eps_.data(), kActDim * n);
  Eigen::Map<const Eigen::Array<float, kActDim, 1>> log_std(log_std_.data());
  const Eigen::Array<float, kActDim, 1> sigma = log_std.exp();
  // Row-major n x kActDim is column-major kActDim x n.
  Eigen::Map<Eigen::Matrix<double, kActDim, Eigen::Dynamic>> a(actions, kActDim, n);
  a = (ws_.output().array() + eps_.array().colwise() * sigma).cast<double>();
  // log pi(a|s) with (a - mu) / sigma = eps.
  const double constant = -log_std.cast<double>().sum() - kActDim * kHalfLog2Pi;
  Eigen::Map<Eigen::VectorXd> lp(log_prob, n);
  lp = (-0.5f * eps_.array().square().colwise().sum()).cast<double>().transpose() + constant;
}

void Policy::LogProb(const double* obs, int n, const double* actions, double* log_prob) {
  Forward(obs, n);
  Eigen::Map<const Eigen::Array<float, kActDim, 1>> log_std(log_std_.data());
  const Eigen::Array<double, kActDim, 1> inv_sigma = (-log_std.cast<double>()).exp();
  Eigen::Map<const Eigen::Matrix<double, kActDim, Eigen::Dynamic>> a(actions, kActDim, n);
  const Eigen::ArrayXXd z = (a - ws_.output().cast<double>()).array().colwise() * inv_sigma;
  const double constant = -log_std.cast<double>().sum() - kActDim * kHalfLog2Pi;
  Eigen::Map<Eigen::VectorXd> lp(log_prob, n);
  lp = (-0.5 * z.square().colwise().sum()).transpose() + constant;
}

void Policy::Mean(const double* obs, int n, double* actions) {
  Forward(obs, n);
  Eigen::Map<Eigen::Matrix<double, kActDim, Eigen::Dynamic>> a(actions, kActDim, n);
  a = ws_.output().cast<double>().cwiseMax(-1.0).cwiseMin(1.0);
}

// Loader limits that keep a loaded policy's actions finite (Policy::FromProto).
constexpr double kMaxParamMagnitude = 1e6;
constexpr double kMaxObservation = 1e6;
constexpr double kMaxOutputBound = 1e30;

learn::Normalizer NormalizerToProto(const ObsNormalizer& n) {
  learn::Normalizer p;
  p.set_enabled(n.enabled());
  p.set_count(n.count());
  p.set_clip(n.clip());
  for (int i = 0; i < n.dim(); ++i) {
    p.add_mean(n.mean()[i]);
    p.add_var(n.var()[i]);
  }
  return p;
}

StatusOr<ObsNormalizer> NormalizerFromProto(const learn::Normalizer& p, int dim,
                                            const std::string& where) {
  if (p.mean_size() != dim || p.var_size() != dim) {
    return Status::InvalidArgument(
        "{}.normalizer: {} means and {} variances, expected {} (observation size)", where,
        p.mean_size(), p.var_size(), dim);
  }
  if (!std::isfinite(p.count()) || p.count() < 0 || !std::isfinite(p.clip()) ||
      (p.enabled() && p.clip() <= 0)) {
    return Status::InvalidArgument("{}.normalizer: count must be finite and >= 0, clip > 0", where);
  }
  Eigen::VectorXd mean(dim), var(dim);
  for (int i = 0; i < dim; ++i) {
    mean[i] = p.mean(i);
    var[i] = p.var(i);
    if (!std::isfinite(mean[i]) || !std::isfinite(var[i]) || var[i] < 0) {
      return Status::InvalidArgument(
          "{}.normalizer: component {}: mean must be finite and variance finite and >= 0", where,
          i);
    }
  }
  if (p.enabled() && p.clip() > kMaxObservation) {
    return Status::InvalidArgument("{}.normalizer: clip {} beyond 1e6", where, p.clip());
  }
  ObsNormalizer n(dim, p.enabled(), p.clip());
  n.Set(p.count(), mean, var);
  // What Apply computes with is float: statistics finite in double can still overflow it.
  for (int i = 0; i < dim; ++i) {
    if (!std::isfinite(n.shift()[i]) || !std::isfinite(n.scale()[i]) || !(n.scale()[i] > 0)) {
      return Status::InvalidArgument(
          "{}.normalizer: component {}: mean or variance beyond float range", where, i);
    }
  }
  return n;
}

learn::Mlp MlpToProto(const MlpShape& shape, const float* params) {
  learn::Mlp p;
  for (int s : shape.sizes()) p.add_sizes(s);
  p.mutable_params()->Add(params, params + shape.num_params());
  return p;
}

StatusOr<std::vector<float>> MlpFromProto(const learn::Mlp& p, int in, int out,
                                          const std::string& where, MlpShape* shape) {
  if (p.sizes_size() < 2 || p.sizes(0) != in || p.sizes(p.sizes_size() - 1) != out) {
    std::string got;
    for (int s : p.sizes()) {
      if (!got.empty()) got += ',';
      got += std::to_string(s);
    }
    return Status::InvalidArgument("{}: network sizes [{}] do not go from {} inputs to {} outputs",
                                   where, got, in, out);
  }
  // The config's limits (learn.*_net: at most 16 hidden layers of at most 4096 units), which
  // also keep the parameter count far from int overflow.
  if (p.sizes_size() > 18) return Status::InvalidArgument("{}: more than 16 hidden layers", where);
  for (int s : p.sizes()) {
    if (s < 1 || s > 4096)
      return Status::InvalidArgument("{}: layer size out of range [1, 4096]", where);
  }
  *shape = MlpShape(std::vector<int>(p.sizes().begin(), p.sizes().end()));
  if (p.params_size() != shape->num_params()) {
    return Status::InvalidArgument("{}: {} parameters, the layer sizes need {}", where,
                                   p.params_size(), shape->num_params());
  }
  std::vector<float> params(p.params().begin(), p.params().end());
  for (float v : params) {
    if (!std::isfinite(v)) return Status::InvalidArgument("{}: non-finite parameter", where);
    // A trained network's weights are below 100; far larger ones only overflow.
    if (std::abs(v) > kMaxParamMagnitude)
      return Status::InvalidArgument("{}: parameter {} beyond +-1e6", where, v);
  }
  return params;
}

// An upper bound of |output| over every input with |x_i| <= input_bound (interval arithmetic:
// a layer maps |x| <= m to |W x + b| <= |W| m + |b|; ReLU does not increase it), in double.
static double OutputBound(const MlpShape& shape, const float* params, double input_bound) {
  std::vector<double> m(static_cast<size_t>(shape.in()), input_bound), next;
  for (int l = 0; l < shape.layers(); ++l) {
    const int in = shape.sizes()[l], out = shape.sizes()[l + 1];
    next.assign(static_cast<size_t>(out), 0.0);
    for (int j = 0; j < out; ++j) {
      double sum = std::abs(params[shape.bias_offset(l) + j]);
      for (int i = 0; i < in; ++i)
        sum += std::abs(params[shape.weight_offset(l) + i * out + j]) * m[i];
      next[j] = sum;
    }
    m.swap(next);
  }
  return *std::max_element(m.begin(), m.end());
}

learn::PolicyState Policy::ToProto() const {
  learn::PolicyState p;
  p.set_obs_dim(kObsDim);
  p.set_act_dim(kActDim);
  *p.mutable_net() = MlpToProto(shape_, params_.data());
  p.mutable_log_std()->Add(log_std_.begin(), log_std_.end());
  *p.mutable_normalizer() = NormalizerToProto(normalizer_);
  p.set_version(version_);
  return p;
}

StatusOr<Policy> Policy::FromProto(const learn::PolicyState& p) {
  if (p.obs_dim() != kObsDim || p.act_dim() != kActDim) {
    return Status::InvalidArgument(
        "policy: made for {} observations and {} actions, this build uses {} and {}", p.obs_dim(),
        p.act_dim(), kObsDim, kActDim);
  }
  MlpShape shape;
  ASSIGN_OR_RETURN(std::vector<float> params,
                   MlpFromProto(p.net(), kObsDim, kActDim, "policy.net", &shape));
  if (p.log_std_size() != kActDim) {
    return Status::InvalidArgument("policy.log_std: {} values, expected {}", p.log_std_size(),
                                   kActDim);
  }
  std::vector<float> log_std(p.log_std().begin(), p.log_std().end());
  for (size_t j = 0; j < log_std.size(); ++j) {
    if (!std::isfinite(log_std[j])) {
      return Status::InvalidArgument("policy.log_std[{}]: non-finite value", j);
    }
    if (std::abs(log_std[j]) > kMaxAbsLogStd) {
      return Status::InvalidArgument(
          "policy.log_std[{}]: {} is outside [-{}, {}] (the std would overflow or vanish in "
          "float)",
          j, log_std[j], kMaxAbsLogStd, kMaxAbsLogStd);
    }
  }
  ASSIGN_OR_RETURN(ObsNormalizer norm, NormalizerFromProto(p.normalizer(), kObsDim, "policy"));
  // Finite actions for every observation: the normaliser clips (else observations of a physical
  // vehicle stay below 1e6 in SI units), and the network cannot overflow float from there.
  const double bound =
      OutputBound(shape, params.data(), norm.enabled() ? norm.clip() : kMaxObservation);
  if (!(bound < kMaxOutputBound)) {
    return Status::InvalidArgument(
        "policy.net: outputs can overflow (bound {} for inputs within +-{}): weights far beyond a "
        "trained network's",
        bound, norm.enabled() ? norm.clip() : kMaxObservation);
  }
  return Policy(std::move(shape), std::move(params), std::move(log_std), std::move(norm),
                p.version());
}

}  // namespace truav::policy
