// The learning algorithms behind one interface: how an update goes over a batch (passes,
// minibatches, shuffling) and which loss (loss.h) each gradient step minimises. The learner
// (learner.h) runs any Algorithm the same way; MakeAlgorithm picks the config's.
//   PPO (the paper's Eq. 9): learn.epochs passes of learn.num_minibatches shuffled minibatches,
//       the clipped surrogate and optionally clipped values.
//   A2C (the paper's comparison): one gradient step on the whole batch, the plain policy
//       gradient and unclipped values.
#pragma once

#include <memory>
#include <string_view>

#include "learner/loss.h"
#include "truav/learn.pb.h"

namespace truav::learner {

// How one update goes over a batch of rows.
struct UpdatePlan {
  int epochs = 1;        // passes over the batch
  int minibatches = 1;   // per pass; N % minibatches rows (different each pass) are left out
  bool shuffle = false;  // rows shuffled (by the learner's RNG) before each pass
};

class Algorithm {
 public:
  virtual ~Algorithm() = default;
  virtual std::string_view name() const = 0;
  virtual UpdatePlan Plan() const = 0;
  // The loss of each gradient step.
  virtual LossOptions Loss() const = 0;
};

// The algorithm of config.algorithm() with config's hyperparameters (config validated).
std::shared_ptr<const Algorithm> MakeAlgorithm(const config::LearnConfig& config);

}  // namespace truav::learner
