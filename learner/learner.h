// The learner: both networks and the log-std in one flat parameter vector, Adam, the observation
// normaliser, reward scaling and its own RNG; Update() turns one SegmentBatch into parameter
// updates by PPO (Eq. 9, epochs of shuffled minibatches) or A2C (one step on the whole batch).
// All buffers are sized on the first Update and reused while the batch shape stays the same.
// Not thread-safe.
#pragma once

#include <cstdint>
#include <vector>

#include "common/policy/normalizer.h"
#include "common/policy/policy.h"
#include "common/random/rng.h"
#include "common/status.h"
#include "learner/actor_critic.h"
#include "learner/adam.h"
#include "learner/algorithm.h"
#include "learner/demonstrations.h"
#include "learner/loss.h"
#include "learner/reward_scaler.h"
#include "learner/segment.h"
#include "truav/checkpoint.pb.h"
#include "truav/learn.pb.h"

namespace truav::learner {

// Diagnostics of one update; losses and KL are means over the gradient steps taken.
struct UpdateStats {
  LossStats loss;
  double explained_variance = 0;  // 1 - Var(R - V) / Var(R), V before the update
  double grad_norm = 0;           // mean global gradient norm before clipping
  double learning_rate = 0;       // used in this update (KL-adapted: the mean over its steps)
  double value_mean = 0;          // mean V over the batch before the update
  int epochs = 0;                 // epochs started
  int gradient_steps = 0;
  bool stopped_early = false;  // target_kl reached
};

// Parameters and gradients aligned alike in every learner, so that Eigen's vectorised reductions
// (e.g. the gradient norm) sum in the same order and a resumed learner continues bit for bit.
using ParamVector = std::vector<float, Eigen::aligned_allocator<float>>;

class Learner {
 public:
  // `config` must have passed config::ValidateRunConfig (the loader does this). Initialises the
  // networks orthogonally (gains sqrt(2), 0.01 for the policy output, 1 for the value output)
  // from config.seed().
  explicit Learner(const config::LearnConfig& config);

  // A new learner of `config` that starts from `from`'s policy (network, log-std, observation
  // normaliser) and value network: a warm start, e.g. fine-tuning a trained controller under
  // disturbances. Iteration, Adam and the learning-rate schedule start afresh; the reward scaler
  // is kept when both scale rewards with the same gamma; training_time_s carries `from`'s, so
  // that the run reports the whole training time of its controller. Refuses networks of other
  // shapes than config's and another observation normalisation, naming both.
  static StatusOr<Learner> WarmStart(const config::LearnConfig& config, const Learner& from);

  // One update on experience gathered by policy() (or a recent version of it). The behaviour
  // log-probs in the batch are the ratio's denominator. After the gradient steps the normaliser
  // absorbs the batch's raw observations and the iteration count advances. Refuses a batch that
  // fails SegmentBatch::Validate.
  StatusOr<UpdateStats> Update(const SegmentBatch& batch);

  // The warm start by imitation (learner/imitation.h) on demonstrations d: the normaliser absorbs
  // the observations of d's last new_rows rows (those an earlier call has not seen); then
  // `epochs` passes of shuffled minibatches of `minibatch_rows` rows (all rows when fewer) over
  // all of d fit the policy's mean to d's actions (A2C's loss with advantage 1, that is the
  // actions' log-likelihood, with the log-std held) and the value network to d's returns
  // (value_coef), gradients clipped at max_grad_norm, with an Adam of its own at learning_rate.
  // The iteration stays 0 and PPO's Adam is untouched. Refuses a learner past iteration 0, empty
  // or non-finite demonstrations, and a fit gone non-finite (the learner keeps its state).
  StatusOr<ImitationStats> Imitate(const Demonstrations& d, int new_rows, int epochs,
                                   int minibatch_rows, double learning_rate);

  // The current policy (version = iteration), kept in sync by Update.
  const policy::Policy& policy() const { return policy_; }
  int64_t iteration() const { return iteration_; }
  // Learner wall time spent on this training so far, over every process of the run (s); kept in
  // the checkpoint. Set by the learner process; Update does not change it.
  double training_time_s() const { return training_time_s_; }
  void set_training_time_s(double seconds) { training_time_s_ = seconds; }
  const config::LearnConfig& config() const { return config_; }
  const ActorCriticLayout& layout() const { return layout_; }
  const ParamVector& params() const { return params_; }
  const Adam& adam() const { return adam_; }
  const random::Rng& rng() const { return rng_; }
  const policy::ObsNormalizer& normalizer() const { return normalizer_; }
  // The learning rate the next Update starts with: with desired_kl > 0 the KL-adapted rate (which
  // Update changes step by step), else learning_rate, with anneal_learning_rate annealed linearly
  // to final_learning_rate_fraction of it at total_iterations, and kept there.
  double CurrentLearningRate() const;
  // The discount the next Update's advantages use: learn.gamma, or on learn.gamma_ramp_iterations
  // the ramp's value at this iteration.
  double CurrentGamma() const;
  // V(s) for n observations (row-major n x kObsDim) with the current normaliser.
  void Values(const double* obs, int n, double* values);

  learn::LearnerState ToProto() const;
  // Refuses an invalid config, networks that do not match it, wrong sizes and non-finite values,
  // naming the field.
  static StatusOr<Learner> FromProto(const learn::LearnerState& proto);

 private:
  void SyncPolicy();
  // Normalised observations, values, rewards, GAE of the batch into the per-row buffers.
  void Prepare(const SegmentBatch& b, UpdateStats* stats);
  // The loss of `options` and its gradient (into grad_) on mb_, over learn.update_threads
  // threads.
  LossStats MinibatchGradient(const LossOptions& options);
  // Mean (mu - a)^2 and mean 0.5 (V - R)^2 over d, on normalised observations x.
  std::pair<double, double> ImitationErrors(const Demonstrations& d, const policy::Mat<float>& x);
  // One gradient step on rows idx[0, n); returns false (no step) when the KL target is exceeded.
  // With desired_kl > 0 it first adapts the rate to this minibatch's KL and steps with it. Adds
  // the rate it stepped with to *lr_sum.
  bool Step(const SegmentBatch& b, const int* idx, int n, UpdateStats* stats, double* lr_sum);

  config::LearnConfig config_;
  std::shared_ptr<const Algorithm> algorithm_;  // immutable, shared by copies
  ActorCriticLayout layout_;
  ParamVector params_, grad_;
  Adam adam_;
  random::Rng rng_;
  policy::ObsNormalizer normalizer_;
  RewardScaler reward_scaler_;
  int64_t iteration_ = 0;
  double training_time_s_ = 0;
  double adaptive_lr_ = 0;  // with desired_kl > 0
  policy::Policy policy_;

  // Per-row buffers of the current batch.
  policy::Mat<float> x_;  // policy::kObsDim x rows, normalised
  std::vector<double> values_, boot_values_, rewards_, adv_, ret_;
  std::vector<double> boot_obs_;  // bootstrap observations, gathered
  policy::Mat<float> x_boot_;
  policy::MlpWorkspace<float> eval_ws_;
  std::vector<int> index_;
  LossBatch<float> mb_;
  LossWorkspace<float> loss_ws_;
  // learn.update_threads > 1: the minibatch's parts, their scratch, gradients and losses.
  std::vector<LossBatch<float>> parts_;
  std::vector<LossWorkspace<float>> part_ws_;
  std::vector<ParamVector> part_grad_;
  std::vector<LossStats> part_stats_;
};

}  // namespace truav::learner
