// truav.VectorEnv: sim::BatchEnv behind the Gymnasium 1.x vector API (reset, step, num_envs,
// the single spaces live in the Python package), and truav.PidController, the classical baseline
// acting on such an environment from Python.
//
// Episodes: reset(seed=s) starts episode i of seed s on instance i (the starts that
// `truav-eval --seed s` flies as its episodes 0 .. num_envs-1), and finished episodes are
// followed by the ids num_envs, num_envs + 1, ... in the order they finish (instance order within
// a step), as truav-eval continues. Autoreset is Gymnasium 1.x's same-step mode: the observation
// step() returns for a finished instance is its next episode's first, the finished episode's last
// one is in info["final_obs"] (rows where info["_final_obs"] is set).
//
// Thread safety: every method takes the environment's lock; step() releases the GIL while the
// batch steps, so other Python threads run meanwhile.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "common/control/pid_controller.h"
#include "common/sim/batch_env.h"

namespace truav::python {

class VectorEnv {
 public:
  // Refuses (ValueError, FileNotFoundError) a bad config and num_envs < 1; see config_arg.h.
  VectorEnv(const std::string& config, int num_envs, uint64_t seed);

  // (obs, info): see the file comment. reset() without a seed: the first call after
  // construction (or after reset(seed=s)) starts the episodes of that seed; the k-th further one
  // those of seed random::DeriveSeed(seed, k, kResetStream), new starts each time.
  pybind11::tuple Reset(std::optional<uint64_t> seed);
  // (obs, reward, terminated, truncated, info). actions: (num_envs, 4) floating point, finite;
  // values outside [-1, 1] are clipped. Refuses anything else naming the problem.
  pybind11::tuple Step(const pybind11::object& actions);
  void Close();

  int num_envs() const { return num_envs_; }
  uint64_t seed() const { return seed_; }
  bool closed() const { return closed_; }
  // The steps after which an episode is truncated (the config's sim.episode.max_steps).
  int max_episode_steps() const { return params_.episode.max_steps(); }
  const sim::SimParams& params() const { return params_; }
  // Counts the environments built (one per reset): episode ids restart with each.
  uint64_t generation() const { return generation_; }

  // For PidController: the environment, after a reset (throws otherwise), under the lock held by
  // the caller.
  const sim::BatchEnv& env(const char* where) const;
  std::unique_lock<std::mutex> LockForController() { return Lock(); }

 private:
  // The lock, taken with the GIL released (so that no thread waits for it holding the GIL).
  std::unique_lock<std::mutex> Lock();
  void CheckOpen(const char* where) const;  // lock held
  void Rebuild(uint64_t seed);              // lock held
  pybind11::tuple Observation();            // (obs, info) of the current state; lock held, GIL held

  sim::SimParams params_;
  int num_envs_;
  uint64_t seed_;        // the seed the current episodes were drawn with
  uint64_t seeded_;      // the seed of the constructor or of the last reset(seed=s)
  uint64_t resets_ = 0;  // reset() calls without a seed since seeded_ was set
  bool closed_ = false;
  uint64_t generation_ = 0;
  std::unique_ptr<sim::BatchEnv> env_;  // null until the first reset
  sim::StepResult result_;
  std::mutex mu_;
};

// The PID baseline (common/control/pid_controller.h) on a VectorEnv: act() returns its actions
// for the environment's current state (the full state, not only the observation), resetting
// its integrators for every instance whose episode changed since the last call.
class PidController {
 public:
  // Keeps `env` alive (the Python binding holds a reference).
  explicit PidController(VectorEnv* env);
  pybind11::array_t<double> Act();

 private:
  VectorEnv* env_;
  control::PidController pid_;
  uint64_t generation_ = 0;        // the env generation episode_ belongs to (0: none yet)
  std::vector<uint64_t> episode_;  // per instance, the episode the integrators belong to
};

// Stream of the seeds that reset() without a seed derives.
inline constexpr uint64_t kResetStream = 0x5265736574;  // "Reset"

}  // namespace truav::python
