// The actor-critic losses of PPO (Eq. 9) and A2C on one minibatch, and their exact gradient with
// respect to every parameter (both networks and the log-std). Losses are means over the
// minibatch; the total minimised is
//   L = L_pi + value_coef L_V - entropy_coef H
// PPO:  L_pi = -mean(min(r A, clip(r, 1 - eps, 1 + eps) A)),  r = exp(log pi - log pi_behaviour)
//       L_V  = mean(0.5 (V - R)^2), or with value clipping
//              mean(0.5 max((V - R)^2, (V_old + clip(V - V_old, -c, c) - R)^2))
// A2C:  L_pi = -mean(A log pi),  L_V = mean(0.5 (V - R)^2)
// At the clip boundary (r exactly 1 +- eps) the unclipped branch is taken, so the gradient flows.
#pragma once

#include "common/policy/mlp.h"
#include "learner/actor_critic.h"

namespace truav::learner {

enum class LossKind { kPpo, kA2c };

struct LossOptions {
  LossKind kind = LossKind::kPpo;
  double clip_range = 0.2;      // eps of Eq. 9 (PPO)
  double value_clip_range = 0;  // c; 0 = no value clipping (PPO)
  double entropy_coef = 0;
  double value_coef = 0.5;
};

// One minibatch, samples as columns. All sized by the caller to n columns.
template <class S>
struct LossBatch {
  policy::Mat<S> obs;           // policy::kObsDim x n, normalised
  policy::Mat<S> actions;       // policy::kActDim x n, the unclipped samples
  policy::Vec<S> old_log_prob;  // n, behaviour log-densities
  policy::Vec<S> advantages;    // n (already normalised if wanted)
  policy::Vec<S> returns;       // n, value targets R
  policy::Vec<S> old_values;    // n, V before the update (value clipping)
  void Resize(int n);
  int size() const { return static_cast<int>(obs.cols()); }
};

struct LossStats {
  double loss = 0;           // L
  double policy_loss = 0;    // L_pi
  double value_loss = 0;     // L_V (without value_coef)
  double entropy = 0;        // H (nats)
  double approx_kl = 0;      // mean((r - 1) - log r), KL(behaviour || current) estimate
  double clip_fraction = 0;  // fraction with |r - 1| > eps
  // this += w * other, field by field (sums and weighted means of minibatch statistics).
  void AddScaled(const LossStats& other, double w) {
    loss += w * other.loss;
    policy_loss += w * other.policy_loss;
    value_loss += w * other.value_loss;
    entropy += w * other.entropy;
    approx_kl += w * other.approx_kl;
    clip_fraction += w * other.clip_fraction;
  }
};

// Scratch buffers of one minibatch size; reused across calls without allocation.
template <class S>
struct LossWorkspace {
  policy::MlpWorkspace<S> policy, value;
  policy::Mat<S> diff;             // (a - mu) / sigma^2
  policy::Vec<S> log_prob, dlogp;  // log pi, dL / dlog pi
  void Resize(const ActorCriticLayout& layout, int n);
};

// Computes the losses at params (layout.num_params values) and WRITES dL/dparams into grad.
template <class S>
LossStats LossAndGradient(const ActorCriticLayout& layout, const LossOptions& options,
                          const S* params, const LossBatch<S>& batch, LossWorkspace<S>* ws,
                          S* grad);

}  // namespace truav::learner
