#include "common/dds/participant.h"

#include <map>
#include <mutex>

#include <spdlog/spdlog.h>

namespace truav::dds {

Status DdsError(const std::string& what, dds_return_t rc) {
  return Status::Error(what + ": " + dds_strretcode(rc) + " (" + std::to_string(rc) + ")");
}

namespace {

// Domains created explicitly (with a config) in this process, shared by the participants on them.
struct DomainRef {
  dds_entity_t handle = 0;
  std::string config;
  int refs = 0;
};
std::mutex g_domains_mu;
std::map<uint32_t, DomainRef>& Domains() {
  static std::map<uint32_t, DomainRef> domains;
  return domains;
}

Status AcquireDomain(uint32_t id, const std::string& config) {
  std::lock_guard<std::mutex> lock(g_domains_mu);
  auto& domains = Domains();
  auto it = domains.find(id);
  if (it != domains.end()) {
    if (it->second.config != config)
      return Status::Error("DDS domain " + std::to_string(id) +
                           " already exists in this process with another configuration");
    ++it->second.refs;
    return Status::Ok();
  }
  const dds_entity_t d = dds_create_domain(id, config.c_str());
  if (d < 0) {
    if (d == DDS_RETCODE_PRECONDITION_NOT_MET)
      return DdsError("DDS domain " + std::to_string(id) +
                          " already exists in this process (created without an explicit "
                          "configuration); cannot apply the configuration",
                      d);
    return DdsError("creating DDS domain " + std::to_string(id) +
                        " (check the configuration; Cyclone logs its errors on stderr)",
                    d);
  }
  domains[id] = DomainRef{d, config, 1};
  return Status::Ok();
}

void ReleaseDomain(uint32_t id) {
  std::lock_guard<std::mutex> lock(g_domains_mu);
  auto& domains = Domains();
  auto it = domains.find(id);
  if (it == domains.end()) return;
  if (--it->second.refs == 0) {
    dds_delete(it->second.handle);
    domains.erase(it);
  }
}

}  // namespace

StatusOr<std::shared_ptr<Participant>> Participant::Create(const ParticipantOptions& options) {
  if (Status s = CheckRunTag(options.run_tag); !s.ok()) return s;
  if (options.domain_id > 230)
    return Status::Error("DDS domain id " + std::to_string(options.domain_id) +
                         " out of range [0, 230]");
  const bool explicit_domain = !options.config.empty();
  if (explicit_domain) {
    if (Status s = AcquireDomain(options.domain_id, options.config); !s.ok()) return s;
  }
  dds_qos_t* qos = dds_create_qos();
  if (!options.user_data.empty())
    dds_qset_userdata(qos, options.user_data.data(), options.user_data.size());
  const dds_entity_t p = dds_create_participant(options.domain_id, qos, nullptr);
  dds_delete_qos(qos);
  if (p < 0) {
    if (explicit_domain) ReleaseDomain(options.domain_id);
    return DdsError("creating DDS participant on domain " + std::to_string(options.domain_id) +
                        " (check CYCLONEDDS_URI; Cyclone logs configuration errors on stderr)",
                    p);
  }
  spdlog::debug("dds: participant on domain {} for run '{}'", options.domain_id, options.run_tag);
  return std::shared_ptr<Participant>(new Participant(options, p, explicit_domain));
}

Participant::~Participant() {
  const dds_return_t rc = dds_delete(participant_);
  if (rc < 0) spdlog::warn("dds: deleting participant: {}", dds_strretcode(rc));
  if (domain_ref_) ReleaseDomain(options_.domain_id);
}

}  // namespace truav::dds
