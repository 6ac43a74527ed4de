// truav-monitor's view of a run: the latest status of every actor, the learner's latest metrics
// and the run's participants (DDS built-in DCPSParticipant topic, user_data of
// proc::MakeUserData), rendered as a text table or a JSON snapshot. Not thread-safe.
#pragma once

#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/dds/messages.h"
#include "common/dds/participant.h"

namespace truav::monitor {

class MonitorView {
 public:
  using TimePoint = std::chrono::steady_clock::time_point;
  // actor_timeout_s: an actor whose last status is older is shown as not alive.
  MonitorView(uint32_t domain_id, std::string run_tag, double actor_timeout_s);

  void OnStatus(const dds::ActorStatus& s, TimePoint now);
  void OnMetrics(const dds::LearnerMetrics& m, TimePoint now);
  // The domain's participants now; only those of this run (user_data tag) are kept.
  void OnParticipants(const std::vector<dds::DiscoveredParticipant>& all);

  bool has_metrics() const { return metrics_.has_value(); }
  size_t num_actor_status() const { return actors_.size(); }
  // Participants of this run with user_data role == role.
  int participants_with_role(const std::string& role) const;

  // A table for a terminal: the learner's lines (progress, losses, segment counters, and a
  // "STALLED" line with the learner's reason while it waits, or when its metrics stop coming),
  // then one line per actor (with its rejected weights and failed segments).
  std::string Table(TimePoint now) const;
  // One JSON object (see monitor.cc for its fields), printed by Protobuf's JSON printer.
  std::string Json(TimePoint now) const;

 private:
  struct ActorEntry {
    dds::ActorStatus status;
    TimePoint received;
  };
  struct Member {
    std::string role, id, pid, host;
  };
  bool Alive(const ActorEntry& a, TimePoint now) const;

  uint32_t domain_id_;
  std::string run_tag_;
  std::chrono::steady_clock::duration actor_timeout_;
  std::map<uint32_t, ActorEntry> actors_;
  std::optional<dds::LearnerMetrics> metrics_;
  TimePoint metrics_received_{};
  std::vector<Member> members_;
};

}  // namespace truav::monitor
