// Optional reward scaling: rewards divided by the running standard deviation of the discounted
// return ret <- gamma ret + r (reset at the end of each episode), kept per segment stream (segment
// s of every batch continues stream s). The statistics include the current batch.
#pragma once

#include <vector>

#include "learner/segment.h"
#include "truav/checkpoint.pb.h"

namespace truav::learner {

class RewardScaler {
 public:
  RewardScaler() = default;
  RewardScaler(bool enabled, double gamma) : enabled_(enabled), gamma_(gamma) {}

  // out[k] = batch.reward[k] / sqrt(var(ret) + 1e-8), or the reward itself when disabled.
  void Apply(const SegmentBatch& batch, std::vector<double>* out);

  bool enabled() const { return enabled_; }
  double stddev() const;
  learn::RewardScaler ToProto() const;
  // Refuses non-finite or negative statistics.
  Status FromProto(const learn::RewardScaler& p);

 private:
  bool enabled_ = false;
  double gamma_ = 0.99;
  double count_ = 0, mean_ = 0, var_ = 1;
  std::vector<double> ret_;  // per stream
};

}  // namespace truav::learner
