// The acting policy, the normaliser and the learner's bookkeeping.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "common/config/load.h"
#include "learner/init.h"
#include "learner/learner.h"
#include "tests/common/test_util.h"

namespace truav::learner {
namespace {

using testing::PaperLearn;

TEST(LearnConfig, PaperCarriesTable3) {
  const config::LearnConfig l = PaperLearn();
  EXPECT_EQ(l.algorithm(), config::ALGORITHM_PPO);
  EXPECT_EQ(l.learning_rate(), 1e-5);
  EXPECT_EQ(l.clip_range(), 0.1);
  EXPECT_EQ(l.gamma(), 0.92);
  EXPECT_EQ(l.gae_lambda(), 0.95);
  EXPECT_EQ(l.entropy_coef(), 0.0);
  EXPECT_EQ(l.steps_per_rollout(), 200);
  EXPECT_EQ(l.policy_net().hidden_width(), 128);
  EXPECT_EQ(l.policy_net().hidden_layers(), 2);
  EXPECT_EQ(l.value_net().hidden_width(), 128);
  EXPECT_EQ(l.value_net().hidden_layers(), 2);
}

TEST(LearnConfig, OutOfRangeAndMissingFieldsAreRefused) {
  config::RunConfig c;
  *c.mutable_learn() = PaperLearn();
  c.mutable_learn()->set_gamma(1.5);
  Status s = config::ValidateRunConfig(c, {"learn"}, "t");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("learn.gamma: must be in [0, 1]"), std::string::npos) << s.message();
  *c.mutable_learn() = PaperLearn();
  c.mutable_learn()->clear_clip_range();
  s = config::ValidateRunConfig(c, {"learn"}, "t");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("learn.clip_range: missing"), std::string::npos) << s.message();
}

TEST(OrthogonalInit, RowsOrColumnsAreOrthonormalTimesGain) {
  policy::MlpShape shape({policy::kObsDim, 128, 128, policy::kActDim});
  std::vector<float> p(shape.num_params());
  random::Rng rng(5);
  OrthogonalInit(shape, std::sqrt(2.0), 0.01, rng, p.data());
  const Eigen::MatrixXd w0 = shape.W(p.data(), 0).cast<double>();  // 128 x 12: columns
  EXPECT_TRUE((w0.transpose() * w0).isApprox(2.0 * Eigen::MatrixXd::Identity(12, 12), 1e-5));
  const Eigen::MatrixXd w2 = shape.W(p.data(), 2).cast<double>();  // 4 x 128: rows
  EXPECT_TRUE((w2 * w2.transpose()).isApprox(1e-4 * Eigen::MatrixXd::Identity(4, 4), 1e-5));
  EXPECT_EQ(shape.b(p.data(), 1).cwiseAbs().maxCoeff(), 0.0f);
}

TEST(ObsNormalizer, RunningStatisticsEqualThoseOfAllData) {
  random::Rng rng(9);
  std::vector<double> x(300 * policy::kObsDim);
  rng.FillNormal(x.data(), static_cast<int>(x.size()));
  for (size_t i = 0; i < x.size(); ++i)
    x[i] = 3.0 * x[i] + static_cast<double>(i % policy::kObsDim);
  policy::ObsNormalizer n(policy::kObsDim, true, 10.0);
  n.Update(x.data(), 100);
  n.Update(x.data() + 100 * policy::kObsDim, 200);
  Eigen::Map<const Eigen::MatrixXd> all(x.data(), policy::kObsDim, 300);
  const Eigen::VectorXd mean = all.rowwise().mean();
  const Eigen::VectorXd var = (all.colwise() - mean).array().square().rowwise().mean();
  EXPECT_EQ(n.count(), 300);
  EXPECT_TRUE(n.mean().isApprox(mean, 1e-12));
  EXPECT_TRUE(n.var().isApprox(var, 1e-12));
  policy::Mat<float> out(policy::kObsDim, 1);
  n.Apply(x.data(), 1, &out);
  EXPECT_NEAR(out(3, 0), (x[3] - mean[3]) / std::sqrt(var[3] + 1e-8), 1e-5);
}

TEST(ObsNormalizer, ClipsAndDisabledIsIdentity) {
  policy::ObsNormalizer n(policy::kObsDim, true, 2.0);  // mean 0, var 1 before any update
  std::vector<double> x(policy::kObsDim, 5.0);
  x[1] = -0.5;
  policy::Mat<float> out(policy::kObsDim, 1);
  n.Apply(x.data(), 1, &out);
  EXPECT_FLOAT_EQ(out(0, 0), 2.0f);
  EXPECT_NEAR(out(1, 0), -0.5f, 1e-6);
  policy::ObsNormalizer off(policy::kObsDim, false, 2.0);
  off.Update(x.data(), 1);
  EXPECT_EQ(off.count(), 0);
  off.Apply(x.data(), 1, &out);
  EXPECT_FLOAT_EQ(out(0, 0), 5.0f);
}

TEST(Policy, LogProbIsTheGaussianDensityOfTheUnclippedSample) {
  config::LearnConfig c = PaperLearn();
  c.set_initial_log_std(0.3);  // std 1.35: many samples fall outside [-1, 1]
  Learner learner(c);
  policy::Policy policy = learner.policy();
  const int n = 64;
  random::Rng rng(2);
  std::vector<double> obs(n * policy::kObsDim), a(n * policy::kActDim), lp(n),
      mean(n * policy::kActDim);
  rng.FillNormal(obs.data(), static_cast<int>(obs.size()));
  policy.Act(obs.data(), n, rng, a.data(), lp.data());
  policy.Mean(obs.data(), n, mean.data());
  int outside = 0;
  for (int i = 0; i < n; ++i) {
    double expected = 0;
    for (int j = 0; j < policy::kActDim; ++j) {
      const double mu = mean[i * policy::kActDim + j], x = a[i * policy::kActDim + j],
                   s = std::exp(0.3);
      outside += std::abs(x) > 1;
      expected += -0.5 * ((x - mu) / s) * ((x - mu) / s) - 0.3 - 0.91893853320467274178;
    }
    EXPECT_NEAR(lp[i], expected, 1e-4) << i;
  }
  EXPECT_GT(outside, 0);  // the samples are stored unclipped
  // LogProb scores given actions the same way; another policy scores them differently.
  std::vector<double> again(n);
  policy.LogProb(obs.data(), n, a.data(), again.data());
  for (int i = 0; i < n; ++i) EXPECT_NEAR(again[i], lp[i], 1e-4) << i;
  config::LearnConfig c2 = c;
  c2.set_seed(c.seed() + 1);
  policy::Policy other = Learner(c2).policy();
  other.LogProb(obs.data(), n, a.data(), again.data());
  double max_diff = 0;
  for (int i = 0; i < n; ++i) max_diff = std::max(max_diff, std::abs(again[i] - lp[i]));
  EXPECT_GT(max_diff, 1e-2);
}

// A log_std beyond +-kMaxAbsLogStd is refused where a policy is loaded: at 89 exp overflows
// float and every action drawn would be infinite. At the bound itself actions stay finite.
TEST(Policy, FromProtoRefusesALogStdBeyondTheBound) {
  const learn::PolicyState good = Learner(PaperLearn()).policy().ToProto();
  for (float v : {89.0f, -45.0f, 20.01f, -20.01f}) {
    learn::PolicyState p = good;
    p.set_log_std(2, v);
    StatusOr<policy::Policy> r = policy::Policy::FromProto(p);
    ASSERT_FALSE(r.ok()) << v;
    EXPECT_EQ(r.message().rfind("policy.log_std[2]: ", 0), 0u) << r.message();
    EXPECT_NE(r.message().find("is outside [-20, 20]"), std::string::npos) << r.message();
  }
  for (float v : {20.0f, -20.0f}) {
    learn::PolicyState p = good;
    for (int j = 0; j < policy::kActDim; ++j) p.set_log_std(j, v);
    StatusOr<policy::Policy> r = policy::Policy::FromProto(p);
    ASSERT_TRUE(r.ok()) << r.message();
    std::vector<double> obs(8 * policy::kObsDim, 0.5), a(8 * policy::kActDim), lp(8);
    random::Rng rng(3);
    r.value().Act(obs.data(), 8, rng, a.data(), lp.data());
    for (double x : a) EXPECT_TRUE(std::isfinite(x)) << v;
    for (double x : lp) EXPECT_TRUE(std::isfinite(x)) << v;
  }
}

// The deterministic action is the network's output clipped to [-1, 1]: an output layer whose
// biases are (3, -2.5, 0.4, -0.7) and whose weights are 0 gives (1, -1, 0.4, -0.7) for any
// observation, twice the same.
TEST(Policy, MeanIsDeterministicAndClipped) {
  learn::PolicyState state = Learner(PaperLearn()).policy().ToProto();
  const policy::MlpShape shape(
      std::vector<int>(state.net().sizes().begin(), state.net().sizes().end()));
  const int last = shape.layers() - 1;
  for (int i = 0; i < shape.sizes()[last + 1] * shape.sizes()[last]; ++i) {
    state.mutable_net()->set_params(shape.weight_offset(last) + i, 0.0f);
  }
  const float bias[policy::kActDim] = {3.0f, -2.5f, 0.4f, -0.7f};
  for (int j = 0; j < policy::kActDim; ++j) {
    state.mutable_net()->set_params(shape.bias_offset(last) + j, bias[j]);
  }
  StatusOr<policy::Policy> loaded = policy::Policy::FromProto(state);
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  policy::Policy policy = std::move(loaded).value();
  std::vector<double> obs(3 * policy::kObsDim), a1(3 * policy::kActDim), a2(3 * policy::kActDim);
  random::Rng rng(4);
  rng.FillNormal(obs.data(), static_cast<int>(obs.size()));
  policy.Mean(obs.data(), 3, a1.data());
  policy.Mean(obs.data(), 3, a2.data());
  EXPECT_EQ(a1, a2);
  const double expected[policy::kActDim] = {1.0, -1.0, 0.4f, -0.7f};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < policy::kActDim; ++j) {
      EXPECT_EQ(a1[i * policy::kActDim + j], expected[j]) << "sample " << i << " action " << j;
    }
  }
}

TEST(Learner, FirstEpochRatioIsOneAgainstTheActingPolicy) {
  // Experience from policy() gives approx KL ~ 0 on the first minibatch (the normaliser changes
  // only after the update).
  config::LearnConfig c = PaperLearn();
  c.set_epochs(1);
  c.set_num_minibatches(1);
  c.set_learning_rate(1e-12);
  Learner learner(c);
  policy::Policy policy = learner.policy();
  SegmentBatch b;
  b.Resize(4, 50);
  random::Rng rng(3);
  rng.FillNormal(b.obs.data(), static_cast<int>(b.obs.size()));
  rng.FillNormal(b.reward.data(), b.rows());
  rng.FillNormal(b.last_obs.data(), static_cast<int>(b.last_obs.size()));
  policy.Act(b.obs.data(), b.rows(), rng, b.actions.data(), b.log_prob.data());
  StatusOr<UpdateStats> u = learner.Update(b);
  ASSERT_TRUE(u.ok()) << u.message();
  EXPECT_LT(u.value().loss.approx_kl, 1e-9);
  EXPECT_EQ(u.value().loss.clip_fraction, 0.0);
  EXPECT_EQ(learner.policy().version(), 1u);
  EXPECT_EQ(learner.normalizer().count(), 200);
}

TEST(Learner, A2cTakesOneStepPerBatchAndPpoEpochsTimesMinibatches) {
  config::LearnConfig c = PaperLearn();
  SegmentBatch b;
  b.Resize(2, 30);
  random::Rng rng(4);
  rng.FillNormal(b.obs.data(), static_cast<int>(b.obs.size()));
  rng.FillNormal(b.actions.data(), static_cast<int>(b.actions.size()));
  rng.FillNormal(b.reward.data(), b.rows());
  c.set_epochs(3);
  c.set_num_minibatches(4);
  Learner ppo(c);
  auto u = ppo.Update(b);
  ASSERT_TRUE(u.ok());
  EXPECT_EQ(u.value().gradient_steps, 12);
  c.set_algorithm(config::ALGORITHM_A2C);
  Learner a2c(c);
  u = a2c.Update(b);
  ASSERT_TRUE(u.ok());
  EXPECT_EQ(u.value().gradient_steps, 1);
  EXPECT_EQ(a2c.adam().steps(), 1);
}

TEST(Learner, ThreadedUpdateMatchesOneThreadUpToRounding) {
  // Splitting each minibatch between threads averages the parts' gradients by size: the update
  // equals the one-thread update up to float rounding, for any count (3 does not divide 61).
  config::LearnConfig c = PaperLearn();
  c.set_epochs(2);
  c.set_num_minibatches(2);
  c.set_learning_rate(1e-3);
  c.set_clip_range(0.2);
  SegmentBatch b;
  b.Resize(2, 61);
  random::Rng rng(11);
  rng.FillNormal(b.obs.data(), static_cast<int>(b.obs.size()));
  rng.FillNormal(b.reward.data(), b.rows());
  rng.FillNormal(b.last_obs.data(), static_cast<int>(b.last_obs.size()));
  Learner one(c);
  policy::Policy acting = one.policy();
  acting.Act(b.obs.data(), b.rows(), rng, b.actions.data(), b.log_prob.data());
  StatusOr<UpdateStats> u1 = one.Update(b);
  ASSERT_TRUE(u1.ok()) << u1.message();
  for (int threads : {2, 3}) {
    c.set_update_threads(threads);
    Learner many(c);
    StatusOr<UpdateStats> u = many.Update(b);
    ASSERT_TRUE(u.ok()) << u.message();
    EXPECT_EQ(u.value().gradient_steps, u1.value().gradient_steps);
    EXPECT_NEAR(u.value().loss.loss, u1.value().loss.loss,
                1e-5 * (1 + std::abs(u1.value().loss.loss)));
    EXPECT_NEAR(u.value().loss.approx_kl, u1.value().loss.approx_kl, 1e-6);
    EXPECT_NEAR(u.value().loss.clip_fraction, u1.value().loss.clip_fraction, 1e-9);
    EXPECT_NEAR(u.value().grad_norm, u1.value().grad_norm, 1e-4 * u1.value().grad_norm);
    double max_diff = 0, max_step = 0;
    Learner fresh(c);  // the parameters before the update (same seed)
    for (size_t i = 0; i < one.params().size(); ++i) {
      max_diff =
          std::max(max_diff, static_cast<double>(std::abs(many.params()[i] - one.params()[i])));
      max_step =
          std::max(max_step, static_cast<double>(std::abs(one.params()[i] - fresh.params()[i])));
    }
    EXPECT_GT(max_step, 1e-4) << "the update must move the parameters";
    EXPECT_LT(max_diff, 1e-3 * max_step) << threads << " threads";
  }
}

TEST(Learner, KlTargetStopsTheEpochsEarly) {
  config::LearnConfig c = PaperLearn();
  c.set_learning_rate(1e-2);
  c.set_epochs(50);
  c.set_num_minibatches(1);
  c.set_target_kl(0.01);
  Learner learner(c);
  SegmentBatch b;
  b.Resize(2, 100);
  random::Rng rng(5);
  rng.FillNormal(b.obs.data(), static_cast<int>(b.obs.size()));
  rng.FillNormal(b.reward.data(), b.rows());
  policy::Policy p = learner.policy();
  p.Act(b.obs.data(), b.rows(), rng, b.actions.data(), b.log_prob.data());
  auto u = learner.Update(b);
  ASSERT_TRUE(u.ok());
  EXPECT_TRUE(u.value().stopped_early);
  EXPECT_LT(u.value().gradient_steps, 50);
  EXPECT_GT(u.value().gradient_steps, 0);
}

TEST(Learner, LearningRateAnnealsLinearly) {
  config::LearnConfig c = PaperLearn();
  c.set_anneal_learning_rate(true);
  c.set_total_iterations(4);
  c.set_learning_rate(1e-3);
  Learner learner(c);
  EXPECT_DOUBLE_EQ(learner.CurrentLearningRate(), 1e-3);
  SegmentBatch b;
  b.Resize(1, 8);
  ASSERT_TRUE(learner.Update(b).ok());
  EXPECT_DOUBLE_EQ(learner.CurrentLearningRate(), 0.75e-3);
}

TEST(Learner, InvalidBatchIsRefused) {
  Learner learner(PaperLearn());
  SegmentBatch b;
  b.Resize(2, 10);
  b.reward.pop_back();
  auto u = learner.Update(b);
  ASSERT_FALSE(u.ok());
  EXPECT_NE(u.message().find("reward"), std::string::npos) << u.message();
  // An empty batch, and one smaller than the configured number of minibatches (4).
  SegmentBatch empty;
  u = learner.Update(empty);
  ASSERT_FALSE(u.ok());
  EXPECT_NE(u.message().find("needs >= 1 segment"), std::string::npos) << u.message();
  SegmentBatch tiny;
  tiny.Resize(1, 3);
  u = learner.Update(tiny);
  ASSERT_FALSE(u.ok());
  EXPECT_NE(u.message().find("batch of 3 rows is smaller than learn.num_minibatches (4)"),
            std::string::npos)
      << u.message();
}

}  // namespace
}  // namespace truav::learner
