// The interface every controller of a batched environment implements: the classical baseline
// (full state) now, a learned policy (observations only) later.
#pragma once

#include <string>

#include "common/sim/batch_env.h"

namespace truav::control {

class Controller {
 public:
  virtual ~Controller() = default;

  // A short name for logs and summaries ("pid", "ppo", ...).
  virtual std::string name() const = 0;

  // Instance i of the environment starts a new episode: clear its integrators and memory.
  // Call it after every BatchEnv::Reset(i, ...) and before the next Act.
  virtual void Reset(int i) = 0;

  // Fills actions (env.num_envs() x sim::kActDim, row-major, each in [-1, 1]) for the current
  // state of every instance; inactive instances get some finite action that the env ignores.
  // `env` must have the num_envs the controller was built for. Not thread-safe per object.
  virtual void Act(const sim::BatchEnv& env, double* actions) = 0;
};

}  // namespace truav::control
