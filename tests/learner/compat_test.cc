// Files of an older format version, read by today's build: the run directory that truav-launch
// wrote with format version 1 (tests/data/compat/v1, its README says how). Its checkpoint loads,
// its config gets the defaults of the fields added since, its policy acts as the file holds and
// as it did in the build that wrote it, and the run resumes from it. A newer version is refused.
// Also the field that config format 2 added, learn.final_learning_rate_fraction.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/config/load.h"
#include "common/policy/policy_file.h"
#include "common/sim/params.h"
#include "learner/checkpoint.h"
#include "learner/env_source.h"
#include "learner/learner_process.h"
#include "learner/train.h"
#include "tests/common/later_defaults.h"
#include "tests/common/temp_dir.h"
#include "truav/checkpoint.pb.h"

namespace truav::learner {
namespace {

namespace fs = std::filesystem;

const std::string kV1 = "tests/data/compat/v1/";
const std::string kV1Checkpoint = kV1 + "run/checkpoint.bin";
const std::string kV1Config = kV1 + "run/config.pbtxt";

std::string Bytes(const std::string& path) {
  StatusOr<std::string> b = policy::ReadFileBytes(path);
  EXPECT_TRUE(b.ok()) << b.message();
  return b.ok() ? b.value() : "";
}

learn::Envelope EnvelopeOf(const std::string& bytes) {
  learn::Envelope e;
  EXPECT_TRUE(e.ParseFromString(bytes));
  return e;
}

// The LearnerState as the file holds it, read without the learner.
learn::LearnerState StoredState() {
  learn::LearnerState s;
  EXPECT_TRUE(s.ParseFromString(EnvelopeOf(Bytes(kV1Checkpoint)).payload()));
  return s;
}

TEST(CompatV1, TheKeptCheckpointIsOfVersion1AndLoadsWithTheDefaultsOfLaterFields) {
  const learn::Envelope e = EnvelopeOf(Bytes(kV1Checkpoint));
  ASSERT_EQ(e.kind(), policy::kLearnerKind);
  ASSERT_EQ(e.format_version(), 1u);
  const learn::LearnerState stored = StoredState();
  ASSERT_FALSE(stored.config().has_final_learning_rate_fraction());

  StatusOr<Learner> l = LoadLearner(kV1Checkpoint);
  ASSERT_TRUE(l.ok()) << l.message();
  EXPECT_EQ(l.value().iteration(), 6);
  EXPECT_EQ(l.value().training_time_s(), 0.0);  // not recorded in version 1
  EXPECT_TRUE(l.value().config().has_final_learning_rate_fraction());
  EXPECT_EQ(l.value().config().final_learning_rate_fraction(), 0.0);
  // Everything else is the file's, to the bit: the state written back is the stored one with the
  // default added.
  learn::LearnerState expected = stored;
  testing::SetLaterLearnDefaults(expected.mutable_config());
  EXPECT_EQ(l.value().ToProto().SerializeAsString(), expected.SerializeAsString());
  // The schedule is the one the file was trained with: annealed to 0 at total_iterations.
  const config::LearnConfig& c = l.value().config();
  ASSERT_TRUE(c.anneal_learning_rate());
  EXPECT_EQ(l.value().CurrentLearningRate(),
            c.learning_rate() * std::max(0.0, 1.0 - 6.0 / c.total_iterations()));
}

// Observations and the actions recorded with them (checkpoint_actions.txt).
struct Recorded {
  std::vector<double> obs, actions;
};
std::vector<Recorded> RecordedActions() {
  std::vector<Recorded> out;
  std::ifstream in(kV1 + "checkpoint_actions.txt");
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const size_t bar = line.find('|');
    EXPECT_NE(bar, std::string::npos) << line;
    Recorded r;
    std::istringstream o(line.substr(0, bar)), a(line.substr(bar + 1));
    for (double x; o >> x;) r.obs.push_back(x);
    for (double x; a >> x;) r.actions.push_back(x);
    EXPECT_EQ(r.obs.size(), static_cast<size_t>(policy::kObsDim)) << line;
    EXPECT_EQ(r.actions.size(), static_cast<size_t>(policy::kActDim)) << line;
    out.push_back(r);
  }
  return out;
}

// The loaded learner's policy is the policy the file holds: the same actions, to the bit, as the
// stored PolicyState read on its own and as LoadAnyPolicy gives; and the actions the build that
// wrote the file computed (to float rounding, which may differ between builds).
TEST(CompatV1, TheCheckpointsPolicyActsAsTheFileHoldsAndAsItDid) {
  StatusOr<Learner> l = LoadLearner(kV1Checkpoint);
  ASSERT_TRUE(l.ok()) << l.message();
  policy::Policy loaded = l.value().policy();
  StatusOr<policy::Policy> stored = policy::Policy::FromProto(StoredState().policy());
  ASSERT_TRUE(stored.ok()) << stored.message();
  StatusOr<policy::Policy> any = policy::LoadAnyPolicy(kV1Checkpoint);
  ASSERT_TRUE(any.ok()) << any.message();
  EXPECT_EQ(loaded.params(), stored.value().params());
  EXPECT_EQ(loaded.log_std(), stored.value().log_std());
  const std::vector<Recorded> recorded = RecordedActions();
  ASSERT_EQ(recorded.size(), 6u);
  for (const Recorded& r : recorded) {
    std::vector<double> a(policy::kActDim), b(policy::kActDim), c(policy::kActDim);
    loaded.Mean(r.obs.data(), 1, a.data());
    stored.value().Mean(r.obs.data(), 1, b.data());
    any.value().Mean(r.obs.data(), 1, c.data());
    EXPECT_EQ(a, b);
    EXPECT_EQ(a, c);
    for (int j = 0; j < policy::kActDim; ++j) EXPECT_NEAR(a[j], r.actions[j], 1e-6) << j;
  }
  // Not all the same action: the comparison above can tell policies apart.
  EXPECT_NE(recorded[0].actions, recorded[1].actions);
}

// As truav-launch --resume does: the run's own config.pbtxt (version 1) and checkpoint open for
// resuming (the learner's --check), one more iteration on the run's task succeeds, and the
// checkpoint saved then is of today's version and loads back to the same learner.
TEST(CompatV1, TheKeptRunResumes) {
  const ::truav::testing::TempDir tmp("compat_v1");
  fs::copy_file(kV1Checkpoint, tmp / "checkpoint.bin");
  StatusOr<config::RunConfig> config = config::LoadRunConfig(kV1Config, {"sim", "learn", "dist"});
  ASSERT_TRUE(config.ok()) << config.message();
  StatusOr<Learner> l = OpenLearner(config.value(), tmp.dir().string(), /*resume=*/true);
  ASSERT_TRUE(l.ok()) << l.message();
  EXPECT_EQ(l.value().config().SerializeAsString(), config.value().learn().SerializeAsString());

  const config::LearnConfig& c = config.value().learn();
  EnvSource source(sim::MakeParams(config.value().sim()), c.num_envs(), c.steps_per_rollout(), 3,
                   4);
  TrainOptions o;
  o.run_dir = tmp.dir().string();
  o.max_iterations = 7;  // one more
  int reports = 0;
  const std::atomic<bool> stop{false};
  const Status trained = Train(source, l.value(), o, stop, [&](const dds::LearnerMetrics& m) {
    EXPECT_EQ(m.iteration, 7u);
    EXPECT_GT(m.learning_rate, 0);
    ++reports;
  });
  ASSERT_TRUE(trained.ok()) << trained.message();
  EXPECT_EQ(reports, 1);
  EXPECT_EQ(l.value().iteration(), 7);
  EXPECT_NE(l.value().params(), LoadLearner(kV1Checkpoint).value().params());

  const std::string path = CheckpointPath(tmp.dir().string());
  ASSERT_TRUE(SaveLearner(l.value(), path).ok());
  const learn::Envelope e = EnvelopeOf(Bytes(path));
  EXPECT_EQ(e.format_version(), policy::kLearnerFormatVersion);
  StatusOr<Learner> again = LoadLearner(path, &c);
  ASSERT_TRUE(again.ok()) << again.message();
  EXPECT_EQ(again.value().iteration(), 7);
  EXPECT_EQ(EncodeLearner(again.value()), EncodeLearner(l.value()));
}

// A checkpoint of a version this build does not know is refused as a whole, naming both
// versions, by every reader of learner checkpoints.
TEST(CompatV1, ANewerCheckpointVersionIsRefusedNamingBoth) {
  learn::Envelope e = EnvelopeOf(Bytes(kV1Checkpoint));
  e.set_format_version(policy::kLearnerFormatVersion + 1);
  const ::truav::testing::TempDir tmp("compat_future");
  const std::string path = tmp / "future.bin";
  std::ofstream(path, std::ios::binary) << e.SerializeAsString();
  const std::string expected = path + ": a learner checkpoint of format version " +
                               std::to_string(policy::kLearnerFormatVersion + 1) +
                               ", newer than this build reads (versions 1 to " +
                               std::to_string(policy::kLearnerFormatVersion) + ")";
  StatusOr<Learner> l = LoadLearner(path);
  ASSERT_FALSE(l.ok());
  EXPECT_EQ(l.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(l.message().rfind(expected, 0), 0u) << l.message();
  StatusOr<policy::Policy> p = policy::LoadAnyPolicy(path);
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.message().rfind(expected, 0), 0u) << p.message();
  // Every version up to this build's is read: the same state, as each.
  for (uint32_t v = 1; v <= policy::kLearnerFormatVersion; ++v) {
    e.set_format_version(v);
    EXPECT_TRUE(DecodeLearner(e.SerializeAsString(), "v").ok()) << v;
  }
}

// A stored config that lacks a field without a default is refused, naming the field; one that
// lacks a field with a default gets it.
TEST(CompatV1, AStoredConfigMissingAFieldWithoutADefaultIsRefused) {
  learn::LearnerState s = StoredState();
  s.mutable_config()->clear_gamma();
  StatusOr<Learner> l =
      DecodeLearner(policy::WrapPayload(policy::kLearnerKind, s.SerializeAsString()), "x.bin");
  ASSERT_FALSE(l.ok());
  EXPECT_EQ(l.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(l.message().rfind("x.bin: learner.config: learn.gamma: missing (this field has no "
                              "default",
                              0),
            0u)
      << l.message();
  s = StoredState();
  s.mutable_config()->mutable_policy_net()->clear_hidden_layers();
  l = Learner::FromProto(s);
  ASSERT_FALSE(l.ok());
  EXPECT_NE(l.message().find("learn.policy_net.hidden_layers: missing"), std::string::npos)
      << l.message();
  // A value given for the new field is the learner's.
  s = StoredState();
  s.mutable_config()->set_final_learning_rate_fraction(0.5);
  l = Learner::FromProto(s);
  ASSERT_TRUE(l.ok()) << l.message();
  EXPECT_EQ(l.value().config().final_learning_rate_fraction(), 0.5);
  // An out-of-range one is refused by its rule.
  s.mutable_config()->set_final_learning_rate_fraction(2);
  l = Learner::FromProto(s);
  ASSERT_FALSE(l.ok());
  EXPECT_NE(l.message().find("learn.final_learning_rate_fraction: must be in [0, 1]"),
            std::string::npos)
      << l.message();
}

// learn.final_learning_rate_fraction: with annealing, the learning rate goes linearly from
// learning_rate to that fraction of it at total_iterations and stays there; 0 is the schedule
// before the field existed, bit for bit.
TEST(FinalLearningRateFraction, AnnealsToItsFractionAndStaysThere) {
  learn::LearnerState s = StoredState();
  config::LearnConfig& c = *s.mutable_config();
  ASSERT_TRUE(c.anneal_learning_rate());
  const double lr = c.learning_rate();
  const int total = c.total_iterations();
  auto rate = [&](double fraction, int64_t iteration) {
    s.mutable_config()->set_final_learning_rate_fraction(fraction);
    s.set_iteration(iteration);
    StatusOr<Learner> l = Learner::FromProto(s);
    EXPECT_TRUE(l.ok()) << l.message();
    return l.ok() ? l.value().CurrentLearningRate() : -1.0;
  };
  EXPECT_EQ(rate(0.1, 0), lr);
  EXPECT_DOUBLE_EQ(rate(0.1, total / 2), lr * (0.1 + 0.9 * (1.0 - (total / 2) / double(total))));
  EXPECT_EQ(rate(0.1, total), lr * 0.1);
  EXPECT_EQ(rate(0.1, 3 * total), lr * 0.1);
  for (int64_t it :
       {int64_t{0}, int64_t{7}, int64_t{total / 3}, int64_t{total}, int64_t{2 * total}}) {
    EXPECT_EQ(rate(0, it), lr * std::max(0.0, 1.0 - static_cast<double>(it) / total)) << it;
  }
  EXPECT_EQ(rate(1, total), lr);
  c.set_anneal_learning_rate(false);
  EXPECT_EQ(rate(0.1, total), lr);
}

}  // namespace
}  // namespace truav::learner
