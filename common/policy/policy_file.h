// The files truav keeps: a learn::Envelope (kind, format version, payload, FNV-1a checksum)
// around a serialised payload. A policy file (kind "truav.policy") holds a PolicyState; a learner
// checkpoint (kind "truav.learner", written by the learner) holds a LearnerState, whose policy
// this unit can read too. Loading refuses unreadable, truncated or corrupted files, the wrong
// kind, an unknown version and contents that do not fit, with a message that starts with the
// file's name: kNotFound for a file that cannot be opened, kCorruption for damaged bytes,
// kInvalidArgument for a valid file of the wrong kind or contents that do not fit.
#pragma once

#include <cstdint>
#include <string>

#include "common/policy/policy.h"
#include "common/status.h"

namespace truav::policy {

inline constexpr uint32_t kCheckpointFormatVersion = 1;

inline constexpr char kPolicyKind[] = "truav.policy";
inline constexpr char kLearnerKind[] = "truav.learner";

// A file's bytes: `payload` in the envelope of `kind`, with this build's format version and the
// payload's checksum.
std::string WrapPayload(const std::string& kind, const std::string& payload);

// An envelope's kind and payload, after its checksum and version were checked.
struct Unwrapped {
  std::string kind;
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
