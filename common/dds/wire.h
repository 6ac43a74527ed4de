// Conversion between the C++ messages (messages.h) and the idlc-generated C types
// (truav_msgs.h), and validation of received C samples. Used by Publisher/Subscriber; public so
// that tests and tools can build raw (possibly malformed) samples and check the validator.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "common/dds/messages.h"
#include "truav_msgs.h"

namespace truav::dds {

// Why a received sample was dropped.
enum class RejectReason {
  kSchemaVersion = 0,  // schema_version is not kSchemaVersion
  kSizes,              // obs_dim/act_dim differ, or array lengths inconsistent or over limits
  kNonFinite,          // NaN or infinity in a floating-point field
  kRunTag,             // run_tag is not this subscriber's run
  kChecksum,           // PolicyWeights.checksum does not match the policy bytes
  kInvalidValue,       // a field out of its domain (unknown step flag, success not 0/1, ...)
  kPayload,            // PolicyWeights: the reader's payload check refused the policy bytes
};
inline constexpr int kNumRejectReasons = 7;
const char* RejectReasonName(RejectReason reason);

struct Rejection {
  RejectReason reason;
  std::string detail;  // which field and value, for the log
};

// Wire<Msg>: the C type and conversions of one message type.
//   ToWire(msg, run_tag, now_ns, &c): fills c for writing; c borrows msg's arrays and strings
//     (valid while msg is alive and unchanged; never free c). Stamps schema version, sizes and
//     run tag; timestamp_ns = msg's or now_ns when 0; PolicyWeights.checksum computed when 0.
//   Validate(c, run_tag): nullopt when c is acceptable to a reader of run_tag.
//   FromWire(c, &msg): copies a validated sample into msg.
template <class Msg>
struct Wire;

template <>
struct Wire<Segment> {
  using C = truav_msg_Segment;
  static constexpr TopicKind kKind = TopicKind::kSegments;
  static const dds_topic_descriptor_t* Descriptor() { return &truav_msg_Segment_desc; }
  static void ToWire(const Segment& m, std::string_view run_tag, int64_t now_ns, C* c);
  static std::optional<Rejection> Validate(const C& c, std::string_view run_tag);
  static void FromWire(const C& c, Segment* m);
};

template <>
struct Wire<PolicyWeights> {
  using C = truav_msg_PolicyWeights;
  static constexpr TopicKind kKind = TopicKind::kWeights;
  static const dds_topic_descriptor_t* Descriptor() { return &truav_msg_PolicyWeights_desc; }
  static void ToWire(const PolicyWeights& m, std::string_view run_tag, int64_t now_ns, C* c);
  static std::optional<Rejection> Validate(const C& c, std::string_view run_tag);
  static void FromWire(const C& c, PolicyWeights* m);
};

template <>
struct Wire<ActorStatus> {
  using C = truav_msg_ActorStatus;
  static constexpr TopicKind kKind = TopicKind::kActorStatus;
  static const dds_topic_descriptor_t* Descriptor() { return &truav_msg_ActorStatus_desc; }
  static void ToWire(const ActorStatus& m, std::string_view run_tag, int64_t now_ns, C* c);
  static std::optional<Rejection> Validate(const C& c, std::string_view run_tag);
  static void FromWire(const C& c, ActorStatus* m);
};

template <>
struct Wire<LearnerMetrics> {
  using C = truav_msg_LearnerMetrics;
  static constexpr TopicKind kKind = TopicKind::kLearnerMetrics;
  static const dds_topic_descriptor_t* Descriptor() { return &truav_msg_LearnerMetrics_desc; }
  static void ToWire(const LearnerMetrics& m, std::string_view run_tag, int64_t now_ns, C* c);
  static std::optional<Rejection> Validate(const C& c, std::string_view run_tag);
  static void FromWire(const C& c, LearnerMetrics* m);
};

}  // namespace truav::dds
