// Policy and learner files: exact round trips, an exact resume, and refusal of damaged or
// mismatched files.
#include "learner/checkpoint.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <limits>
#include <vector>

#include "common/config/load.h"
#include "common/policy/policy_file.h"
#include "tests/common/temp_dir.h"
#include "tests/common/test_util.h"
#include "truav/checkpoint.pb.h"

namespace truav::learner {
namespace {

config::LearnConfig SmallLearn() {
  config::LearnConfig l = testing::PaperLearn();
  l.mutable_policy_net()->set_hidden_width(16);
  l.mutable_value_net()->set_hidden_width(24);
  l.set_learning_rate(1e-3);
  l.set_scale_rewards(true);
  return l;
}

SegmentBatch Batch(uint64_t seed) {
  SegmentBatch b;
  b.Resize(3, 40);
  random::Rng rng(seed);
  rng.FillNormal(b.obs.data(), static_cast<int>(b.obs.size()));
  rng.FillNormal(b.actions.data(), static_cast<int>(b.actions.size()));
  rng.FillNormal(b.reward.data(), b.rows());
  rng.FillNormal(b.log_prob.data(), b.rows());
  rng.FillNormal(b.last_obs.data(), static_cast<int>(b.last_obs.size()));
  b.terminated[5] = 1;
  b.truncated[70] = 1;
  rng.FillNormal(b.final_obs.data() + 70 * policy::kObsDim, policy::kObsDim);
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

// A warm start takes the trained policy, normaliser, value network and reward scaler, and starts
// the iteration, Adam and the schedule afresh; another config's learning rate and seed apply.
TEST(Checkpoint, WarmStartKeepsTheNetworksAndStartsTheScheduleAfresh) {
  Learner from = Trained();
  from.set_training_time_s(321.5);
  config::LearnConfig next = SmallLearn();
  next.set_learning_rate(5e-4);
  next.set_seed(99);
  StatusOr<Learner> w = Learner::WarmStart(next, from);
  ASSERT_TRUE(w.ok()) << w.message();
  const Learner& l = w.value();
  EXPECT_EQ(l.params(), from.params());
  EXPECT_EQ(l.normalizer().mean(), from.normalizer().mean());
  EXPECT_EQ(l.normalizer().count(), from.normalizer().count());
  EXPECT_EQ(l.iteration(), 0);
  EXPECT_EQ(l.adam().steps(), 0);
  EXPECT_EQ(l.CurrentLearningRate(), 5e-4);
  EXPECT_EQ(l.training_time_s(), 321.5);
  EXPECT_EQ(l.ToProto().reward_scaler().SerializeAsString(),
            from.ToProto().reward_scaler().SerializeAsString());
  // The policy it broadcasts first acts as the trained one does.
  std::vector<double> obs(policy::kObsDim, 0.3), a(policy::kActDim), b(policy::kActDim);
  policy::Policy pa = from.policy(), pb = l.policy();
  pa.Mean(obs.data(), 1, a.data());
  pb.Mean(obs.data(), 1, b.data());
  EXPECT_EQ(a, b);
  EXPECT_EQ(l.policy().version(), 0u);
  // A fresh learner of the same config is not the warm start.
  EXPECT_NE(Learner(next).params(), l.params());
  // Without reward scaling in the new config the scaler starts afresh.
  config::LearnConfig unscaled = next;
  unscaled.set_scale_rewards(false);
  StatusOr<Learner> u = Learner::WarmStart(unscaled, from);
  ASSERT_TRUE(u.ok()) << u.message();
  EXPECT_EQ(u.value().ToProto().reward_scaler().SerializeAsString(),
            Learner(unscaled).ToProto().reward_scaler().SerializeAsString());
}

TEST(Checkpoint, WarmStartIntoOtherNetworksIsRefusedNamingBoth) {
  const Learner from = Trained();
  config::LearnConfig wider = SmallLearn();
  wider.mutable_policy_net()->set_hidden_width(32);
  StatusOr<Learner> w = Learner::WarmStart(wider, from);
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(w.message().find("policy 2x16"), std::string::npos) << w.message();
  EXPECT_NE(w.message().find("policy 2x32"), std::string::npos) << w.message();
  config::LearnConfig clipped = SmallLearn();
  clipped.set_observation_clip(5);
  StatusOr<Learner> c = Learner::WarmStart(clipped, from);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.message().find("observation_clip 10) differs from the config's (true, 5)"),
            std::string::npos)
      << c.message();
}

// The run's training time travels with the learner; a state written before the field existed
// reads as 0, and a negative or non-finite time is refused.
TEST(Checkpoint, TrainingTimeIsKeptOldStatesReadZeroBadOnesAreRefused) {
  Learner a = Trained();
  a.set_training_time_s(1234.5);
  StatusOr<Learner> b = DecodeLearner(EncodeLearner(a), "mem");
  ASSERT_TRUE(b.ok()) << b.message();
  EXPECT_EQ(b.value().training_time_s(), 1234.5);
  learn::LearnerState old = a.ToProto();
  old.clear_training_time_s();  // what a learner without the field wrote
  StatusOr<Learner> c =
      DecodeLearner(policy::WrapPayload(policy::kLearnerKind, old.SerializeAsString()), "old");
  ASSERT_TRUE(c.ok()) << c.message();
  EXPECT_EQ(c.value().training_time_s(), 0.0);
  EXPECT_EQ(c.value().iteration(), a.iteration());
  for (double bad : {-1.0, std::numeric_limits<double>::infinity()}) {
    learn::LearnerState s = a.ToProto();
    s.set_training_time_s(bad);
    StatusOr<Learner> d =
        DecodeLearner(policy::WrapPayload(policy::kLearnerKind, s.SerializeAsString()), "bad");
    ASSERT_FALSE(d.ok()) << bad;
    EXPECT_NE(d.message().find("learner.training_time_s"), std::string::npos) << d.message();
  }
}

TEST(Checkpoint, PolicyFileRoundTripIsExact) {
  const Learner a = Trained();
  const ::truav::testing::TempDir tmp("checkpoint");
  const std::string path = tmp / "policy.pb";
  ASSERT_TRUE(policy::SavePolicy(a.policy(), path).ok());
  StatusOr<policy::Policy> p = policy::LoadPolicy(path);
  ASSERT_TRUE(p.ok()) << p.message();
  EXPECT_EQ(p.value().params(), a.policy().params());
  EXPECT_EQ(p.value().log_std(), a.policy().log_std());
  EXPECT_EQ(p.value().normalizer().var(), a.policy().normalizer().var());
  EXPECT_EQ(p.value().version(), 2u);
  // The saved normaliser is the one acting: same deterministic actions.
  std::vector<double> obs(policy::kObsDim, 0.7), x(policy::kActDim), y(policy::kActDim);
  policy::Policy original = a.policy();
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
  const std::string bytes = policy::EncodePolicy(Trained().policy());
  for (size_t n : {size_t{0}, size_t{3}, bytes.size() / 2, bytes.size() - 1}) {
    StatusOr<policy::Policy> p = policy::DecodePolicy(bytes.substr(0, n), "p");
    EXPECT_FALSE(p.ok()) << n;
  }
}

TEST(Checkpoint, WrongKindIsRefused) {
  StatusOr<Learner> l = DecodeLearner(policy::EncodePolicy(Trained().policy()), "p");
  ASSERT_FALSE(l.ok());
  EXPECT_NE(l.message().find("expected 'truav.learner'"), std::string::npos) << l.message();
}

TEST(Checkpoint, PolicyForOtherDimensionsIsRefused) {
  learn::PolicyState s = Trained().policy().ToProto();
  s.set_obs_dim(13);
  StatusOr<policy::Policy> p = policy::Policy::FromProto(s);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.message().find("13 observations"), std::string::npos) << p.message();
  s = Trained().policy().ToProto();
  s.mutable_net()->mutable_params()->RemoveLast();
  p = policy::Policy::FromProto(s);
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

namespace truav::learner {
namespace {

// Every check of a learner checkpoint's contents, from one table: each row damages one field
// of a valid state and names what the refusal must say.
struct Damage {
  const char* what;
  std::function<void(learn::LearnerState&)> apply;
  const char* message;
};

TEST(Checkpoint, EveryKindOfDamagedStateIsRefusedNamingTheField) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const double dnan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Damage> table = {
      {"config out of range", [](auto& s) { s.mutable_config()->set_gamma(2); }, "learn.gamma"},
      {"policy obs_dim", [](auto& s) { s.mutable_policy()->set_obs_dim(11); }, "11 observations"},
      {"policy net input size",
       [](auto& s) { s.mutable_policy()->mutable_net()->set_sizes(0, 13); }, "do not go from 12"},
      {"policy net one size only",
       [](auto& s) {
         s.mutable_policy()->mutable_net()->clear_sizes();
         s.mutable_policy()->mutable_net()->add_sizes(12);
       },
       "network sizes [12]"},
      {"policy layer size", [](auto& s) { s.mutable_policy()->mutable_net()->set_sizes(1, 0); },
       "layer size out of range"},
      {"policy parameter NaN",
       [nan](auto& s) { s.mutable_policy()->mutable_net()->set_params(3, nan); },
       "non-finite parameter"},
      {"policy shape not the config's",
       [](auto& s) { s.mutable_config()->mutable_policy_net()->set_hidden_width(17); },
       "does not match learner.config.policy_net"},
      {"log_std count", [](auto& s) { s.mutable_policy()->add_log_std(0); },
       "5 values, expected 4"},
      {"log_std NaN", [nan](auto& s) { s.mutable_policy()->set_log_std(1, nan); },
       "log_std[1]: non-finite"},
      {"log_std beyond the bound", [](auto& s) { s.mutable_policy()->set_log_std(1, 89); },
       "log_std[1]: 89 is outside [-20, 20]"},
      {"normaliser size",
       [](auto& s) { s.mutable_policy()->mutable_normalizer()->mutable_mean()->RemoveLast(); },
       "11 means and 12 variances"},
      {"normaliser count", [](auto& s) { s.mutable_policy()->mutable_normalizer()->set_count(-1); },
       "count must be finite"},
      {"normaliser clip", [](auto& s) { s.mutable_policy()->mutable_normalizer()->set_clip(0); },
       "clip > 0"},
      {"normaliser variance",
       [](auto& s) { s.mutable_policy()->mutable_normalizer()->set_var(2, -1); }, "component 2"},
      {"normaliser mean NaN",
       [dnan](auto& s) { s.mutable_policy()->mutable_normalizer()->set_mean(0, dnan); },
       "component 0"},
      {"value net output",
       [](auto& s) {
         auto* n = s.mutable_value_net();
         n->set_sizes(n->sizes_size() - 1, 2);
       },
       "learner.value_net: network sizes"},
      {"value net parameter NaN", [nan](auto& s) { s.mutable_value_net()->set_params(0, nan); },
       "non-finite parameter"},
      {"adam second moment", [](auto& s) { s.set_adam_v(4, -1); }, "second moments >= 0"},
      {"adam moment NaN", [nan](auto& s) { s.set_adam_m(4, nan); }, "moments must be finite"},
      {"adam steps", [](auto& s) { s.set_adam_steps(-3); }, "must be >= 0"},
      {"iteration", [](auto& s) { s.set_iteration(-1); }, "must be >= 0"},
      {"rng words", [](auto& s) { s.mutable_rng_state()->RemoveLast(); }, "4 words"},
      {"rng all zero",
       [](auto& s) {
         for (int i = 0; i < 4; ++i) s.set_rng_state(i, 0);
       },
       "not all zero"},
      {"reward scaler variance", [](auto& s) { s.mutable_reward_scaler()->set_var(-1); },
       "reward_scaler: statistics"},
      {"reward scaler return NaN",
       [dnan](auto& s) { s.mutable_reward_scaler()->add_running_return(dnan); },
       "non-finite return"},
  };
  const learn::LearnerState good = Trained().ToProto();
  ASSERT_TRUE(Learner::FromProto(good).ok());
  for (const Damage& d : table) {
    learn::LearnerState s = good;
    d.apply(s);
    StatusOr<Learner> l = Learner::FromProto(s);
    ASSERT_FALSE(l.ok()) << d.what;
    EXPECT_NE(l.message().find(d.message), std::string::npos) << d.what << ": " << l.message();
  }
}

TEST(Checkpoint, ANewerFormatVersionIsRefusedNamingBoth) {
  learn::Envelope e;
  ASSERT_TRUE(e.ParseFromString(policy::EncodePolicy(Trained().policy())));
  EXPECT_EQ(e.format_version(), policy::kPolicyFormatVersion);
  e.set_format_version(policy::kPolicyFormatVersion + 1);
  StatusOr<policy::Policy> p = policy::DecodePolicy(e.SerializeAsString(), "future.pb");
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(p.message().find("future.pb: a policy file of format version " +
                             std::to_string(policy::kPolicyFormatVersion + 1) +
                             ", newer than this build reads (versions 1 to " +
                             std::to_string(policy::kPolicyFormatVersion) + ")"),
            std::string::npos)
      << p.message();
  // No version at all is damage, not a version.
  e.set_format_version(0);
  p = policy::DecodePolicy(e.SerializeAsString(), "none.pb");
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.code(), StatusCode::kCorruption);
  EXPECT_NE(p.message().find("none.pb: a policy file without a format version"), std::string::npos)
      << p.message();
  // A payload that is not a policy, in a sound envelope.
  p = policy::DecodePolicy(policy::WrapPayload(policy::kPolicyKind, "\xff\xff\xff"), "garbled.pb");
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.message().find("garbled.pb: bad policy payload"), std::string::npos) << p.message();
}

}  // namespace
}  // namespace truav::learner

namespace truav::learner {
namespace {

// Found by fuzzing (tests/fuzz/corpus/fuzz_checkpoint/regression_*): policy files whose every
// value is finite but whose actions are not. They are refused at load, naming why.
TEST(Checkpoint, APolicyThatCouldActNonFinitelyIsRefused) {
  auto policy = [](int width, int layers, float weight) {
    const policy::MlpShape shape =
        policy::MlpShape::Make(policy::kObsDim, width, layers, policy::kActDim);
    policy::ObsNormalizer norm(policy::kObsDim, true, 10.0);
    return policy::Policy(shape,
                          std::vector<float>(static_cast<size_t>(shape.num_params()), weight),
                          std::vector<float>(policy::kActDim, 0.0f), norm, 1);
  };
  ASSERT_TRUE(policy::Policy::FromProto(policy(64, 4, 0.1f).ToProto()).ok());
  // Weights of 1e5 through four layers of 64 can overflow float from clipped inputs.
  StatusOr<policy::Policy> p = policy::Policy::FromProto(policy(64, 4, 1e5f).ToProto());
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.message().find("outputs can overflow"), std::string::npos) << p.message();
  // A weight beyond any trained network's.
  learn::PolicyState s = policy(8, 1, 0.1f).ToProto();
  s.mutable_net()->set_params(5, 3e7f);
  p = policy::Policy::FromProto(s);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.message().find("beyond +-1e6"), std::string::npos) << p.message();
  // Statistics finite in double that float cannot hold.
  s = policy(8, 1, 0.1f).ToProto();
  s.mutable_normalizer()->set_mean(3, 1e300);
  p = policy::Policy::FromProto(s);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.message().find("component 3: mean or variance beyond float range"), std::string::npos)
      << p.message();
  s = policy(8, 1, 0.1f).ToProto();
  s.mutable_normalizer()->set_var(4, 1e300);
  p = policy::Policy::FromProto(s);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.message().find("component 4"), std::string::npos) << p.message();
  s = policy(8, 1, 0.1f).ToProto();
  s.mutable_normalizer()->set_clip(1e7);
  p = policy::Policy::FromProto(s);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.message().find("clip"), std::string::npos) << p.message();
  // Layers beyond the config's limit (which also keeps the parameter count from overflowing).
  s = policy(8, 1, 0.1f).ToProto();
  s.mutable_net()->set_sizes(1, 5000);
  p = policy::Policy::FromProto(s);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.message().find("layer size out of range [1, 4096]"), std::string::npos)
      << p.message();
}

}  // namespace
}  // namespace truav::learner
