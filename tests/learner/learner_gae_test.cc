// How the learner feeds GAE: which value bootstraps a truncated step (the value of its final
// observation), which closes a segment (the value of the observation after it, unless its last
// step ended an episode), that a crash bootstraps nothing, and the advantage normalisation, on a
// hand segment through a value network that reads V(s) = max(y, 0) + 0.25 off the observation.
// The learner's first gradient step reports the losses of the data it prepared, before any
// parameter moved: L_V = mean(0.5 A^2) (V - R = -A) and, with ratios r_k set through the
// behaviour log-probabilities, L_pi = -mean(r_k A_k).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "learner/learner.h"
#include "tests/common/test_util.h"

namespace truav::learner {
namespace {

constexpr double kBias = 0.25;  // the value network's output bias

// gamma = lambda = 0.5, one epoch of one minibatch, no observation normalisation or reward
// scaling; the policy's mean is 0 everywhere and the value network is max(y, 0) + kBias.
Learner HandLearner(bool normalize_advantage) {
  config::LearnConfig c = testing::PaperLearn();
  c.set_gamma(0.5);
  c.set_gae_lambda(0.5);
  c.set_epochs(1);
  c.set_num_minibatches(1);
  c.set_normalize_observations(false);
  c.set_scale_rewards(false);
  c.set_normalize_advantage(normalize_advantage);
  learn::LearnerState s = Learner(c).ToProto();
  for (float& w : *s.mutable_policy()->mutable_net()->mutable_params()) w = 0;
  learn::Mlp* v = s.mutable_value_net();
  const policy::MlpShape shape(std::vector<int>(v->sizes().begin(), v->sizes().end()));
  for (float& w : *v->mutable_params()) w = 0;
  // y (observation component 0) through unit weights of the first unit of each ReLU layer.
  for (int l = 0; l < shape.layers(); ++l) v->set_params(shape.weight_offset(l), 1.0f);
  v->set_params(shape.bias_offset(shape.layers() - 1), static_cast<float>(kBias));
  StatusOr<Learner> l = Learner::FromProto(s);
  if (!l.ok()) {
    ADD_FAILURE() << l.message();
    return Learner(c);
  }
  return std::move(l).value();
}

// Two segments of three steps; y of each observation, in segment-major order.
//   segment 0: y = 1, 0.5, -1 (V = 1.25, 0.75, 0.25), rewards 1, 2, 3; step 1 reaches the time
//     limit with a final observation y = 2 (V = 2.25); after the segment y = 3 (V = 3.25).
//   segment 1: y = 0, 2, 0.5 (V = 0.25, 2.25, 0.75), rewards -1, 0.5, 1; step 0 crashes, step 2
//     reaches the time limit with y = 1.5 (V = 1.75); after the segment y = 5 (V = 5.25, unused).
// GAE by hand, A_t = delta_t + 0.25 (1 - done_t) A_{t+1}:
//   A_0,2 = 3 + 0.5 * 3.25 - 0.25 = 4.375            (closed by the observation after it)
//   A_0,1 = 2 + 0.5 * 2.25 - 0.75 = 2.375            (truncated: its final observation)
//   A_0,0 = 1 + 0.5 * 0.75 - 1.25 + 0.25 * 2.375 = 0.71875
//   A_1,2 = 1 + 0.5 * 1.75 - 0.75 = 1.125            (truncated, not the observation after)
//   A_1,1 = 0.5 + 0.5 * 0.75 - 2.25 + 0.25 * 1.125 = -1.09375
//   A_1,0 = -1 - 0.25 = -1.25                        (crashed: no future)
// Ratios r = 0.92, 0.96, 1, 1.04, 1.08, 1 (inside the clip range 0.1).
SegmentBatch HandBatch(const Learner& learner) {
  SegmentBatch b;
  b.Resize(2, 3);
  const double y[6] = {1, 0.5, -1, 0, 2, 0.5};
  const double ratio[6] = {0.92, 0.96, 1.0, 1.04, 1.08, 1.0};
  b.reward = {1, 2, 3, -1, 0.5, 1};
  b.terminated = {0, 0, 0, 1, 0, 0};
  b.truncated = {0, 1, 0, 0, 0, 1};
  for (int k = 0; k < 6; ++k) b.obs[k * policy::kObsDim] = y[k];
  b.final_obs[1 * policy::kObsDim] = 2.0;
  b.final_obs[5 * policy::kObsDim] = 1.5;
  b.last_obs[0 * policy::kObsDim] = 3.0;
  b.last_obs[1 * policy::kObsDim] = 5.0;
  // Actions 0: the behaviour log-density is the policy's minus log r.
  policy::Policy behaviour = learner.policy();
  behaviour.LogProb(b.obs.data(), 6, b.actions.data(), b.log_prob.data());
  for (int k = 0; k < 6; ++k) b.log_prob[k] -= std::log(ratio[k]);
  return b;
}

TEST(LearnerGae, TheHandSegmentsValuesAreTheNetworksBias) {
  Learner learner = HandLearner(false);
  const double y[4] = {-1, 0, 0.5, 3};
  std::vector<double> obs(4 * policy::kObsDim, 0.7);  // other components do not matter
  for (int k = 0; k < 4; ++k) obs[k * policy::kObsDim] = y[k];
  double v[4];
  learner.Values(obs.data(), 4, v);
  EXPECT_DOUBLE_EQ(v[0], 0.25);
  EXPECT_DOUBLE_EQ(v[1], 0.25);
  EXPECT_DOUBLE_EQ(v[2], 0.75);
  EXPECT_DOUBLE_EQ(v[3], 3.25);
}

// L_V = mean(0.5 A^2) = 2.4435, L_pi = -mean(r A) = -0.99333, value mean 5.5 / 6, and the
// explained variance 1 - Var(A) / Var(A + V) = -0.27623.
TEST(LearnerGae, BootstrapsTruncatedStepsFromTheirFinalObservationAndSegmentsFromTheNext) {
  Learner learner = HandLearner(false);
  const SegmentBatch b = HandBatch(learner);
  StatusOr<UpdateStats> u = learner.Update(b);
  ASSERT_TRUE(u.ok()) << u.message();
  EXPECT_EQ(u.value().gradient_steps, 1);
  EXPECT_NEAR(u.value().loss.value_loss, 2.4435221354166665, 1e-6);
  EXPECT_NEAR(u.value().loss.policy_loss, -0.9933333333333333, 2e-5);
  EXPECT_NEAR(u.value().value_mean, 5.5 / 6, 1e-7);
  EXPECT_NEAR(u.value().explained_variance, -0.2762338371881261, 1e-6);
}

// With normalisation the policy sees (A - mean) / (sd + 1e-8), sd over the minibatch with n - 1:
// L_pi = -mean(r (A - mean) / sd) = 0.022628 (with n it would be 0.024788, unnormalised
// -0.99333); the value target stays the unnormalised A + V.
TEST(LearnerGae, NormalisesTheAdvantagesOverTheMinibatchForThePolicyOnly) {
  Learner learner = HandLearner(true);
  const SegmentBatch b = HandBatch(learner);
  StatusOr<UpdateStats> u = learner.Update(b);
  ASSERT_TRUE(u.ok()) << u.message();
  EXPECT_NEAR(u.value().loss.policy_loss, 0.02262827791304506, 2e-5);
  EXPECT_NEAR(u.value().loss.value_loss, 2.4435221354166665, 1e-6);
}

}  // namespace
}  // namespace truav::learner
