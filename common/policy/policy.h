// The acting half of the Gaussian policy: the policy network (action means), the log-std and a
// frozen observation normaliser. This is what an actor holds and what a policy file stores.
// Not thread-safe (it keeps scratch buffers); give each thread its own copy.
#pragma once

#include <cstdint>
#include <vector>

#include "common/policy/dims.h"
#include "common/policy/mlp.h"
#include "common/policy/normalizer.h"
#include "common/random/rng.h"
#include "common/status.h"
#include "truav/checkpoint.pb.h"

namespace truav::policy {

// The largest |log_std| a policy may have: sigma in [2e-9, 4.9e8]. Beyond about 88, exp
// overflows float and every action drawn is infinite; a trained policy stays within a few units
// of learn.initial_log_std (in [-5, 2]).
inline constexpr float kMaxAbsLogStd = 20;

class Policy {
 public:
  Policy() = default;
  // shape.in() == kObsDim, shape.out() == kActDim, params.size() == shape.num_params(),
  // log_std.size() == kActDim, normalizer.dim() == kObsDim (asserted; FromProto checks them).
  Policy(MlpShape shape, std::vector<float> params, std::vector<float> log_std,
         ObsNormalizer normalizer, uint64_t version);

  // For n observations (row-major n x kObsDim): draws actions a = mu + sigma * eps (row-major
  // n x kActDim, NOT clipped; the environment clips) and their log-densities log_prob[0, n).
  // Allocates only when n changes from the previous call.
  void Act(const double* obs, int n, random::Rng& rng, double* actions, double* log_prob);
  // The log-densities log_prob[0, n) of given actions (row-major n x kActDim, unclipped) under
  // this policy: what Act returned for them if it drew them (up to float rounding, ~1e-5).
  void LogProb(const double* obs, int n, const double* actions, double* log_prob);
  // Deterministic mode for evaluation: the means mu(s), clipped to [-1, 1].
  void Mean(const double* obs, int n, double* actions);

  // Copies the weights, log-std, normaliser and version of `other` (same shape) without
  // reallocating.
  void CopyFrom(const Policy& other);

  const MlpShape& shape() const { return shape_; }
  const std::vector<float>& params() const { return params_; }
  const std::vector<float>& log_std() const { return log_std_; }
  const ObsNormalizer& normalizer() const { return normalizer_; }
  uint64_t version() const { return version_; }

  learn::PolicyState ToProto() const;
  // Refuses wrong dimensions, inconsistent sizes, non-finite values and a log_std beyond
  // +-kMaxAbsLogStd, naming the field.
  static StatusOr<Policy> FromProto(const learn::PolicyState& proto);

 private:
  void Forward(const double* obs, int n);
  MlpShape shape_;
  std::vector<float> params_;
  std::vector<float> log_std_;
  ObsNormalizer normalizer_;
  uint64_t version_ = 0;
  // Scratch.
  Mat<float> x_;
  MlpWorkspace<float> ws_;
  Mat<float> eps_;
};

// Proto conversions of the parts a policy and a learner state share; FromProto checks sizes.
learn::Normalizer NormalizerToProto(const ObsNormalizer& n);
StatusOr<ObsNormalizer> NormalizerFromProto(const learn::Normalizer& p, int dim,
                                            const std::string& where);
learn::Mlp MlpToProto(const MlpShape& shape, const float* params);
// The shape must be in -> ... -> out; returns the params.
StatusOr<std::vector<float>> MlpFromProto(const learn::Mlp& p, int in, int out,
                                          const std::string& where, MlpShape* shape);

}  // namespace truav::policy
