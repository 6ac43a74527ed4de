#include "common/policy/policy_file.h"

#include <fstream>
#include <sstream>

#include "common/atomic_file.h"
#include "truav/checkpoint.pb.h"

namespace truav::policy {

uint64_t Fnv1a64(const std::string& bytes) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

uint32_t FormatVersion(const std::string& kind) {
  if (kind == kPolicyKind) return kPolicyFormatVersion;
  if (kind == kLearnerKind) return kLearnerFormatVersion;
  return 0;
}

namespace {

const char* KindName(const std::string& kind) {
  return kind == kPolicyKind ? "a policy file" : "a learner checkpoint";
}

}  // namespace

std::string WrapPayload(const std::string& kind, const std::string& payload) {
  learn::Envelope e;
  e.set_kind(kind);
  e.set_format_version(FormatVersion(kind));
  e.set_payload(payload);
  e.set_checksum(Fnv1a64(payload));
  return e.SerializeAsString();
}

StatusOr<Unwrapped> Unwrap(const std::string& bytes, const std::string& name) {
  learn::Envelope e;
  if (!e.ParseFromString(bytes)) {
    return Status::Corruption("{}: not a truav checkpoint (cannot parse; truncated or corrupt?)",
                              name);
  }
  // The version before the checksum: a later version may guard its payload differently.
  if (const uint32_t newest = FormatVersion(e.kind()); newest != 0) {
    if (e.format_version() == 0) {
      return Status::Corruption(
          "{}: {} without a format version (damaged, or not written by truav)", name,
          KindName(e.kind()));
    }
    if (e.format_version() > newest) {
      return Status::InvalidArgument(
          "{}: {} of format version {}, newer than this build reads (versions 1 to {}): it was "
          "written by a newer truav",
          name, KindName(e.kind()), e.format_version(), newest);
    }
  }
  if (Fnv1a64(e.payload()) != e.checksum()) {
    return Status::Corruption("{}: checksum mismatch (file corrupt)", name);
  }
  return Unwrapped{e.kind(), e.format_version(), std::move(*e.mutable_payload())};
}

StatusOr<std::string> UnwrapKind(const std::string& bytes, const std::string& kind,
                                 const std::string& name) {
  ASSIGN_OR_RETURN(Unwrapped u, Unwrap(bytes, name));
  if (u.kind != kind) {
    return Status::InvalidArgument("{}: holds '{}', expected '{}'", name, u.kind, kind);
  }
  return std::move(u.payload);
}

StatusOr<std::string> ReadFileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::NotFound("{}: cannot open", path);
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return Status::Unavailable("{}: read error", path);
  return ss.str();
}

std::string EncodePolicy(const Policy& policy) {
  return WrapPayload(kPolicyKind, policy.ToProto().SerializeAsString());
}

namespace {

StatusOr<Policy> PolicyFromPayload(const std::string& payload, const std::string& name) {
  learn::PolicyState p;
  if (!p.ParseFromString(payload)) return Status::Corruption("{}: bad policy payload", name);
  StatusOr<Policy> policy = Policy::FromProto(p);
  if (!policy.ok()) return policy.status().WithPrefix(name);
  return policy;
}

}  // namespace

StatusOr<Policy> DecodePolicy(const std::string& bytes, const std::string& name) {
  ASSIGN_OR_RETURN(const std::string payload, UnwrapKind(bytes, kPolicyKind, name));
  return PolicyFromPayload(payload, name);
}

Status SavePolicy(const Policy& policy, const std::string& path) {
  return WriteFileAtomically(path, EncodePolicy(policy));
}

StatusOr<Policy> LoadPolicy(const std::string& path) {
  ASSIGN_OR_RETURN(const std::string bytes, ReadFileBytes(path));
  return DecodePolicy(bytes, path);
}

StatusOr<Policy> LoadAnyPolicy(const std::string& path) {
  ASSIGN_OR_RETURN(const std::string bytes, ReadFileBytes(path));
  ASSIGN_OR_RETURN(Unwrapped u, Unwrap(bytes, path));
  if (u.kind == kPolicyKind) return PolicyFromPayload(u.payload, path);
  if (u.kind == kLearnerKind) {
    learn::LearnerState state;
    if (!state.ParseFromString(u.payload)) {
      return Status::Corruption("{}: bad learner payload", path);
    }
    StatusOr<Policy> policy = Policy::FromProto(state.policy());
    if (!policy.ok()) return policy.status().WithPrefix(path + ": learner checkpoint's policy");
    return policy;
  }
  return Status::InvalidArgument(
      "{}: holds '{}', neither a policy ('{}') nor a learner checkpoint "
      "('{}')",
      path, u.kind, kPolicyKind, kLearnerKind);
}

}  // namespace truav::policy
