#include "common/sim/start_pool.h"

namespace truav::sim {

StartPool::StartPool(const HardStartOptions& options, uint64_t seed)
    : options_(options), rng_(seed) {}

bool StartPool::TakeReplay(uint64_t* id) {
  if (!enabled() || pool_.empty() || rng_.Uniform() >= options_.fraction) {
    ++fresh_;
    return false;
  }
  const size_t j = rng_.Below(static_cast<uint32_t>(pool_.size()));
  const Entry e = pool_[j];
  pool_.erase(pool_.begin() + static_cast<std::ptrdiff_t>(j));
  running_[e.id] = e.replays + 1;
  *id = e.id;
  ++replays_;
  return true;
}

void StartPool::Finished(uint64_t id, bool failed) {
  if (!enabled()) return;
  int replays = 0;
  if (auto it = running_.find(id); it != running_.end()) {
    replays = it->second;
    running_.erase(it);
  }
  if (!failed || replays >= options_.max_replays) return;
  pool_.push_back({id, replays});
  while (pool_.size() > static_cast<size_t>(options_.capacity)) pool_.pop_front();
}

}  // namespace truav::sim
