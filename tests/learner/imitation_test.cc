// The warm start by imitation (learner/imitation.h, Learner::Imitate, learn.imitation_*): the PID
// flies and labels demonstrations, alone or beside a pilot policy, and the learner fits its
// policy's mean and its value network to them without touching PPO's state.
#include "learner/imitation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "common/config/load.h"
#include "common/control/pid_controller.h"
#include "common/sim/batch_env.h"
#include "learner/learner_process.h"
#include "small_learn.h"
#include "tests/common/temp_dir.h"

namespace truav::learner {
namespace {

config::RunConfig DefaultRun() {
  auto c = config::LoadRunConfig("configs/default.pbtxt", {"sim", "learn", "dist"});
  EXPECT_TRUE(c.ok()) << c.message();
  return c.ok() ? c.value() : config::RunConfig();
}

sim::SimParams Params() { return sim::MakeTrainingParams(DefaultRun()); }

// The PID's action for episode i's first state of a BatchEnv seeded with `seed`.
std::vector<double> FirstPidActions(const sim::SimParams& p, int episodes, uint64_t seed) {
  sim::BatchEnv::Options o;
  o.num_envs = episodes;
  o.seed = seed;
  o.auto_reset = false;
  sim::BatchEnv env(p, o);
  control::PidController pid(p, control::PidGains{}, episodes);
  for (int i = 0; i < episodes; ++i) pid.Reset(i);
  std::vector<double> a(static_cast<size_t>(episodes) * sim::kActDim);
  pid.Act(env, a.data());
  return a;
}

TEST(FlyPid, RowsAreThePidsEpisodesWithTheirDiscountedReturns) {
  const sim::SimParams p = Params();
  const int episodes = 6;
  const Demonstrations d = FlyPid(p, episodes, 11, 0.9);
  const Demonstrations r = FlyPid(p, episodes, 11, 0.0);  // returns = the rewards themselves
  ASSERT_EQ(d.episodes, episodes);
  ASSERT_EQ(static_cast<int>(d.lengths.size()), episodes);
  int rows = 0;
  for (int n : d.lengths) {
    EXPECT_GE(n, 1);
    EXPECT_LE(n, p.step_limit);
    rows += n;
  }
  ASSERT_EQ(d.rows(), rows);
  ASSERT_EQ(d.obs.size(), static_cast<size_t>(rows) * sim::kObsDim);
  ASSERT_EQ(d.actions.size(), static_cast<size_t>(rows) * sim::kActDim);
  ASSERT_EQ(r.rows(), rows);
  EXPECT_EQ(r.obs, d.obs);  // gamma changes the returns only
  for (double a : d.actions) {
    EXPECT_GE(a, -1.0);
    EXPECT_LE(a, 1.0);
  }
  // R_k = r_k + 0.9 R_{k+1} inside each episode, and no bootstrap past its last row.
  int begin = 0;
  for (int n : d.lengths) {
    for (int k = 0; k < n; ++k) {
      const double next = k + 1 < n ? d.returns[begin + k + 1] : 0.0;
      EXPECT_NEAR(d.returns[begin + k], r.returns[begin + k] + 0.9 * next, 1e-9);
    }
    begin += n;
  }
  // Each episode's first row is the PID's action on that start.
  const std::vector<double> first = FirstPidActions(p, episodes, 11);
  begin = 0;
  for (int i = 0; i < episodes; ++i) {
    for (int j = 0; j < sim::kActDim; ++j) {
      EXPECT_EQ(d.actions[static_cast<size_t>(begin) * sim::kActDim + j],
                first[static_cast<size_t>(i) * sim::kActDim + j]);
    }
    begin += d.lengths[i];
  }
}

TEST(FlyPid, DeterministicBySeedAndNoiseChangesTheFlightNotTheLabels) {
  const sim::SimParams p = Params();
  const Demonstrations a = FlyPid(p, 4, 5, 0.99), b = FlyPid(p, 4, 5, 0.99);
  EXPECT_EQ(a.obs, b.obs);
  EXPECT_EQ(a.actions, b.actions);
  EXPECT_NE(FlyPid(p, 4, 6, 0.99).obs, a.obs);
  const Demonstrations n = FlyPid(p, 4, 5, 0.99, 0.3), m = FlyPid(p, 4, 5, 0.99, 0.3);
  EXPECT_EQ(n.obs, m.obs);
  // Same starts, so the first observation agrees; the noisy flight then leaves the PID's own.
  for (int k = 0; k < sim::kObsDim; ++k) EXPECT_EQ(n.obs[k], a.obs[k]);
  EXPECT_NE(std::vector<double>(n.obs.begin() + sim::kObsDim, n.obs.begin() + 2 * sim::kObsDim),
            std::vector<double>(a.obs.begin() + sim::kObsDim, a.obs.begin() + 2 * sim::kObsDim));
  for (double x : n.actions) {
    EXPECT_GE(x, -1.0);
    EXPECT_LE(x, 1.0);
  }
}

// A pilot of zero weights flies action 0 (half throttle) everywhere; the rows follow that flight
// while the labels stay the PID's.
TEST(FlyPid, WithAPilotThePilotFliesAndThePidLabels) {
  const sim::SimParams p = Params();
  const config::LearnConfig lc = SmallPaperLearn();
  const ActorCriticLayout layout = ActorCriticLayout::FromConfig(lc);
  policy::Policy pilot(layout.policy, std::vector<float>(layout.policy.num_params(), 0.0f),
                       std::vector<float>(sim::kActDim, 0.0f),
                       policy::ObsNormalizer(sim::kObsDim, false, 10), 0);
  const Demonstrations d = FlyPid(p, 1, 9, 0.99, 0, &pilot);
  ASSERT_GE(d.rows(), 2);
  sim::BatchEnv::Options o;
  o.num_envs = 1;
  o.seed = 9;
  o.auto_reset = false;
  sim::BatchEnv env(p, o);
  const std::vector<double> zeros(sim::kActDim, 0.0);
  sim::StepResult result;
  env.Step(zeros.data(), &result);
  for (int k = 0; k < sim::kObsDim; ++k) {
    EXPECT_EQ(d.obs[sim::kObsDim + k], env.observations()[k]) << "observation " << k;
  }
  EXPECT_EQ(std::vector<double>(d.actions.begin(), d.actions.begin() + sim::kActDim),
            FirstPidActions(p, 1, 9));
  bool labels_are_not_the_pilots = false;
  for (double a : d.actions) labels_are_not_the_pilots |= a != 0.0;
  EXPECT_TRUE(labels_are_not_the_pilots);
}

TEST(Imitate, FitsTheMeanAndTheValueAndLeavesPpoStateAlone) {
  config::LearnConfig lc = SmallPaperLearn();
  lc.set_initial_log_std(-0.7);
  Learner l(lc);
  const Demonstrations d = FlyPid(Params(), 16, 3, lc.gamma());
  const std::vector<float> log_std_before(l.policy().log_std());
  StatusOr<ImitationStats> s = l.Imitate(d, d.rows(), 20, 256, 1e-3);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(s.value().rows, d.rows());
  EXPECT_EQ(s.value().gradient_steps, 20 * (d.rows() / 256));
  EXPECT_LT(s.value().action_mse_after, 0.25 * s.value().action_mse_before);
  EXPECT_LT(s.value().value_loss_after, 0.25 * s.value().value_loss_before);
  EXPECT_EQ(l.policy().log_std(), log_std_before);
  EXPECT_EQ(l.iteration(), 0);
  EXPECT_EQ(l.adam().steps(), 0);
  EXPECT_EQ(l.normalizer().count(), d.rows());
  // A second call on the same rows with none new leaves the normaliser as it is.
  ASSERT_TRUE(l.Imitate(d, 0, 1, 256, 1e-3).ok());
  EXPECT_EQ(l.normalizer().count(), d.rows());
}

TEST(Imitate, RefusesWhatItCannotFit) {
  Learner l(SmallPaperLearn());
  const Demonstrations d = FlyPid(Params(), 2, 3, 0.99);
  const std::vector<float> before = l.policy().params();
  auto refused = [&](const Demonstrations& x, int new_rows, const std::string& what) {
    StatusOr<ImitationStats> s = l.Imitate(x, new_rows, 1, 64, 1e-3);
    ASSERT_FALSE(s.ok()) << what;
    EXPECT_NE(s.message().find(what), std::string::npos) << s.message();
  };
  refused(Demonstrations(), 0, "need at least one row");
  refused(d, d.rows() + 1, "new rows");
  Demonstrations bad = d;
  bad.obs[5] = std::numeric_limits<double>::quiet_NaN();
  refused(bad, d.rows(), "non-finite");
  bad = d;
  bad.actions.pop_back();
  refused(bad, d.rows(), "action values");
  EXPECT_EQ(l.policy().params(), before);  // nothing refused changed the learner

  // A learner past iteration 0 is not a new one.
  SegmentBatch b;
  b.Resize(2, 8);
  random::Rng rng(1);
  rng.FillNormal(b.obs.data(), static_cast<int>(b.obs.size()));
  rng.FillNormal(b.actions.data(), static_cast<int>(b.actions.size()));
  rng.FillNormal(b.log_prob.data(), b.rows());
  rng.FillNormal(b.last_obs.data(), static_cast<int>(b.last_obs.size()));
  ASSERT_TRUE(l.Update(b).ok());
  refused(d, d.rows(), "iteration 1");
}

TEST(WarmStartByImitation, RoundsFitThePolicyAndCountInTheTrainingTime) {
  config::RunConfig run = DefaultRun();
  config::LearnConfig* lc = run.mutable_learn();
  *lc->mutable_policy_net() = SmallPaperLearn().policy_net();
  *lc->mutable_value_net() = SmallPaperLearn().value_net();
  lc->set_imitation_episodes(8);
  lc->set_imitation_rounds(2);
  lc->set_imitation_epochs(2);
  lc->set_imitation_minibatch_rows(256);
  Learner l(run.learn());
  const std::vector<float> before = l.policy().params();
  StatusOr<ImitationStats> s = WarmStartByImitation(run, &l);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_NE(l.policy().params(), before);
  EXPECT_GT(l.training_time_s(), 0);
  // Two rounds of 8 episodes each: the last fit covers both, and the normaliser saw each once.
  const int first_round =
      FlyPid(sim::MakeTrainingParams(run), 8, random::DeriveSeed(lc->seed(), 0xD3A0, 3),
             lc->gamma(), lc->imitation_action_noise())
          .rows();
  EXPECT_GT(s.value().rows, first_round);
  EXPECT_EQ(l.normalizer().count(), s.value().rows);
}

TEST(OpenLearner, RefusesImitationWithInitFromOrWithoutASim) {
  const ::truav::testing::TempDir dir("imitation");
  config::RunConfig run = DefaultRun();
  run.mutable_learn()->set_imitation_episodes(8);
  StatusOr<Learner> l = OpenLearner(run, dir.path(), false, dir.path() + "/other.bin");
  ASSERT_FALSE(l.ok());
  EXPECT_NE(l.message().find("--init-from"), std::string::npos) << l.message();
  EXPECT_NE(l.message().find("learn.imitation_episodes"), std::string::npos) << l.message();
  run.clear_sim();
  l = OpenLearner(run, dir.path(), false);
  ASSERT_FALSE(l.ok());
  EXPECT_NE(l.message().find("needs a sim section"), std::string::npos) << l.message();
  // A resumed run keeps its checkpoint's warm start: nothing to do, nothing refused.
  Learner fresh(run.learn());
  EXPECT_TRUE(WarmStartNewRun(DefaultRun(), true, "", &fresh).ok());
  EXPECT_EQ(fresh.normalizer().count(), 0);
}

}  // namespace
}  // namespace truav::learner
