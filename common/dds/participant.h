// A DDS domain participant for one truav run: domain id + run tag (+ optionally an explicit Cyclone
// configuration for this process). Publishers and subscribers (pubsub.h) are created from it and
// keep it alive. Creation errors are Status values carrying the DDS return code text.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/dds/messages.h"
#include "common/status.h"

namespace truav::dds {

struct ParticipantOptions {
  uint32_t domain_id = 0;  // DDS domain; runs on one host with different domains never meet
  std::string run_tag;     // [A-Za-z0-9_]{1,64}; part of every topic name and of every sample
  // Cyclone configuration for this domain in this process (XML text or "file:///path.xml", as
  // accepted by dds_create_domain), overriding CYCLONEDDS_URI. Empty: Cyclone reads
  // CYCLONEDDS_URI (see UseDefaultConfigIfUnset in config.h). All participants of one domain in
  // one process must agree on it (the first one creates the domain).
  std::string config;
  // Shown to other participants (DCPSParticipant user_data), e.g. "truav-actor 3"; optional.
  std::string user_data;
};

class Participant {
 public:
  // Errors: bad run tag or domain id, a domain that cannot be created with options.config, and,
  // when the configuration has a <Security> block, a security file that is missing or malformed
  // (named in the message; CheckSecurityFiles in security.h) or rejected by Cyclone.
  static StatusOr<std::shared_ptr<Participant>> Create(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  dds_entity_t handle() const { return participant_; }
  uint32_t domain_id() const { return options_.domain_id; }
  const std::string& run_tag() const { return options_.run_tag; }
  std::string topic_name(TopicKind kind) const { return TopicName(options_.run_tag, kind); }

 private:
  Participant(ParticipantOptions options, dds_entity_t participant, bool owns_domain_ref)
      : options_(std::move(options)), participant_(participant), domain_ref_(owns_domain_ref) {}
  ParticipantOptions options_;
  dds_entity_t participant_;
  bool domain_ref_;  // holds a reference on an explicitly created domain
};

// A participant seen through DDS's built-in DCPSParticipant topic (this process's included).
struct DiscoveredParticipant {
  std::string guid;       // 32 hex digits
  std::string user_data;  // ParticipantOptions::user_data of that participant ("" if none)
  bool self = false;      // the Participant this discovery was created from
};

// Who is in the domain (all runs: filter on user_data), for truav-monitor and tests.
class ParticipantDiscovery {
 public:
  static StatusOr<std::unique_ptr<ParticipantDiscovery>> Create(
      std::shared_ptr<Participant> participant);
  ~ParticipantDiscovery();
  // The participants currently alive (discovered and not yet lost: a killed process disappears
  // after the lease duration, 5 s in deploy/cyclonedds-local.xml). Does not wait.
  StatusOr<std::vector<DiscoveredParticipant>> Alive();

 private:
  ParticipantDiscovery() = default;
  std::shared_ptr<Participant> participant_;
  dds_entity_t reader_ = 0;
  dds_guid_t self_{};
};

// "<what>: <dds_strretcode(rc)> (<rc>)" as an error Status.
Status DdsError(const std::string& what, dds_return_t rc);

}  // namespace truav::dds
