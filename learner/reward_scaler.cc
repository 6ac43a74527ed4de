#include "learner/reward_scaler.h"

#include <cmath>

namespace truav::learner {

double RewardScaler::stddev() const { return std::sqrt(var_ + 1e-8); }

void RewardScaler::Apply(const SegmentBatch& b, std::vector<double>* out) {
  *out = b.reward;
  if (!enabled_) return;
  if (static_cast<int>(ret_.size()) != b.num_segments) ret_.assign(b.num_segments, 0.0);
  // Mean and variance of this batch's discounted returns, merged into the running ones.
  double sum = 0, sum_sq = 0;
  for (int s = 0; s < b.num_segments; ++s) {
    for (int t = 0; t < b.steps; ++t) {
      const int k = s * b.steps + t;
      ret_[s] = gamma_ * ret_[s] + b.reward[k];
      sum += ret_[s];
      sum_sq += ret_[s] * ret_[s];
      if (b.terminated[k] || b.truncated[k]) ret_[s] = 0;
    }
  }
  const double n = b.rows();
  const double bm = sum / n, bv = std::max(0.0, sum_sq / n - bm * bm);
  const double total = count_ + n, delta = bm - mean_;
  mean_ += delta * n / total;
  var_ = (var_ * count_ + bv * n + delta * delta * count_ * n / total) / total;
  count_ = total;
  const double inv = 1.0 / stddev();
  for (double& r : *out) r *= inv;
}

learn::RewardScaler RewardScaler::ToProto() const {
  learn::RewardScaler p;
  p.set_enabled(enabled_);
  p.set_count(count_);
  p.set_mean(mean_);
  p.set_var(var_);
  p.mutable_running_return()->Add(ret_.begin(), ret_.end());
  return p;
}

Status RewardScaler::FromProto(const learn::RewardScaler& p) {
  if (!std::isfinite(p.count()) || p.count() < 0 || !std::isfinite(p.mean()) ||
      !std::isfinite(p.var()) || p.var() < 0) {
    return Status::InvalidArgument(
        "learner.reward_scaler: statistics must be finite, count and var >= 0");
  }
  for (double r : p.running_return()) {
    if (!std::isfinite(r))
      return Status::InvalidArgument("learner.reward_scaler: non-finite return");
  }
  enabled_ = p.enabled();
  count_ = p.count();
  mean_ = p.mean();
  var_ = p.var();
  ret_.assign(p.running_return().begin(), p.running_return().end());
  return Status::Ok();
}

}  // namespace truav::learner
