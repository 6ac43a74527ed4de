// The files truav keeps: a learn::Envelope (kind, format version, payload, FNV-1a checksum)
// around a serialised payload. A policy file (kind "truav.policy") holds a PolicyState; a learner
// checkpoint (kind "truav.learner", written by the learner) holds a LearnerState, whose policy
// this unit can read too. Loading refuses unreadable, truncated or corrupted files, the wrong
// kind, a format version newer than this build's and contents that do not fit, with a message
// that starts with the file's name: kNotFound for a file that cannot be opened, kCorruption for
// damaged bytes (a missing version among them), kInvalidArgument for a valid file of the wrong
// kind, of a newer version, or with contents that do not fit.
//
// Format versions are counted per kind (the rules: common/proto/truav/checkpoint.proto). A file
// of any version from 1 to this build's is read, an older payload upgraded in memory by its
// reader (Learner::FromProto fills the defaults of config fields added since); a newer one is
// refused, naming both versions. Writing always writes this build's version.
#pragma once

#include <cstdint>
#include <string>

#include "common/policy/policy.h"
#include "common/status.h"

namespace truav::policy {

inline constexpr char kPolicyKind[] = "truav.policy";
inline constexpr char kLearnerKind[] = "truav.learner";

// PolicyState: 1 (unchanged since formats were versioned; also the weights on the wire).
inline constexpr uint32_t kPolicyFormatVersion = 1;
// LearnerState: 2. Version 1 is the state before formats had versions; version 2 adds
// training_time_s (0 in a version 1 file) and a config of config format 2 (a version 1 file's
// config lacks learn.final_learning_rate_fraction, which the reader fills with its default);
// version 3 adds adaptive_learning_rate (with learn.desired_kl) and a config of config format 3.
inline constexpr uint32_t kLearnerFormatVersion = 3;

// The format version this build writes (and the newest it reads) for `kind`; 0 for a kind it
// does not know.
uint32_t FormatVersion(const std::string& kind);

// A file's bytes: `payload` in the envelope of `kind`, with this build's format version of that
// kind and the payload's checksum.
std::string WrapPayload(const std::string& kind, const std::string& payload);

// An envelope's kind, format version and payload, after its version (for a kind this build
// knows: from 1 to FormatVersion(kind)) and its checksum were checked. The caller refuses a kind
// it does not expect.
struct Unwrapped {
  std::string kind;
  uint32_t format_version = 0;
  std::string payload;
};
StatusOr<Unwrapped> Unwrap(const std::string& bytes, const std::string& name);
// The payload of an envelope that must hold `kind`.
StatusOr<std::string> UnwrapKind(const std::string& bytes, const std::string& kind,
                                 const std::string& name);

// The whole file.
StatusOr<std::string> ReadFileBytes(const std::string& path);

// The bytes of a policy file holding `policy`, and their inverse; `name` prefixes errors.
std::string EncodePolicy(const Policy& policy);
StatusOr<Policy> DecodePolicy(const std::string& bytes, const std::string& name);

// Writes atomically (temporary file, then rename).
Status SavePolicy(const Policy& policy, const std::string& path);
StatusOr<Policy> LoadPolicy(const std::string& path);

// The policy of a policy file or of a learner checkpoint, chosen by the file's kind (read once);
// errors name the file and what it holds.
StatusOr<Policy> LoadAnyPolicy(const std::string& path);

// FNV-1a 64 of the bytes.
uint64_t Fnv1a64(const std::string& bytes);

}  // namespace truav::policy
