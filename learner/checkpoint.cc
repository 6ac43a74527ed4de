#include "learner/checkpoint.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/atomic_file.h"

namespace truav::learner {
namespace {

StatusOr<std::string> Unwrap(const std::string& bytes, const std::string& kind,
                             const std::string& name) {
  learn::Envelope e;
  if (!e.ParseFromString(bytes)) {
    return Status::Error(name + ": not a truav checkpoint (cannot parse; truncated or corrupt?)");
  }
  if (e.kind() != kind) {
    return Status::Error(name + ": holds '" + e.kind() + "', expected '" + kind + "'");
  }
  if (e.format_version() != kCheckpointFormatVersion) {
    return Status::Error(name + ": format version " + std::to_string(e.format_version()) +
                         ", this build reads " + std::to_string(kCheckpointFormatVersion));
  }
  if (Fnv1a64(e.payload()) != e.checksum()) {
    return Status::Error(name + ": checksum mismatch (file corrupt)");
  }
  return std::move(*e.mutable_payload());
}

StatusOr<std::string> ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error(path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return Status::Error(path + ": read error");
  return ss.str();
}

}  // namespace

uint64_t Fnv1a64(const std::string& bytes) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string WrapPayload(const std::string& kind, const std::string& payload) {
  learn::Envelope e;
  e.set_kind(kind);
  e.set_format_version(kCheckpointFormatVersion);
  e.set_payload(payload);
  e.set_checksum(Fnv1a64(payload));
  return e.SerializeAsString();
}

std::string EncodePolicy(const Policy& policy) {
  return WrapPayload(kPolicyKind, policy.ToProto().SerializeAsString());
}

std::string EncodeLearner(const Learner& learner) {
  return WrapPayload(kLearnerKind, learner.ToProto().SerializeAsString());
}

StatusOr<Policy> DecodePolicy(const std::string& bytes, const std::string& name) {
  StatusOr<std::string> payload = Unwrap(bytes, kPolicyKind, name);
  if (!payload.ok()) return payload.status();
  learn::PolicyState p;
  if (!p.ParseFromString(payload.value())) return Status::Error(name + ": bad policy payload");
  StatusOr<Policy> policy = Policy::FromProto(p);
  if (!policy.ok()) return Status::Error(name + ": " + policy.message());
  return policy;
}

StatusOr<Learner> DecodeLearner(const std::string& bytes, const std::string& name) {
  StatusOr<std::string> payload = Unwrap(bytes, kLearnerKind, name);
  if (!payload.ok()) return payload.status();
  learn::LearnerState p;
  if (!p.ParseFromString(payload.value())) return Status::Error(name + ": bad learner payload");
  StatusOr<Learner> learner = Learner::FromProto(p);
  if (!learner.ok()) return Status::Error(name + ": " + learner.message());
  return learner;
}

Status SavePolicy(const Policy& policy, const std::string& path) {
  return WriteFileAtomically(path, EncodePolicy(policy));
}

Status SaveLearner(const Learner& learner, const std::string& path) {
  return WriteFileAtomically(path, EncodeLearner(learner));
}

StatusOr<Policy> LoadPolicy(const std::string& path) {
  StatusOr<std::string> bytes = ReadFile(path);
  if (!bytes.ok()) return bytes.status();
  return DecodePolicy(bytes.value(), path);
}

StatusOr<Policy> LoadAnyPolicy(const std::string& path) {
  StatusOr<Policy> policy = LoadPolicy(path);
  if (policy.ok()) return policy;
  StatusOr<Learner> learner = LoadLearner(path);
  if (learner.ok()) return learner.value().policy();
  return Status::Error("--policy: refused as a policy file (" + policy.message() +
                       ") and as a learner checkpoint (" + learner.message() + ")");
}

StatusOr<Learner> LoadLearner(const std::string& path, const config::LearnConfig* expected) {
  StatusOr<std::string> bytes = ReadFile(path);
  if (!bytes.ok()) return bytes.status();
  StatusOr<Learner> learner = DecodeLearner(bytes.value(), path);
  if (!learner.ok() || expected == nullptr) return learner;
  const config::LearnConfig& c = learner.value().config();
  auto same = [](const config::Network& a, const config::Network& b) {
    return a.hidden_width() == b.hidden_width() && a.hidden_layers() == b.hidden_layers();
  };
  if (!same(c.policy_net(), expected->policy_net()) ||
      !same(c.value_net(), expected->value_net())) {
    return Status::Error(path + ": networks (policy " + std::to_string(c.policy_net().hidden_layers()) +
                         "x" + std::to_string(c.policy_net().hidden_width()) + ", value " +
                         std::to_string(c.value_net().hidden_layers()) + "x" +
                         std::to_string(c.value_net().hidden_width()) +
                         ") do not match the config's");
  }
  return learner;
}

}  // namespace truav::learner
