// PPO driving the tilt-rotor environment in-process learns: with a fixed seed the mean episode
// length and return rise past thresholds set from measured runs.
//
// Measured (Release, this config, seed 1, 2-core machine under load): first iteration mean
// length 63.3 steps and return 1.13; by iteration 150 length 134 and return 11.0 (iterations
// 141-150 all above 130 and 10.5); about 26 s of wall time. The thresholds leave room for
// floating-point differences between builds: the last 10 iterations must average a length
// > 115 steps and a return > 9.0, both far above the start (< 70 steps, < 2.0).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>

#include "common/config/load.h"
#include "common/sim/params.h"
#include "learner/checkpoint.h"
#include "learner/env_source.h"
#include "learner/train.h"
#include "tests/common/temp_dir.h"
#include "tests/common/test_util.h"

namespace truav::learner {
namespace {

// A faster config than the paper's (learning rate 1e-5 needs thousands of iterations).
config::RunConfig LearningTestConfig() {
  config::RunConfig c = testing::PaperConfig();
  config::LearnConfig& l = *c.mutable_learn();
  l.set_learning_rate(5e-4);
  l.set_num_envs(32);
  l.set_steps_per_rollout(200);
  l.set_epochs(5);
  l.set_num_minibatches(4);
  l.set_clip_range(0.2);
  l.set_initial_log_std(-0.5);
  l.set_seed(1);
  EXPECT_TRUE(config::ValidateRunConfig(c, {"sim", "learn"}, "learning test").ok());
  return c;
}

constexpr int kIterations = 150;

// Trained through the loop every run uses (Train), with an in-process source: the metrics it
// records are those of the learning, one metrics.csv row per iteration.
TEST(Learning, PpoImprovesEpisodeLengthAndReturn) {
  const config::RunConfig c = LearningTestConfig();
  const config::LearnConfig& l = c.learn();
  const testing::TempDir dir("learning");
  Learner learner(l);
  EnvSource source(sim::MakeParams(c.sim()), l.num_envs(), l.steps_per_rollout(), l.seed(),
                   l.seed() + 1);
  TrainOptions o;
  o.run_dir = dir.dir().string();
  o.max_iterations = kIterations;
  std::vector<dds::LearnerMetrics> reports;
  const auto start = std::chrono::steady_clock::now();
  const std::atomic<bool> stop{false};
  Status s = Train(source, learner, o, stop, [&](const dds::LearnerMetrics& m) {
    reports.push_back(m);
    if (m.iteration % 25 == 0 || m.iteration == 1) {
      std::printf(
          "iteration %3llu: %3llu episodes, length %6.1f, return %7.3f, survived %.2f, approx KL "
          "%.4f, clip fraction %.3f, explained variance %.3f\n",
          static_cast<unsigned long long>(m.iteration), static_cast<unsigned long long>(m.episodes),
          m.episode_length_mean, m.return_mean, m.survival_rate, m.approx_kl, m.clip_fraction,
          m.explained_variance);
    }
  });
  ASSERT_TRUE(s.ok()) << s.message();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%d iterations in %.1f s\n", kIterations, seconds);
  ASSERT_EQ(static_cast<int>(reports.size()), kIterations);
  EXPECT_LT(reports.front().episode_length_mean, 70);
  EXPECT_LT(reports.front().return_mean, 2.0);
  double length = 0, ret = 0;
  for (int i = kIterations - 10; i < kIterations; ++i) {
    length += reports[i].episode_length_mean / 10;
    ret += reports[i].return_mean / 10;
  }
  EXPECT_GT(length, 115);
  EXPECT_GT(ret, 9.0);
  EXPECT_EQ(learner.iteration(), kIterations);
  // The loop recorded what it reported, and checkpointed where it stopped.
  const auto rows = testing::ReadCsv(dir / "metrics.csv");
  ASSERT_EQ(rows.size(), static_cast<size_t>(kIterations));
  EXPECT_EQ(rows.back().at("iteration"), std::to_string(kIterations));
  EXPECT_NEAR(std::stod(rows.back().at("return_mean")), reports.back().return_mean, 1e-6);
  StatusOr<Learner> saved = LoadLearner(CheckpointPath(o.run_dir));
  ASSERT_TRUE(saved.ok()) << saved.message();
  EXPECT_EQ(saved.value().iteration(), kIterations);
}

}  // namespace
}  // namespace truav::learner
