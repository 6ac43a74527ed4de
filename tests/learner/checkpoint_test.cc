// Policy and learner files: exact round trips, an exact resume, and refusal of damaged or
// mismatched files.
#include <gtest/gtest.h>

#include <filesystem>

#include "common/config/load.h"
#include "learner/checkpoint.h"
#include "tests/common/temp_dir.h"

namespace truav::learner {
namespace {

config::LearnConfig SmallLearn() {
  auto c = config::LoadRunConfig("configs/paper.pbtxt", {"learn"});
  EXPECT_TRUE(c.ok()) << c.message();
  config::LearnConfig l = c.value().learn();
  l.mutable_policy_net()->set_hidden_width(16);
  l.mutable_value_net()->set_hidden_width(24);
  l.set_learning_rate(1e-3);
  l.set_scale_rewards(true);
  return l;
}

SegmentBatch Batch(uint64_t seed) {
  SegmentBatch b;
  b.Resize(3, 40);
  Rng rng(seed);
  rng.FillNormal(b.obs.data(), static_cast<int>(b.obs.size()));
  rng.FillNormal(b.actions.data(), static_cast<int>(b.actions.size()));
  rng.FillNormal(b.reward.data(), b.rows());
  rng.FillNormal(b.log_prob.data(), b.rows());
  rng.FillNormal(b.last_obs.data(), static_cast<int>(b.last_obs.size()));
  b.terminated[5] = 1;
  b.truncated[70] = 1;
  rng.FillNormal(b.final_obs.data() + 70 * kObsDim, kObsDim);
  return b;
}

// A learner that has taken two updates (so moments, normaliser, scaler and RNG are not initial).
Learner Trained() {
  Learner l(SmallLearn());
  EXPECT_TRUE(l.Update(Batch(1)).ok());
  EXPECT_TRUE(l.Update(Batch(2)).ok());
  return l;
}

TEST(Checkpoint, LearnerRoundTripIsExact) {
  const Learner a = Trained();
  const std::string bytes = EncodeLearner(a);
  StatusOr<Learner> b = DecodeLearner(bytes, "mem");
  ASSERT_TRUE(b.ok()) << b.message();
  EXPECT_EQ(EncodeLearner(b.value()), bytes);
  EXPECT_EQ(b.value().params(), a.params());
  EXPECT_EQ(b.value().adam().m(), a.adam().m());
  EXPECT_EQ(b.value().adam().v(), a.adam().v());
  EXPECT_EQ(b.value().adam().steps(), a.adam().steps());
  EXPECT_EQ(b.value().rng().state(), a.rng().state());
  EXPECT_EQ(b.value().iteration(), 2);
  EXPECT_EQ(b.value().normalizer().mean(), a.normalizer().mean());
}

// A learning rate far too high makes the first update non-finite: the update is refused and the
// learner keeps its state exactly, so what it broadcasts or checkpoints stays loadable.
TEST(Checkpoint, NonFiniteUpdateIsRefusedAndTheStateKept) {
  config::LearnConfig c = SmallLearn();
  c.set_learning_rate(1e30);
  Learner l(c);
  const std::string before = EncodeLearner(l);
  StatusOr<UpdateStats> u = l.Update(Batch(3));
  ASSERT_FALSE(u.ok());
  EXPECT_NE(u.message().find("non-finite"), std::string::npos) << u.message();
  EXPECT_NE(u.message().find("iteration 1"), std::string::npos) << u.message();
  EXPECT_EQ(l.iteration(), 0);
  EXPECT_EQ(EncodeLearner(l), before);
  StatusOr<Learner> reloaded = DecodeLearner(EncodeLearner(l), "mem");
  EXPECT_TRUE(reloaded.ok()) << reloaded.message();
}

TEST(Checkpoint, ResumedLearnerContinuesExactly) {
  Learner a = Trained();
  StatusOr<Learner> b = DecodeLearner(EncodeLearner(a), "mem");
  ASSERT_TRUE(b.ok());
  ASSERT_TRUE(a.Update(Batch(3)).ok());
  ASSERT_TRUE(b.value().Update(Batch(3)).ok());
  EXPECT_EQ(a.params(), b.value().params());
  EXPECT_EQ(EncodeLearner(a), EncodeLearner(b.value()));
}

TEST(Checkpoint, PolicyFileRoundTripIsExact) {
  const Learner a = Trained();
  const ::truav::testing::TempDir tmp("checkpoint");
  const std::string path = tmp / "policy.pb";
  ASSERT_TRUE(SavePolicy(a.policy(), path).ok());
  StatusOr<Policy> p = LoadPolicy(path);
  ASSERT_TRUE(p.ok()) << p.message();
  EXPECT_EQ(p.value().params(), a.policy().params());
  EXPECT_EQ(p.value().log_std(), a.policy().log_std());
  EXPECT_EQ(p.value().normalizer().var(), a.policy().normalizer().var());
  EXPECT_EQ(p.value().version(), 2u);
  // The saved normaliser is the one acting: same deterministic actions.
  std::vector<double> obs(kObsDim, 0.7), x(kActDim), y(kActDim);
  Policy original = a.policy();
  original.Mean(obs.data(), 1, x.data());
  p.value().Mean(obs.data(), 1, y.data());
  EXPECT_EQ(x, y);
}

TEST(Checkpoint, FlippedByteIsRefused) {
  std::string bytes = EncodeLearner(Trained());
  bytes[bytes.size() / 2] ^= 0x10;
  StatusOr<Learner> l = DecodeLearner(bytes, "x.ckpt");
  ASSERT_FALSE(l.ok());
  EXPECT_EQ(l.message().rfind("x.ckpt: ", 0), 0u) << l.message();
}

TEST(Checkpoint, TruncatedFileIsRefused) {
  const std::string bytes = EncodePolicy(Trained().policy());
  for (size_t n : {size_t{0}, size_t{3}, bytes.size() / 2, bytes.size() - 1}) {
    StatusOr<Policy> p = DecodePolicy(bytes.substr(0, n), "p");
    EXPECT_FALSE(p.ok()) << n;
  }
}

TEST(Checkpoint, WrongKindIsRefused) {
  StatusOr<Learner> l = DecodeLearner(EncodePolicy(Trained().policy()), "p");
  ASSERT_FALSE(l.ok());
  EXPECT_NE(l.message().find("expected 'truav.learner'"), std::string::npos) << l.message();
}

TEST(Checkpoint, PolicyForOtherDimensionsIsRefused) {
  learn::PolicyState s = Trained().policy().ToProto();
  s.set_obs_dim(13);
  StatusOr<Policy> p = Policy::FromProto(s);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.message().find("13 observations"), std::string::npos) << p.message();
  s = Trained().policy().ToProto();
  s.mutable_net()->mutable_params()->RemoveLast();
  p = Policy::FromProto(s);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.message().find("parameters"), std::string::npos) << p.message();
}

TEST(Checkpoint, NetworksNotMatchingTheirConfigAreRefused) {
  learn::LearnerState s = Trained().ToProto();
  s.mutable_config()->mutable_value_net()->set_hidden_width(32);
  StatusOr<Learner> l = Learner::FromProto(s);
  ASSERT_FALSE(l.ok());
  EXPECT_NE(l.message().find("value_net"), std::string::npos) << l.message();
  s = Trained().ToProto();
  s.mutable_adam_m()->RemoveLast();
  l = Learner::FromProto(s);
  ASSERT_FALSE(l.ok());
  EXPECT_NE(l.message().find("adam"), std::string::npos) << l.message();
}

TEST(Checkpoint, LoadingIntoAnotherArchitectureIsRefused) {
  const ::truav::testing::TempDir tmp("checkpoint");
  const std::string path = tmp / "learner.pb";
  ASSERT_TRUE(SaveLearner(Trained(), path).ok());
  config::LearnConfig other = SmallLearn();
  other.mutable_policy_net()->set_hidden_width(128);
  StatusOr<Learner> l = LoadLearner(path, &other);
  ASSERT_FALSE(l.ok());
  EXPECT_NE(l.message().find("do not match"), std::string::npos) << l.message();
  const config::LearnConfig same = SmallLearn();
  EXPECT_TRUE(LoadLearner(path, &same).ok());
  std::filesystem::remove(path);
  EXPECT_FALSE(LoadLearner(path).ok());
}

}  // namespace
}  // namespace truav::learner
