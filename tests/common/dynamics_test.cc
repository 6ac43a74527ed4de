#include "common/sim/batch_env.h"
#include "common/config/load.h"
#include <gtest/gtest.h>
TEST(Env, Runs) {
  auto c = truav::config::LoadRunConfig("configs/paper.pbtxt");
  ASSERT_TRUE(c.ok()) << c.message();
  auto p = truav::sim::MakeParams(c.value().sim());
  truav::sim::BatchEnv env(p, {.num_envs = 3, .seed = 1});
  truav::sim::StepResult r;
  std::vector<double> a(12, p.hover_action());
  for (int t = 0; t < 10; ++t) env.Step(a.data(), &r);
  EXPECT_TRUE(std::isfinite(r.reward[0]));
}
