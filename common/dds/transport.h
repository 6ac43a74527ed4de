// Small interfaces between truav's actor/learner logic and the transport, so that logic can be
// tested without DDS: Sink<Msg> (publish), Source<Msg> (take with timeout) and Clock. The DDS
// implementations are Publisher<Msg> / Subscriber<Msg> (common/dds/pubsub.h); InMemoryChannel
// and ManualClock are in-process stand-ins for tests.
#pragma once

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <vector>

#include "common/status.h"

namespace truav::dds {

using Duration = std::chrono::nanoseconds;

template <class Msg>
class Sink {
 public:
  virtual ~Sink() = default;
  // Sends msg. An error (invalid message, transport failure, reliable write blocked past its
  // timeout) is returned, never thrown; the message is then not sent.
  virtual Status Publish(const Msg& msg) = 0;
};

template <class Msg>
class Source {
 public:
  virtual ~Source() = default;
  // Appends up to max valid messages to *out, waiting at most timeout for the first one (0 = do
  // not wait). Returns how many were appended (0 on timeout or Interrupt). Invalid messages are
  // dropped and counted, never returned. An error only for a transport failure.
  virtual StatusOr<size_t> Take(std::vector<Msg>* out, size_t max, Duration timeout) = 0;
  // Makes a Take blocked in another thread return now (with what it has). Thread-safe.
  virtual void Interrupt() = 0;
};

// Time for logic that needs testable time: a monotonic clock for intervals and timeouts and a
// wall clock for timestamps put in messages.
class Clock {
 public:
  virtual ~Clock() = default;
  virtual std::chrono::steady_clock::time_point Now() const = 0;
  virtual int64_t UnixNanos() const = 0;
};

class SystemClock final : public Clock {
 public:
  std::chrono::steady_clock::time_point Now() const override {
    return std::chrono::steady_clock::now();
  }
  int64_t UnixNanos() const override {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::system_clock::now().time_since_epoch())
        .count();
  }
  static const SystemClock& Instance() {
    static const SystemClock clock;
    return clock;
  }
};

// A clock that only moves when told to. Not thread-safe.
class ManualClock final : public Clock {
 public:
  std::chrono::steady_clock::time_point Now() const override { return now_; }
  int64_t UnixNanos() const override { return unix_ns_ + (now_ - start_).count(); }
  void Advance(Duration d) { now_ += d; }

 private:
  std::chrono::steady_clock::time_point start_{}, now_{};
  int64_t unix_ns_ = 1'700'000'000'000'000'000;
};

// An in-process queue that is both Sink and Source (bounded: Publish fails when full), for
// testing actor/learner logic without DDS. Thread-safe; Take waits on a condition variable.
template <class Msg>
class InMemoryChannel final : public Sink<Msg>, public Source<Msg> {
 public:
  explicit InMemoryChannel(size_t capacity = 1 << 16, bool keep_last_only = false)
      : capacity_(capacity), keep_last_only_(keep_last_only) {}

  Status Publish(const Msg& msg) override {
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (keep_last_only_) q_.clear();
      if (q_.size() >= capacity_) return Status::Unavailable("in-memory channel full");
      q_.push_back(msg);
    }
    cv_.notify_all();
    return Status::Ok();
  }

  StatusOr<size_t> Take(std::vector<Msg>* out, size_t max, Duration timeout) override {
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait_for(lock, std::min<Duration>(timeout, std::chrono::hours(24 * 365)),
                 [&] { return !q_.empty() || interrupted_; });
    interrupted_ = false;
    size_t n = 0;
    while (n < max && !q_.empty()) {
      out->push_back(std::move(q_.front()));
      q_.pop_front();
      ++n;
    }
    return n;
  }

  void Interrupt() override {
    {
      std::lock_guard<std::mutex> lock(mu_);
      interrupted_ = true;
    }
    cv_.notify_all();
  }

  size_t size() const {
    std::lock_guard<std::mutex> lock(mu_);
    return q_.size();
  }

 private:
  const size_t capacity_;
  const bool keep_last_only_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Msg> q_;
  bool interrupted_ = false;
};

}  // namespace truav::dds
