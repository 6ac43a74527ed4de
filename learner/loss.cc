#include "learner/loss.h"

#include <cmath>

#include "common/policy/gaussian.h"

namespace truav::learner {

template <class S>
void LossBatch<S>::Resize(int n) {
  obs.resize(policy::kObsDim, n);
  actions.resize(policy::kActDim, n);
  old_log_prob.resize(n);
  advantages.resize(n);
  returns.resize(n);
  old_values.resize(n);
}

template <class S>
void LossWorkspace<S>::Resize(const ActorCriticLayout& layout, int n) {
  policy.Resize(layout.policy, n);
  value.Resize(layout.value, n);
  diff.resize(policy::kActDim, n);
  log_prob.resize(n);
  dlogp.resize(n);
}

template <class S>
LossStats LossAndGradient(const ActorCriticLayout& layout, const LossOptions& o, const S* params,
                          const LossBatch<S>& b, LossWorkspace<S>* ws, S* grad) {
  const int n = b.size();
  const S inv_n = S(1) / S(n);
  ws->Resize(layout, n);
  const S* log_std_p = params + layout.log_std_offset;
  Eigen::Map<const Eigen::Array<S, policy::kActDim, 1>> log_std(log_std_p);
  const Eigen::Array<S, policy::kActDim, 1> inv_var = (S(-2) * log_std).exp();  // 1 / sigma^2

  policy::MlpForward(layout.policy, params, b.obs, &ws->policy);
  policy::MlpForward(layout.value, params + layout.value_offset, b.obs, &ws->value);
  const policy::Mat<S>& mu = ws->policy.output();
  const auto v = ws->value.output().row(0).transpose();  // n

  // z = a - mu; log pi = -0.5 sum_j z_j^2 / sigma_j^2 - sum_j log_std_j - k/2 log(2 pi).
  ws->diff = b.actions - mu;
  ws->log_prob = (S(-0.5) * (ws->diff.array().square().colwise() * inv_var).colwise().sum())
                     .transpose()
                     .matrix();
  ws->log_prob.array() -= log_std.sum() + S(policy::kActDim * policy::kHalfLog2Pi);

  LossStats st;
  double kl = 0, clipped = 0, policy_loss = 0;
  const S lo = S(1 - o.clip_range), hi = S(1 + o.clip_range);
  for (int i = 0; i < n; ++i) {
    const S A = b.advantages[i];
    const S log_ratio = ws->log_prob[i] - b.old_log_prob[i];
    const S r = std::exp(log_ratio);
    kl += static_cast<double>((r - S(1)) - log_ratio);
    clipped += (r < lo || r > hi) ? 1.0 : 0.0;
    if (o.kind == LossKind::kPpo) {
      // min(r A, clip(r) A): the clipped branch is strictly smaller only when r leaves the
      // interval on the side A favours; then the gradient through r is 0.
      const bool clip_active = A >= S(0) ? r > hi : r < lo;
      policy_loss -= static_cast<double>(clip_active ? (A >= S(0) ? hi : lo) * A : r * A);
      ws->dlogp[i] = clip_active ? S(0) : -r * A * inv_n;
    } else {
      policy_loss -= static_cast<double>(A * ws->log_prob[i]);
      ws->dlogp[i] = -A * inv_n;
    }
  }
  st.policy_loss = policy_loss / n;
  st.approx_kl = kl / n;
  st.clip_fraction = clipped / n;
  st.entropy = policy::GaussianEntropy(log_std_p, policy::kActDim);

  // dlog pi / dmu_j = z_j / sigma_j^2; dlog pi / dlog_std_j = z_j^2 / sigma_j^2 - 1.
  ws->diff.array().colwise() *= inv_var;  // now z / sigma^2
  policy::Mat<S>& dmu = ws->policy.output_grad();
  dmu = (ws->diff.array().rowwise() * ws->dlogp.transpose().array()).matrix();
  Eigen::Array<S, policy::kActDim, 1> dlog_std =
      ((ws->diff.array().square().colwise() / inv_var).rowwise() * ws->dlogp.transpose().array())
          .rowwise()
          .sum() -
      ws->dlogp.sum();
  dlog_std -= S(o.entropy_coef);  // d(-c H) / dlog_std_j = -c
  Eigen::Map<Eigen::Array<S, policy::kActDim, 1>>(grad + layout.log_std_offset) = dlog_std;

  // Value loss and dL/dV.
  policy::Mat<S>& dv = ws->value.output_grad();
  double value_loss = 0;
  const S vc = S(o.value_coef);
  const bool clip_value = o.kind == LossKind::kPpo && o.value_clip_range > 0;
  const S c = S(o.value_clip_range);
  for (int i = 0; i < n; ++i) {
    const S e = v[i] - b.returns[i];
    if (clip_value) {
      const S dvo = v[i] - b.old_values[i];
      const S vclip = b.old_values[i] + std::min(std::max(dvo, -c), c);
      const S ec = vclip - b.returns[i];
      if (e * e >= ec * ec) {
        value_loss += 0.5 * static_cast<double>(e * e);
        dv(0, i) = vc * e * inv_n;
      } else {
        value_loss += 0.5 * static_cast<double>(ec * ec);
        dv(0, i) = (dvo > -c && dvo < c) ? vc * ec * inv_n : S(0);
      }
    } else {
      value_loss += 0.5 * static_cast<double>(e * e);
      dv(0, i) = vc * e * inv_n;
    }
  }
  st.value_loss = value_loss / n;
  st.loss = st.policy_loss + o.value_coef * st.value_loss - o.entropy_coef * st.entropy;

  policy::MlpBackward(layout.policy, params, b.obs, &ws->policy, grad);
  policy::MlpBackward(layout.value, params + layout.value_offset, b.obs, &ws->value,
                      grad + layout.value_offset);
  return st;
}

template struct LossBatch<float>;
template struct LossBatch<double>;
template struct LossWorkspace<float>;
template struct LossWorkspace<double>;
template LossStats LossAndGradient<float>(const ActorCriticLayout&, const LossOptions&,
                                          const float*, const LossBatch<float>&,
                                          LossWorkspace<float>*, float*);
template LossStats LossAndGradient<double>(const ActorCriticLayout&, const LossOptions&,
                                           const double*, const LossBatch<double>&,
                                           LossWorkspace<double>*, double*);

}  // namespace truav::learner
