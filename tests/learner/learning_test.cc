// PPO driving the tilt-rotor environment in-process learns: with a fixed seed the mean episode
// length and return rise past thresholds set from measured runs.
//
// Measured (Release, this config, seed 1, 2-core machine under load): first iteration mean
// length 63.3 steps and return 1.13; by iteration 150 length 134 and return 11.0 (iterations
// 141-150 all above 130 and 10.5); about 26 s of wall time. The thresholds leave room for
// floating-point differences between builds: the last 10 iterations must average a length
// > 115 steps and a return > 9.0, both far above the start (< 70 steps, < 2.0).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "common/config/load.h"
#include "common/sim/params.h"
#include "learner/env_source.h"
#include "learner/train.h"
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

TEST(Learning, PpoImprovesEpisodeLengthAndReturn) {
  const config::RunConfig c = LearningTestConfig();
  const config::LearnConfig& l = c.learn();
  Learner learner(l);
  EnvSource source(sim::MakeParams(c.sim()), l.num_envs(), l.steps_per_rollout(), l.seed(),
                   l.seed() + 1);
  std::vector<IterationReport> reports;
  const auto start = std::chrono::steady_clock::now();
  Status s = Train(source, learner, kIterations, [&](const IterationReport& r) {
    reports.push_back(r);
    if (r.iteration % 25 == 0 || r.iteration == 1) {
      std::printf(
          "iteration %3ld: %3d episodes, length %6.1f, return %7.3f, approx KL %.4f, "
          "clip fraction %.3f, explained variance %.3f, grad norm %.3f\n",
          static_cast<long>(r.iteration), r.episodes, r.mean_episode_length, r.mean_episode_return,
          r.update.loss.approx_kl, r.update.loss.clip_fraction, r.update.explained_variance,
          r.update.grad_norm);
    }
  });
  ASSERT_TRUE(s.ok()) << s.message();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%d iterations in %.1f s\n", kIterations, seconds);
  ASSERT_EQ(static_cast<int>(reports.size()), kIterations);
  EXPECT_LT(reports.front().mean_episode_length, 70);
  EXPECT_LT(reports.front().mean_episode_return, 2.0);
  double length = 0, ret = 0;
  for (int i = kIterations - 10; i < kIterations; ++i) {
    length += reports[i].mean_episode_length / 10;
    ret += reports[i].mean_episode_return / 10;
  }
  EXPECT_GT(length, 115);
  EXPECT_GT(ret, 9.0);
  EXPECT_EQ(learner.iteration(), kIterations);
}

}  // namespace
}  // namespace truav::learner
