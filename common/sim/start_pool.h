// Hard starts: the episodes that failed recently, replayed as training episodes. An episode is a
// pure function of its id (BatchEnv::Reset), so replaying a start is drawing its id again: the
// same initial state and the same disturbances. The few starts a policy fails are rare under
// Table 2's uniform sampling and carry little of the gradient; replaying them gives them weight
// while at least 1 - fraction of the episodes stay uniform. Only training environments use a
// pool; evaluation and validation keep Table 2's starts.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <unordered_map>

#include "common/random/rng.h"

namespace truav::sim {

struct HardStartOptions {
  // Share of new episodes drawn from the pool while it holds any (0 = off). At most 0.5.
  double fraction = 0;
  int capacity = 1024;  // failed starts kept; the oldest go first
  int max_replays = 3;  // a start that keeps failing leaves after this many replays
};

// A curriculum on the start: Table 2's ranges times a scale that grows linearly from
// initial_scale at policy version 0 to 1 at version `iterations` (0 = off: always 1).
struct StartCurriculum {
  int iterations = 0;
  double initial_scale = 0.5;
  double Scale(uint64_t version) const {
    if (iterations <= 0 || version >= static_cast<uint64_t>(iterations)) return 1.0;
    return initial_scale + (1.0 - initial_scale) * static_cast<double>(version) / iterations;
  }
};

class StartPool {
 public:
  StartPool(const HardStartOptions& options, uint64_t seed);

  bool enabled() const { return options_.fraction > 0; }
  // With probability `fraction`, when the pool holds a start, takes one (uniformly) into *id and
  // returns true; otherwise returns false and the caller starts a fresh episode.
  bool TakeReplay(uint64_t* id);
  // An episode ended: a failed one (re)enters the pool unless it has had max_replays replays; a
  // replayed start that succeeded leaves it.
  void Finished(uint64_t id, bool failed);

  size_t size() const { return pool_.size(); }
  uint64_t replays() const { return replays_; }  // replayed episodes started so far
  uint64_t fresh() const { return fresh_; }      // fresh episodes started so far

 private:
  struct Entry {
    uint64_t id;
    int replays;  // how often it has been replayed
  };
  HardStartOptions options_;
  random::Rng rng_;
  std::deque<Entry> pool_;
  std::unordered_map<uint64_t, int> running_;  // replayed starts under way: id -> replays
  uint64_t replays_ = 0, fresh_ = 0;
};

}  // namespace truav::sim
