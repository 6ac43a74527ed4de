// Hard starts: the pool of recently failed starts and their replay by the batched environment.
#include "common/sim/start_pool.h"

#include <gtest/gtest.h>

#include <map>
#include <set>
#include <vector>

#include "common/sim/batch_env.h"
#include "tests/common/test_util.h"

namespace truav::sim {
namespace {

TEST(StartPool, OffNeverReplays) {
  StartPool pool(HardStartOptions{}, 1);
  EXPECT_FALSE(pool.enabled());
  pool.Finished(7, /*failed=*/true);
  uint64_t id = 99;
  for (int k = 0; k < 100; ++k) EXPECT_FALSE(pool.TakeReplay(&id));
  EXPECT_EQ(id, 99u);
  EXPECT_EQ(pool.size(), 0u);
}

TEST(StartPool, TheUniformShareHolds) {
  // A pool that never runs dry (every episode fails, replays unlimited enough): the share of
  // replays is the fraction, the rest fresh.
  HardStartOptions o;
  o.fraction = 0.3;
  o.capacity = 64;
  o.max_replays = 1000;
  StartPool pool(o, 5);
  uint64_t next = 0;
  for (int k = 0; k < 64; ++k) pool.Finished(next++, true);
  int replays = 0;
  const int draws = 20000;
  for (int k = 0; k < draws; ++k) {
    uint64_t id = 0;
    if (pool.TakeReplay(&id)) {
      ++replays;
    } else {
      id = next++;
    }
    pool.Finished(id, true);
  }
  const double share = static_cast<double>(replays) / draws;
  EXPECT_NEAR(share, 0.3, 0.015);  // 4.6 standard errors
  EXPECT_EQ(pool.replays(), static_cast<uint64_t>(replays));
  EXPECT_EQ(pool.fresh(), static_cast<uint64_t>(draws - replays));
}

TEST(StartPool, ASucceedingReplayLeavesAndAFailingOneAfterMaxReplays) {
  HardStartOptions o;
  o.fraction = 0.5;
  o.max_replays = 2;
  StartPool pool(o, 9);
  pool.Finished(10, true);
  pool.Finished(11, false);  // a success never enters
  ASSERT_EQ(pool.size(), 1u);
  auto take = [&] {
    uint64_t id = 0;
    for (int k = 0; k < 1000; ++k) {
      if (pool.TakeReplay(&id)) return id;
    }
    ADD_FAILURE() << "no replay in 1000 draws";
    return uint64_t{0};
  };
  EXPECT_EQ(take(), 10u);
  EXPECT_EQ(pool.size(), 0u);
  pool.Finished(10, true);  // first replay failed: back in
  EXPECT_EQ(pool.size(), 1u);
  EXPECT_EQ(take(), 10u);
  pool.Finished(10, true);  // second replay failed: max_replays reached, out
  EXPECT_EQ(pool.size(), 0u);

  pool.Finished(20, true);
  EXPECT_EQ(take(), 20u);
  pool.Finished(20, false);  // replayed and succeeded: out
  EXPECT_EQ(pool.size(), 0u);
}

TEST(StartPool, KeepsTheLatestCapacity) {
  HardStartOptions o;
  o.fraction = 0.5;
  o.capacity = 3;
  StartPool pool(o, 2);
  for (uint64_t id = 0; id < 10; ++id) pool.Finished(id, true);
  EXPECT_EQ(pool.size(), 3u);
  std::set<uint64_t> seen;
  uint64_t id = 0;
  while (pool.size() > 0) {
    if (pool.TakeReplay(&id)) seen.insert(id);
  }
  EXPECT_EQ(seen, (std::set<uint64_t>{7, 8, 9}));
}

// All motors off: every episode falls and crashes, so every start is a hard one.
TEST(BatchEnvHardStarts, AFailedStartIsReplayedWithItsInitialState) {
  const SimParams p = testing::PaperParams();
  const int n = 8;
  BatchEnv env(p, {.num_envs = n, .seed = 4});
  std::map<uint64_t, std::vector<double>> first_obs;
  auto record = [&](int i) {
    const double* o = env.observations() + static_cast<size_t>(i) * kObsDim;
    std::vector<double> v(o, o + kObsDim);
    auto [it, inserted] = first_obs.emplace(env.episode_id(i), v);
    if (!inserted) {
      EXPECT_EQ(it->second, v) << "episode " << env.episode_id(i);
    }
    return !inserted;
  };
  for (int i = 0; i < n; ++i) record(i);
  HardStartOptions o;
  o.fraction = 0.5;
  o.max_replays = 100;
  env.SetHardStarts(o);
  const std::vector<double> off(static_cast<size_t>(n) * kActDim, -1.0);
  StepResult r;
  int ended = 0, replayed = 0;
  for (int t = 0; t < 2000; ++t) {
    env.Step(off.data(), &r);
    for (int i = 0; i < n; ++i) {
      if (!r.terminated[i] && !r.truncated[i]) continue;
      EXPECT_TRUE(r.terminated[i]);
      ++ended;
      if (record(i)) ++replayed;
    }
  }
  ASSERT_GT(ended, 200);
  const double share = static_cast<double>(replayed) / ended;
  EXPECT_NEAR(share, 0.5, 0.1);
  EXPECT_EQ(env.start_pool().replays(), static_cast<uint64_t>(replayed));
}

// Evaluation and validation environments never call SetHardStarts: every new episode is a fresh
// one, in order, whatever failed before.
TEST(BatchEnvHardStarts, WithoutAPoolEveryEpisodeIsFreshAndInOrder) {
  const SimParams p = testing::PaperParams();
  const int n = 8;
  BatchEnv env(p, {.num_envs = n, .seed = 4});
  const std::vector<double> off(static_cast<size_t>(n) * kActDim, -1.0);
  StepResult r;
  uint64_t expected = n;
  int ended = 0;
  for (int t = 0; t < 500; ++t) {
    env.Step(off.data(), &r);
    for (int i = 0; i < n; ++i) {
      if (!r.terminated[i]) continue;
      ++ended;
      EXPECT_EQ(env.episode_id(i), expected++);
    }
  }
  EXPECT_GT(ended, 50);
  EXPECT_FALSE(env.start_pool().enabled());
  EXPECT_EQ(env.start_pool().replays(), 0u);
}

TEST(StartCurriculum, GrowsLinearlyToTable2) {
  StartCurriculum off;
  EXPECT_EQ(off.Scale(0), 1.0);
  StartCurriculum c{.iterations = 100, .initial_scale = 0.4};
  EXPECT_DOUBLE_EQ(c.Scale(0), 0.4);
  EXPECT_DOUBLE_EQ(c.Scale(50), 0.7);
  EXPECT_DOUBLE_EQ(c.Scale(100), 1.0);
  EXPECT_DOUBLE_EQ(c.Scale(5000), 1.0);
}

// The scale multiplies every range of Table 2: the same episode id, a start scaled toward the
// target (level, at rest, at (0, 5)).
TEST(StartCurriculum, TheScaleShrinksEveryInitialRange) {
  const SimParams p = testing::PaperParams();
  BatchEnv full(p, {.num_envs = 1, .seed = 3});
  BatchEnv scaled(p, {.num_envs = 1, .seed = 3});
  scaled.SetInitialScale(0.25);
  for (uint64_t id = 0; id < 20; ++id) {
    full.Reset(0, id);
    scaled.Reset(0, id);
    const Snapshot a = full.snapshot(0), b = scaled.snapshot(0);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(b.euler_rad[k], 0.25 * a.euler_rad[k], 1e-9) << "id " << id << " axis " << k;
      EXPECT_NEAR(b.velocity_W[k], 0.25 * a.velocity_W[k], 1e-9) << "id " << id << " axis " << k;
    }
    EXPECT_NEAR(b.position_W.y(), 0.25 * a.position_W.y(), 1e-12);
    EXPECT_NEAR(b.position_W.z() - 5, 0.25 * (a.position_W.z() - 5), 1e-12);
  }
}

// An episode that never crashes (bounds opened wide) fails only by missing sim.success at the
// end of the transition: with the paper's criterion the hover command misses it (no forward
// speed control at all), and enters the pool; with every bound of the criterion opened the same
// flight meets it, and nothing enters.
TEST(BatchEnvHardStarts, MissingTheCriterionAtTheTransitionEndCountsAsFailed) {
  SimParams p = testing::PaperParams();
  p.step_limit = p.episode.max_steps() + 10;  // training episodes run past the transition
  auto* b = p.episode.mutable_bounds();
  b->set_z_min_m(-1e9);
  b->set_z_max_m(1e9);
  b->set_y_max_abs_m(1e9);
  b->set_roll_pitch_max_abs_rad(10);
  b->set_body_rate_max_rad_s(1e9);
  const int n = 4;
  HardStartOptions o;
  o.fraction = 0.5;
  const std::vector<double> hover(static_cast<size_t>(n) * kActDim, p.hover_action());
  auto run = [&](const SimParams& q) {
    BatchEnv env(q, {.num_envs = n, .seed = 4, .auto_reset = true, .initial = InitialMode::kLevel});
    env.SetHardStarts(o);
    StepResult r;
    int crashed = 0;
    for (int t = 0; t < q.step_limit; ++t) {
      env.Step(hover.data(), &r);
      for (int i = 0; i < n; ++i) crashed += r.terminated[i];
    }
    EXPECT_EQ(crashed, 0);
    return env.start_pool().size() + env.start_pool().replays();
  };
  EXPECT_EQ(run(p), static_cast<size_t>(n));
  SimParams q = p;
  q.success.set_speed_min_m_s(-1e9);
  q.success.set_euler_max_abs_rad(10);
  q.success.set_z_max_dev_m(1e9);
  q.success.set_y_max_abs_m(1e9);
  EXPECT_EQ(run(q), 0u);
}

}  // namespace
}  // namespace truav::sim
