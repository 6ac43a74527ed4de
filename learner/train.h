// The training loop: collect a batch with the learner's current policy, update, report.
#pragma once

#include <functional>

#include "learner/experience_source.h"
#include "learner/learner.h"

namespace truav::learner {

struct IterationReport {
  int64_t iteration = 0;  // learner iteration after the update
  UpdateStats update;
  int episodes = 0;                // episodes that ended in the batch
  double mean_episode_return = 0;  // over those episodes (0 if none)
  double mean_episode_length = 0;
  double terminated_fraction = 0;  // of those episodes, the share that crashed
};

// Runs `iterations` iterations, calling on_iteration (may be empty) after each. Stops at and
// returns the first error of the source or the learner.
Status Train(ExperienceSource& source, Learner& learner, int iterations,
             const std::function<void(const IterationReport&)>& on_iteration);

}  // namespace truav::learner
