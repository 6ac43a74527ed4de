// truav-eval with --policy: policy files and learner checkpoints are evaluated; anything else is
// refused with a message naming the file.
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "common/config/load.h"
#include "common/eval/eval_factory.h"
#include "common/policy/policy_file.h"
#include "learner/checkpoint.h"
#include "tests/common/temp_dir.h"
#include "tests/common/test_util.h"
#include "truav/eval.pb.h"

namespace truav::learner {
namespace {

namespace fs = std::filesystem;

class EvalPolicy : public ::testing::Test {
 protected:
  void SetUp() override { learner_ = std::make_unique<Learner>(::truav::testing::PaperLearn()); }

  eval::EvalArgs Args(const std::string& policy, const std::string& out) {
    eval::EvalArgs a;
    a.controller = "policy";
    a.policy_path = policy;
    a.episodes = 6;
    a.batch = 4;
    a.csv_episodes = 1;
    a.out_dir = (dir_ / out).string();
    return a;
  }
  eval::Summary ReadSummary(const std::string& out) {
    std::ifstream in(dir_ / out / "summary.json");
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    eval::Summary s;
    EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(text, &s).ok()) << text;
    return s;
  }
  ::truav::testing::TempDir tmp_{"eval_policy"};
  fs::path dir_ = tmp_.dir();
  std::unique_ptr<Learner> learner_;
};

TEST_F(EvalPolicy, PolicyFileAndLearnerCheckpointGiveTheSameEvaluation) {
  const std::string policy = (dir_ / "policy.bin").string();
  const std::string ckpt = (dir_ / "checkpoint.bin").string();
  ASSERT_TRUE(policy::SavePolicy(learner_->policy(), policy).ok());
  ASSERT_TRUE(SaveLearner(*learner_, ckpt).ok());
  ASSERT_TRUE(eval::ValidateEvalArgs(Args(policy, "a")).ok());
  const Status a = eval::RunEval(Args(policy, "a"), eval::MakeEvalController);
  ASSERT_TRUE(a.ok()) << a.message();
  const Status b = eval::RunEval(Args(ckpt, "b"), eval::MakeEvalController);
  ASSERT_TRUE(b.ok()) << b.message();
  const eval::Summary sa = ReadSummary("a"), sb = ReadSummary("b");
  EXPECT_EQ(sa.episodes(), 6);
  EXPECT_EQ(sa.controller(), "policy " + policy);
  // The untrained policy crashes: every episode ends early, and identically for both files.
  EXPECT_EQ(sa.terminated(), 6);
  EXPECT_EQ(sa.episode_length_steps().mean(), sb.episode_length_steps().mean());
  EXPECT_EQ(sa.final_pitch_deg().mean(), sb.final_pitch_deg().mean());
  EXPECT_TRUE(fs::exists(dir_ / "a" / "steps.csv"));
}

TEST_F(EvalPolicy, CorruptOrForeignFileIsRefusedNamingIt) {
  const std::string bad = (dir_ / "bad.bin").string();
  std::ofstream(bad) << "not a policy";
  const Status s = eval::RunEval(Args(bad, "c"), eval::MakeEvalController);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kCorruption) << s.ToString();
  EXPECT_EQ(s.message().rfind("--policy: " + bad + ": not a truav checkpoint", 0), 0u)
      << s.message();
  EXPECT_FALSE(fs::exists(dir_ / "c" / "summary.json"));
}

// The file's kind is read once: a sound envelope of another kind is refused as such, by code.
TEST_F(EvalPolicy, ForeignKindIsRefusedNamingTheKind) {
  const std::string other = (dir_ / "other.bin").string();
  std::ofstream(other, std::ios::binary) << policy::WrapPayload("truav.something", "payload");
  const Status s = eval::RunEval(Args(other, "e"), eval::MakeEvalController);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << s.ToString();
  EXPECT_NE(s.message().find("holds 'truav.something'"), std::string::npos) << s.message();
  EXPECT_FALSE(fs::exists(dir_ / "e" / "summary.json"));
}

TEST_F(EvalPolicy, MissingPolicyFileIsAFlagError) {
  const Status s = eval::ValidateEvalArgs(Args((dir_ / "nope.bin").string(), "d"));
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message().rfind("--policy: no such file", 0), 0u) << s.message();
}

}  // namespace
}  // namespace truav::learner
