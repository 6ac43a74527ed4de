#include "learner/learner.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <system_error>
#include <thread>
#include <tuple>
#include <utility>

#include "common/config/load.h"
#include "learner/gae.h"
#include "learner/init.h"

namespace truav::learner {

Learner::Learner(const config::LearnConfig& config)
    : config_(config),
      algorithm_(MakeAlgorithm(config)),
      layout_(ActorCriticLayout::FromConfig(config)),
      params_(layout_.num_params, 0.0f),
      grad_(layout_.num_params, 0.0f),
      adam_(layout_.num_params, config.adam_beta1(), config.adam_beta2(), config.adam_epsilon()),
      rng_(config.seed()),
      normalizer_(policy::kObsDim, config.normalize_observations(), config.observation_clip()),
      reward_scaler_(config.scale_rewards(), config.gamma()),
      adaptive_lr_(config.learning_rate()) {
  OrthogonalInit(layout_.policy, std::sqrt(2.0), 0.01, rng_, params_.data());
  std::fill_n(params_.begin() + layout_.log_std_offset, policy::kActDim,
              static_cast<float>(config.initial_log_std()));
  OrthogonalInit(layout_.value, std::sqrt(2.0), 1.0, rng_, params_.data() + layout_.value_offset);
  SyncPolicy();
}

StatusOr<Learner> Learner::WarmStart(const config::LearnConfig& config, const Learner& from) {
  Learner l(config);
  auto shape = [](const config::Network& n) {
    return fmt::format("{}x{}", n.hidden_layers(), n.hidden_width());
  };
  if (!(l.layout_.policy == from.layout_.policy) || !(l.layout_.value == from.layout_.value)) {
    return Status::InvalidArgument(
        "warm start: networks of the checkpoint (policy {}, value {}) do not match the config's "
        "(policy {}, value {}; layers x width)",
        shape(from.config_.policy_net()), shape(from.config_.value_net()),
        shape(config.policy_net()), shape(config.value_net()));
  }
  // The policy acts on observations normalised as it was trained; another normalisation would
  // feed it inputs it never saw.
  if (config.normalize_observations() != from.config_.normalize_observations() ||
      config.observation_clip() != from.config_.observation_clip()) {
    return Status::InvalidArgument(
        "warm start: the checkpoint's observation normalisation (normalize_observations {}, "
        "observation_clip {}) differs from the config's ({}, {})",
        from.config_.normalize_observations(), from.config_.observation_clip(),
        config.normalize_observations(), config.observation_clip());
  }
  std::copy(from.params_.begin(), from.params_.end(), l.params_.begin());
  l.normalizer_ = from.normalizer_;
  if (config.scale_rewards() && from.config_.scale_rewards() &&
      config.gamma() == from.config_.gamma()) {
    l.reward_scaler_ = from.reward_scaler_;
  }
  l.training_time_s_ = from.training_time_s_;
  l.SyncPolicy();
  return l;
}

void Learner::SyncPolicy() {
  std::vector<float> net(params_.begin(), params_.begin() + layout_.policy.num_params());
  std::vector<float> log_std(params_.begin() + layout_.log_std_offset,
                             params_.begin() + layout_.log_std_offset + policy::kActDim);
  policy_ = policy::Policy(layout_.policy, std::move(net), std::move(log_std), normalizer_,
                           static_cast<uint64_t>(iteration_));
}

double Learner::CurrentLearningRate() const {
  if (config_.desired_kl() > 0) return adaptive_lr_;
  const double lr = config_.learning_rate();
  if (!config_.anneal_learning_rate()) return lr;
  const double frac = static_cast<double>(iteration_) / config_.total_iterations();
  // lr at iteration 0 and f * lr from total_iterations on, exactly; with f = 0 (the default) this
  // is lr * max(0, 1 - frac) bit for bit, the schedule before final_learning_rate_fraction.
  const double f = config_.final_learning_rate_fraction();
  return lr * (f + (1.0 - f) * std::max(0.0, 1.0 - frac));
}

double Learner::CurrentGamma() const {
  const int64_t n = config_.gamma_ramp_iterations();
  if (n <= 0 || iteration_ >= n || config_.gamma() >= 1) return config_.gamma();
  const double h0 = 1.0 / (1.0 - config_.gamma_initial()), h1 = 1.0 / (1.0 - config_.gamma());
  const double h = h0 + (h1 - h0) * static_cast<double>(iteration_) / static_cast<double>(n);
  return 1.0 - 1.0 / h;
}

void Learner::Values(const double* obs, int n, double* values) {
  policy::Mat<float> x(policy::kObsDim, n);
  normalizer_.Apply(obs, n, &x);
  policy::MlpWorkspace<float> ws;
  ws.Resize(layout_.value, n);
  policy::MlpForward(layout_.value, params_.data() + layout_.value_offset, x, &ws);
  for (int i = 0; i < n; ++i) values[i] = ws.output()(0, i);
}

void Learner::Prepare(const SegmentBatch& b, UpdateStats* stats) {
  const int N = b.rows(), S = b.num_segments, T = b.steps;
  const float* vp = params_.data() + layout_.value_offset;
  x_.resize(policy::kObsDim, N);
  normalizer_.Apply(b.obs.data(), N, &x_);
  eval_ws_.Resize(layout_.value, N);
  policy::MlpForward(layout_.value, vp, x_, &eval_ws_);
  values_.resize(N);
  for (int k = 0; k < N; ++k) values_[k] = eval_ws_.output()(0, k);

  // Bootstrap values: the observation after each segment, then each truncated step's final one.
  boot_obs_.assign(b.last_obs.begin(), b.last_obs.end());
  for (int k = 0; k < N; ++k) {
    if (b.truncated[k] && !b.terminated[k]) {
      boot_obs_.insert(boot_obs_.end(),
                       b.final_obs.begin() + static_cast<size_t>(k) * policy::kObsDim,
                       b.final_obs.begin() + static_cast<size_t>(k + 1) * policy::kObsDim);
    }
  }
  const int M = static_cast<int>(boot_obs_.size() / policy::kObsDim);
  x_boot_.resize(policy::kObsDim, M);
  normalizer_.Apply(boot_obs_.data(), M, &x_boot_);
  policy::MlpWorkspace<float>& ws = loss_ws_.value;  // scratch; resized again by the loss
  ws.Resize(layout_.value, M);
  policy::MlpForward(layout_.value, vp, x_boot_, &ws);
  boot_values_.assign(N, 0.0);
  int j = S;
  for (int k = 0; k < N; ++k) {
    if (b.truncated[k] && !b.terminated[k]) boot_values_[k] = ws.output()(0, j++);
  }

  reward_scaler_.Apply(b, &rewards_);
  const double gamma = CurrentGamma();
  adv_.resize(N);
  ret_.resize(N);
  for (int s = 0; s < S; ++s) {
    const int o = s * T;
    Gae(T, gamma, config_.gae_lambda(), rewards_.data() + o, values_.data() + o,
        b.terminated.data() + o, b.truncated.data() + o, boot_values_.data() + o, ws.output()(0, s),
        adv_.data() + o, ret_.data() + o);
  }

  // Explained variance of the values before the update.
  double mr = 0, mv = 0, me = 0;
  for (int k = 0; k < N; ++k) {
    mr += ret_[k];
    mv += values_[k];
    me += ret_[k] - values_[k];
  }
  mr /= N;
  mv /= N;
  me /= N;
  double var_r = 0, var_e = 0;
  for (int k = 0; k < N; ++k) {
    var_r += (ret_[k] - mr) * (ret_[k] - mr);
    const double e = ret_[k] - values_[k] - me;
    var_e += e * e;
  }
  stats->explained_variance = var_r > 0 ? 1.0 - var_e / var_r : 0.0;
  stats->value_mean = mv;
}

LossStats Learner::MinibatchGradient(const LossOptions& options) {
  const int n = mb_.size();
  const int threads = std::clamp(config_.update_threads(), 1, n);
  if (threads == 1) {
    return LossAndGradient(layout_, options, params_.data(), mb_, &loss_ws_, grad_.data());
  }
  parts_.resize(threads);
  part_ws_.resize(threads);
  part_grad_.resize(threads);
  part_stats_.resize(threads);
  for (int t = 0; t < threads; ++t) {
    const int begin = static_cast<int>(static_cast<int64_t>(n) * t / threads);
    const int m = static_cast<int>(static_cast<int64_t>(n) * (t + 1) / threads) - begin;
    LossBatch<float>& p = parts_[t];
    p.Resize(m);
    p.obs = mb_.obs.middleCols(begin, m);
    p.actions = mb_.actions.middleCols(begin, m);
    p.old_log_prob = mb_.old_log_prob.segment(begin, m);
    p.advantages = mb_.advantages.segment(begin, m);
    p.returns = mb_.returns.segment(begin, m);
    p.old_values = mb_.old_values.segment(begin, m);
    part_grad_[t].resize(layout_.num_params);
  }
  auto work = [&](int t) {
    part_stats_[t] = LossAndGradient(layout_, options, params_.data(), parts_[t], &part_ws_[t],
                                     part_grad_[t].data());
  };
  std::vector<std::thread> workers;
  workers.reserve(threads - 1);
  int started = 1;
  try {
    for (; started < threads; ++started) workers.emplace_back(work, started);
  } catch (const std::system_error&) {
    // No thread to be had: the parts not started run here (same result).
  }
  for (int t = started; t < threads; ++t) work(t);
  work(0);
  for (std::thread& w : workers) w.join();
  // Every loss is a mean over the minibatch: the parts' means weighted by their sizes.
  LossStats ls;
  std::fill(grad_.begin(), grad_.end(), 0.0f);
  for (int t = 0; t < threads; ++t) {
    const double w = static_cast<double>(parts_[t].size()) / n;
    const float wf = static_cast<float>(w);
    const ParamVector& g = part_grad_[t];
    for (int i = 0; i < layout_.num_params; ++i) grad_[i] += wf * g[i];
    ls.AddScaled(part_stats_[t], w);
  }
  return ls;
}

bool Learner::Step(const SegmentBatch& b, const int* idx, int n, UpdateStats* stats,
                   double* lr_sum) {
  mb_.Resize(n);
  for (int i = 0; i < n; ++i) {
    const int k = idx[i];
    for (int j = 0; j < policy::kActDim; ++j) {
      mb_.actions(j, i) =
          static_cast<float>(b.actions[static_cast<size_t>(k) * policy::kActDim + j]);
    }
    mb_.old_log_prob[i] = static_cast<float>(b.log_prob[k]);
    mb_.obs.col(i) = x_.col(k);
    mb_.old_values[i] = static_cast<float>(values_[k]);
    mb_.returns[i] = static_cast<float>(ret_[k]);
    mb_.advantages[i] = static_cast<float>(adv_[k]);
  }
  if (config_.normalize_advantage() && n > 1) {
    const float mean = mb_.advantages.mean();
    const float sd = std::sqrt((mb_.advantages.array() - mean).square().sum() / (n - 1));
    mb_.advantages = ((mb_.advantages.array() - mean) / (sd + 1e-8f)).matrix();
  }
  const LossStats ls = MinibatchGradient(algorithm_->Loss());
  if (config_.target_kl() > 0 && ls.approx_kl > config_.target_kl()) {
    stats->stopped_early = true;
    return false;
  }
  double lr = stats->learning_rate;
  if (config_.desired_kl() > 0) {
    // rsl_rl's rule: a factor 1.5 away from a band of [desired / 2, 2 desired].
    const double kl = ls.approx_kl, desired = config_.desired_kl();
    if (kl > 2 * desired) {
      adaptive_lr_ /= 1.5;
    } else if (kl < desired / 2) {
      adaptive_lr_ *= 1.5;
    }
    adaptive_lr_ =
        std::clamp(adaptive_lr_, config_.learning_rate_min(), config_.learning_rate_max());
    lr = adaptive_lr_;
  }
  *lr_sum += lr;
  stats->grad_norm += ClipGradNorm(grad_.data(), layout_.num_params, config_.max_grad_norm());
  adam_.Step(params_.data(), grad_.data(), lr);
  stats->loss.AddScaled(ls, 1.0);
  ++stats->gradient_steps;
  return true;
}

std::pair<double, double> Learner::ImitationErrors(const Demonstrations& d,
                                                   const policy::Mat<float>& x) {
  const int N = d.rows();
  constexpr int kChunk = 8192;  // rows per forward pass: bounded scratch for any N
  policy::MlpWorkspace<float> pw, vw;
  double se = 0, ve = 0;
  for (int begin = 0; begin < N; begin += kChunk) {
    const int n = std::min(kChunk, N - begin);
    const policy::Mat<float> xc = x.middleCols(begin, n);
    pw.Resize(layout_.policy, n);
    vw.Resize(layout_.value, n);
    policy::MlpForward(layout_.policy, params_.data(), xc, &pw);
    policy::MlpForward(layout_.value, params_.data() + layout_.value_offset, xc, &vw);
    for (int i = 0; i < n; ++i) {
      const size_t k = static_cast<size_t>(begin + i);
      for (int j = 0; j < policy::kActDim; ++j) {
        const double e = pw.output()(j, i) - d.actions[k * policy::kActDim + j];
        se += e * e;
      }
      const double e = vw.output()(0, i) - d.returns[k];
      ve += 0.5 * e * e;
    }
  }
  return {se / (static_cast<double>(N) * policy::kActDim), ve / N};
}

StatusOr<ImitationStats> Learner::Imitate(const Demonstrations& d, int new_rows, int epochs,
                                          int minibatch_rows, double learning_rate) {
  if (iteration_ != 0) {
    return Status::InvalidArgument("imitation: the learner is at iteration {}, not a new one",
                                   iteration_);
  }
  const int N = d.rows();
  if (N < 1 || d.obs.size() != static_cast<size_t>(N) * policy::kObsDim ||
      d.actions.size() != static_cast<size_t>(N) * policy::kActDim) {
    return Status::InvalidArgument(
        "imitation: {} returns, {} observation values and {} action values: need at least one row "
        "and {} observation and {} action values per row",
        N, d.obs.size(), d.actions.size(), policy::kObsDim, policy::kActDim);
  }
  for (const std::vector<double>* v : {&d.obs, &d.actions, &d.returns}) {
    for (double x : *v) {
      if (!std::isfinite(x)) return Status::InvalidArgument("imitation: a non-finite value");
    }
  }
  if (epochs < 1 || minibatch_rows < 1 || !(learning_rate > 0) || new_rows < 0 || new_rows > N) {
    return Status::InvalidArgument(
        "imitation: epochs {}, minibatch rows {}, learning rate {}: each must be > 0; new rows {} "
        "must be in [0, {}]",
        epochs, minibatch_rows, learning_rate, new_rows, N);
  }
  const ParamVector params_before = params_;
  const random::Rng rng_before = rng_;
  const policy::ObsNormalizer normalizer_before = normalizer_;
  if (new_rows > 0) {
    normalizer_.Update(d.obs.data() + static_cast<size_t>(N - new_rows) * policy::kObsDim,
                       new_rows);
  }
  policy::Mat<float> x(policy::kObsDim, N);
  normalizer_.Apply(d.obs.data(), N, &x);
  ImitationStats st;
  st.rows = N;
  std::tie(st.action_mse_before, st.value_loss_before) = ImitationErrors(d, x);

  LossOptions options;
  options.kind = LossKind::kA2c;
  options.value_coef = config_.value_coef();
  Adam adam(layout_.num_params, config_.adam_beta1(), config_.adam_beta2(), config_.adam_epsilon());
  const int n = std::min(minibatch_rows, N);
  std::vector<int> index(N);
  std::iota(index.begin(), index.end(), 0);
  for (int e = 0; e < epochs; ++e) {
    rng_.Shuffle(index);
    for (int m = 0; m + n <= N; m += n) {
      mb_.Resize(n);
      for (int i = 0; i < n; ++i) {
        const int k = index[m + i];
        for (int j = 0; j < policy::kActDim; ++j) {
          mb_.actions(j, i) =
              static_cast<float>(d.actions[static_cast<size_t>(k) * policy::kActDim + j]);
        }
        mb_.obs.col(i) = x.col(k);
        mb_.old_log_prob[i] = 0;
        mb_.old_values[i] = 0;
        mb_.returns[i] = static_cast<float>(d.returns[k]);
        mb_.advantages[i] = 1;
      }
      MinibatchGradient(options);
      std::fill_n(grad_.begin() + layout_.log_std_offset, policy::kActDim, 0.0f);
      ClipGradNorm(grad_.data(), layout_.num_params, config_.max_grad_norm());
      adam.Step(params_.data(), grad_.data(), learning_rate);
      ++st.gradient_steps;
    }
  }
  std::tie(st.action_mse_after, st.value_loss_after) = ImitationErrors(d, x);
  bool finite = std::isfinite(st.action_mse_after) && std::isfinite(st.value_loss_after);
  for (float w : params_) finite = finite && std::isfinite(w);
  if (!finite) {
    params_ = params_before;
    rng_ = rng_before;
    normalizer_ = normalizer_before;
    return Status::Internal(
        "imitation: the fit gave non-finite parameters (learning rate {} too high?); the learner "
        "keeps its initial state",
        learning_rate);
  }
  SyncPolicy();
  return st;
}

StatusOr<UpdateStats> Learner::Update(const SegmentBatch& b) {
  RETURN_IF_ERROR(b.Validate());
  UpdateStats stats;
  stats.learning_rate = CurrentLearningRate();
  const int N = b.rows();
  const UpdatePlan plan = algorithm_->Plan();
  const int epochs = plan.epochs;
  const int mbs = plan.minibatches;
  const int n = N / mbs;  // minibatch size; N % mbs rows (different each epoch) are left out
  if (n < 1) {
    return Status::InvalidArgument(
        "learner: batch of {} rows is smaller than learn.num_minibatches ({})", N, mbs);
  }
  // The state before the update, restored if the update goes non-finite (a learning rate far too
  // high, say): the learner never holds, broadcasts or checkpoints non-finite parameters.
  const ParamVector params_before = params_;
  const Adam adam_before = adam_;
  const random::Rng rng_before = rng_;
  const RewardScaler scaler_before = reward_scaler_;
  const double lr_before = adaptive_lr_;
  Prepare(b, &stats);
  double lr_sum = 0;  // over the steps taken
  index_.resize(N);
  std::iota(index_.begin(), index_.end(), 0);
  for (int e = 0; e < epochs && !stats.stopped_early; ++e) {
    ++stats.epochs;
    if (plan.shuffle) rng_.Shuffle(index_);
    for (int m = 0; m < mbs; ++m) {
      const int* idx = index_.data() + static_cast<size_t>(m) * n;
      if (!Step(b, idx, n, &stats, &lr_sum)) break;
    }
  }
  if (stats.gradient_steps > 0) {
    const double g = stats.gradient_steps;
    LossStats mean;
    mean.AddScaled(stats.loss, 1.0 / g);
    stats.loss = mean;
    stats.grad_norm /= g;
    if (config_.desired_kl() > 0) stats.learning_rate = lr_sum / g;
  }
  const char* bad = nullptr;
  if (!std::isfinite(stats.grad_norm)) bad = "gradient norm";
  if (!std::isfinite(stats.loss.policy_loss) || !std::isfinite(stats.loss.value_loss) ||
      !std::isfinite(stats.loss.entropy)) {
    bad = "loss";
  }
  for (float w : params_) {
    if (!std::isfinite(w)) {
      bad = "parameters";
      break;
    }
  }
  if (bad != nullptr) {
    params_ = params_before;
    adam_ = adam_before;
    rng_ = rng_before;
    reward_scaler_ = scaler_before;
    adaptive_lr_ = lr_before;
    return Status::Internal(
        "learner: the update of iteration {} gave a non-finite {} (learning rate {} too high?); "
        "the learner keeps the state of iteration {}",
        iteration_ + 1, bad, stats.learning_rate, iteration_);
  }
  normalizer_.Update(b.obs.data(), N);
  ++iteration_;
  SyncPolicy();
  return stats;
}

learn::LearnerState Learner::ToProto() const {
  learn::LearnerState p;
  *p.mutable_config() = config_;
  *p.mutable_policy() = policy_.ToProto();
  *p.mutable_value_net() = policy::MlpToProto(layout_.value, params_.data() + layout_.value_offset);
  p.mutable_adam_m()->Add(adam_.m().data(), adam_.m().data() + adam_.m().size());
  p.mutable_adam_v()->Add(adam_.v().data(), adam_.v().data() + adam_.v().size());
  p.set_adam_steps(adam_.steps());
  p.set_iteration(iteration_);
  p.set_training_time_s(training_time_s_);
  if (config_.desired_kl() > 0) p.set_adaptive_learning_rate(adaptive_lr_);
  for (uint64_t w : rng_.state()) p.add_rng_state(w);
  *p.mutable_reward_scaler() = reward_scaler_.ToProto();
  return p;
}

StatusOr<Learner> Learner::FromProto(const learn::LearnerState& p) {
  // The stored config of any checkpoint version read, in this build's format: a field added
  // since the checkpoint was written gets its schema default (config::UpgradeRunConfig).
  config::RunConfig run;
  *run.mutable_learn() = p.config();
  ASSIGN_OR_RETURN(const config::RunConfig upgraded,
                   config::UpgradeRunConfig(std::move(run), {"learn"}, "learner.config"));
  Learner l(upgraded.learn());
  StatusOr<policy::Policy> policy = policy::Policy::FromProto(p.policy());
  if (!policy.ok()) return policy.status().WithPrefix("learner");
  if (!(policy.value().shape() == l.layout_.policy)) {
    return Status::InvalidArgument(
        "learner.policy: network shape does not match learner.config.policy_net");
  }
  policy::MlpShape value_shape;
  StatusOr<std::vector<float>> value =
      policy::MlpFromProto(p.value_net(), policy::kObsDim, 1, "learner.value_net", &value_shape);
  if (!value.ok()) return value.status();
  if (!(value_shape == l.layout_.value)) {
    return Status::InvalidArgument(
        "learner.value_net: network shape does not match learner.config.value_net");
  }
  const int np = l.layout_.num_params;
  if (p.adam_m_size() != np || p.adam_v_size() != np) {
    return Status::InvalidArgument(
        "learner.adam: {} and {} moments, expected {} (the parameter count)", p.adam_m_size(),
        p.adam_v_size(), np);
  }
  Eigen::VectorXf m(np), v(np);
  for (int i = 0; i < np; ++i) {
    m[i] = p.adam_m(i);
    v[i] = p.adam_v(i);
    if (!std::isfinite(m[i]) || !std::isfinite(v[i]) || v[i] < 0) {
      return Status::InvalidArgument("learner.adam: moments must be finite, second moments >= 0");
    }
  }
  if (p.adam_steps() < 0 || p.iteration() < 0) {
    return Status::InvalidArgument("learner: adam_steps and iteration must be >= 0");
  }
  if (!std::isfinite(p.training_time_s()) || p.training_time_s() < 0) {
    return Status::InvalidArgument("learner.training_time_s: must be finite and >= 0");
  }
  if (const double a = p.adaptive_learning_rate();
      a != 0 && !(a >= l.config_.learning_rate_min() && a <= l.config_.learning_rate_max())) {
    return Status::InvalidArgument(
        "learner.adaptive_learning_rate: {} is outside [learn.learning_rate_min, "
        "learn.learning_rate_max] = [{}, {}] (0 = none)",
        a, l.config_.learning_rate_min(), l.config_.learning_rate_max());
  }
  if (p.rng_state_size() != 4 ||
      (p.rng_state(0) | p.rng_state(1) | p.rng_state(2) | p.rng_state(3)) == 0) {
    return Status::InvalidArgument("learner.rng_state: must be 4 words, not all zero");
  }
  if (Status s = l.reward_scaler_.FromProto(p.reward_scaler()); !s.ok()) return s;
  const policy::Policy& pol = policy.value();
  std::copy(pol.params().begin(), pol.params().end(), l.params_.begin());
  std::copy(pol.log_std().begin(), pol.log_std().end(),
            l.params_.begin() + l.layout_.log_std_offset);
  std::copy(value.value().begin(), value.value().end(), l.params_.begin() + l.layout_.value_offset);
  l.normalizer_ = pol.normalizer();
  l.adam_.Set(p.adam_steps(), m, v);
  l.iteration_ = p.iteration();
  l.training_time_s_ = p.training_time_s();
  if (p.adaptive_learning_rate() != 0) l.adaptive_lr_ = p.adaptive_learning_rate();
  l.rng_.set_state({p.rng_state(0), p.rng_state(1), p.rng_state(2), p.rng_state(3)});
  l.SyncPolicy();
  return l;
}

}  // namespace truav::learner
