// A warm start by imitation (learn.imitation_*): the classical PID controller flies training
// episodes, and the learner fits its policy's mean to the PID's actions and its value network to
// the discounted returns of those episodes before the first PPO iteration, so that PPO starts
// from a controller that already flies most of the transition instead of from random weights.
#pragma once

#include <cstdint>

#include "common/policy/policy.h"
#include "common/sim/params.h"
#include "common/status.h"
#include "learner/demonstrations.h"
#include "learner/learner.h"
#include "truav/config.pb.h"

namespace truav::learner {

// `episodes` episodes of `params` (step_limit steps at most) from Table 2's uniform starts drawn
// with `seed`, labelled by the PID controller: each row holds the PID's action for the state
// flown. Without a pilot the PID flies; with one, the pilot's mean action flies while the PID
// runs alongside on the same states (its integrators follow the flown trajectory), so that the
// demonstrations show the PID's answer on the states the imitating policy reaches (DAgger). With
// action_noise > 0 the env is stepped with the flown action plus Gaussian noise of that standard
// deviation (clipped to [-1, 1]), so that they also show recoveries from errors. Returns are
// those of the flown trajectory, discounted with `gamma`.
Demonstrations FlyPid(const sim::SimParams& params, int episodes, uint64_t seed, double gamma,
                      double action_noise = 0, policy::Policy* pilot = nullptr);

// The warm start of run.learn on `learner` (a new one, at iteration 0), in
// learn.imitation_rounds rounds on the training environment (sim::MakeTrainingParams): in the
// first the PID flies learn.imitation_episodes episodes, in each later one the policy fitted so
// far flies as many, labelled by the PID; after each round Learner::Imitate fits the policy to
// every row gathered so far. The time it takes is added to the learner's training time. Refuses a
// learner past iteration 0.
StatusOr<ImitationStats> WarmStartByImitation(const config::RunConfig& run, Learner* learner);

}  // namespace truav::learner
