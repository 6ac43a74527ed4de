// Helpers for the DDS tests: unique run tags, participants on the loopback-only configuration,
// sample messages and a child process (the peer helper) that is always killed and reaped.
#pragma once

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "child_process.h"
#include "common/dds/config.h"
#include "common/dds/participant.h"
#include "common/dds/pubsub.h"

namespace truav::dds::testing {

// A run tag nobody else uses: test name, pid and a counter.
inline std::string UniqueTag(const std::string& name) {
  static std::atomic<int> counter{0};
  return name + "_" + std::to_string(getpid()) + "_" + std::to_string(counter++);
}

// file:// URI of deploy/cyclonedds-local.xml: every test participant uses the loopback-only
// configuration explicitly, whatever CYCLONEDDS_URI says.
inline std::string LocalConfigUri() { return "file://" + DefaultLocalConfigPath(); }

inline std::shared_ptr<Participant> MakeParticipant(uint32_t domain, const std::string& tag) {
  ParticipantOptions o;
  o.domain_id = domain;
  o.run_tag = tag;
  o.config = LocalConfigUri();
  auto p = Participant::Create(o);
  if (!p.ok()) {
    ADD_FAILURE() << p.message();
    return nullptr;
  }
  return p.value();
}

template <class T>
std::unique_ptr<T> Must(StatusOr<std::unique_ptr<T>> v) {
  if (!v.ok()) {
    ADD_FAILURE() << v.message();
    return nullptr;
  }
  return std::move(v).value();
}

// A segment of T steps with a termination at step 2 (if T > 2) and a truncation at the last step
// (if T > 4); values are a function of (seed, index) so a receiver can check them.
inline Segment MakeSegment(uint32_t T, uint64_t seq, uint32_t actor = 7, uint32_t env = 3) {
  Segment s;
  s.incarnation = 7;
  s.actor_id = actor;
  s.env_instance = env;
  s.policy_version = 42;
  s.seq = seq;
  s.num_steps = T;
  for (uint32_t i = 0; i < T * kObsDim; ++i) s.obs.push_back(0.001f * i + seq);
  for (uint32_t i = 0; i < T * kActDim; ++i) s.actions.push_back(-0.5f + 0.002f * i);
  for (uint32_t t = 0; t < T; ++t) {
    s.log_probs.push_back(-1.0f - 0.01f * t);
    s.rewards.push_back(0.5f + 0.001f * t);
    s.step_flags.push_back(0);
  }
  if (T > 2) s.step_flags[2] = kStepTerminated;
  if (T > 4) s.step_flags[T - 1] = kStepTruncated;
  for (uint8_t f : s.step_flags) {
    if (f == kStepTruncated)
      for (int k = 0; k < kObsDim; ++k) s.final_obs.push_back(9.0f + k);
    if (f != 0) {
      s.episode_returns.push_back(12.5f + static_cast<float>(s.episode_returns.size()));
      s.episode_lengths.push_back(100 + static_cast<uint32_t>(s.episode_lengths.size()));
      s.episode_success.push_back(f == kStepTruncated ? 1 : 0);
    }
  }
  for (int k = 0; k < kObsDim; ++k) s.next_obs.push_back(-1.0f * k);
  s.timestamp_ns = 123456789;
  return s;
}

inline PolicyWeights MakeWeights(uint64_t version, size_t bytes = 100000) {
  PolicyWeights w;
  w.learner_session = 5;
  w.version = version;
  w.iteration = version * 10;
  w.policy.resize(bytes);
  for (size_t i = 0; i < bytes; ++i) w.policy[i] = static_cast<char>((i * 131 + version) & 0xff);
  return w;
}

}  // namespace truav::dds::testing
