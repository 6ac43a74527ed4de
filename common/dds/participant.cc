#include "common/dds/participant.h"

#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>

#include <spdlog/spdlog.h>

#include "common/dds/security.h"

namespace truav::dds {

Status DdsError(const std::string& what, dds_return_t rc) {
  return Status::Unavailable("{}: {} ({})", what, dds_strretcode(rc), rc);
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
      return Status::Unavailable("DDS domain {} already exists in this process with another configuration", id);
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
  RETURN_IF_ERROR(CheckRunTag(options.run_tag));
  if (options.domain_id > 230)
    return Status::InvalidArgument("DDS domain id {} out of range [0, 230]", options.domain_id);
  const bool explicit_domain = !options.config.empty();
  // A secured configuration: name a missing or malformed security file here, as Cyclone's own
  // report does not always name it.
  const char* env_uri = std::getenv("CYCLONEDDS_URI");
  const std::string effective = explicit_domain ? options.config : (env_uri ? env_uri : "");
  const bool secured = HasSecurity(effective);
  if (secured) {
    RETURN_IF_ERROR(CheckSecurityFiles(effective));
  }
  if (explicit_domain) {
    RETURN_IF_ERROR(AcquireDomain(options.domain_id, options.config));
  }
  dds_qos_t* qos = dds_create_qos();
  if (!options.user_data.empty())
    dds_qset_userdata(qos, options.user_data.data(), options.user_data.size());
  const dds_entity_t p = dds_create_participant(options.domain_id, qos, nullptr);
  dds_delete_qos(qos);
  if (p < 0) {
    if (explicit_domain) ReleaseDomain(options.domain_id);
    return DdsError("creating DDS participant on domain " + std::to_string(options.domain_id) +
                        (secured ? " with DDS Security (check the certificates, their validity "
                                   "dates, the signatures of governance and permissions, and "
                                   "that both cover this domain; Cyclone logs the reason on "
                                   "stderr)"
                                 : " (check CYCLONEDDS_URI; Cyclone logs configuration errors on "
                                   "stderr)"),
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

namespace {

std::string GuidHex(const dds_guid_t& g) {
  static const char* kHex = "0123456789abcdef";
  std::string out;
  for (uint8_t b : g.v) {
    out.push_back(kHex[b >> 4]);
    out.push_back(kHex[b & 15]);
  }
  return out;
}

}  // namespace

StatusOr<std::unique_ptr<ParticipantDiscovery>> ParticipantDiscovery::Create(
    std::shared_ptr<Participant> participant) {
  if (!participant) return Status::Unavailable("ParticipantDiscovery::Create: no participant");
  std::unique_ptr<ParticipantDiscovery> d(new ParticipantDiscovery());
  d->participant_ = participant;
  dds_return_t rc = dds_get_guid(participant->handle(), &d->self_);
  if (rc < 0) return DdsError("getting participant GUID", rc);
  d->reader_ = dds_create_reader(participant->handle(), DDS_BUILTIN_TOPIC_DCPSPARTICIPANT,
                                 nullptr, nullptr);
  if (d->reader_ < 0) return DdsError("creating DCPSParticipant reader", d->reader_);
  return d;
}

ParticipantDiscovery::~ParticipantDiscovery() {
  if (reader_ > 0) dds_delete(reader_);
}

StatusOr<std::vector<DiscoveredParticipant>> ParticipantDiscovery::Alive() {
  constexpr size_t kMax = 1024;
  std::vector<void*> buf(kMax, nullptr);
  std::vector<dds_sample_info_t> info(kMax);
  const dds_return_t n =
      dds_read_mask(reader_, buf.data(), info.data(), kMax, kMax,
                    DDS_ANY_SAMPLE_STATE | DDS_ANY_VIEW_STATE | DDS_ALIVE_INSTANCE_STATE);
  if (n < 0) return DdsError("reading DCPSParticipant", n);
  std::vector<DiscoveredParticipant> out;
  for (int32_t i = 0; i < n; ++i) {
    if (!info[i].valid_data) continue;
    const auto* p = static_cast<const dds_builtintopic_participant_t*>(buf[i]);
    DiscoveredParticipant dp;
    dp.guid = GuidHex(p->key);
    dp.self = std::memcmp(p->key.v, self_.v, sizeof self_.v) == 0;
    void* ud = nullptr;
    size_t sz = 0;
    if (p->qos != nullptr && dds_qget_userdata(p->qos, &ud, &sz) && ud != nullptr) {
      dp.user_data.assign(static_cast<const char*>(ud), sz);
      dds_free(ud);
    }
    out.push_back(std::move(dp));
  }
  const dds_return_t rc = dds_return_loan(reader_, buf.data(), n);
  if (rc < 0) return DdsError("returning DCPSParticipant loan", rc);
  return out;
}

}  // namespace truav::dds
