// The value ranges the config schema declares on its fields ([(range) = "..."], options.proto),
// and their generic check: every number field set in a message, at any depth and in each element
// of a repeated field, against its field's range.
#pragma once

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "common/status.h"

namespace truav::config {

// A set of numbers bounded below and/or above, each bound admitted or not.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;  // lo itself is refused
  bool hi_open = false;  // hi itself is refused

  bool Contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  // What a refusal says, e.g. "must be in [1, 4096]", "must be in (0, 1]", "must be > 0".
  std::string Requirement() const;
};

// Parses the text of a (range) option: "[lo, hi]", "(lo, hi]", "[lo, hi)", "(lo, hi)",
// "> lo", ">= lo", "< hi" or "<= hi", with finite numbers and lo < hi (lo <= hi when both
// bounds are admitted). An error says what is wrong with `text`.
StatusOr<Range> ParseRange(const std::string& text);

// A field's dotted path from a root message ("sim.airframe.mass_kg"), resolved to descriptors.
using FieldPath = std::vector<const google::protobuf::FieldDescriptor*>;

// The field at `dotted` ("sim.airframe.mass_kg") under `root`, as its path of descriptors: each
// part but the last a singular message field, the last a value (not a message). An error names
// the path and the part that does not resolve.
StatusOr<FieldPath> ResolveField(const google::protobuf::Descriptor* root,
                                 const std::string& dotted);

// The field (range) of `field`, or nullptr when it declares none; an error (Internal, naming
// the field and the option's text) when the option does not parse or sits on a field that is
// not a number.
StatusOr<const Range*> RangeOf(const google::protobuf::FieldDescriptor* field);

// One field with a range, reachable from a root message.
struct FieldRange {
  std::string field;  // dotted path from the root, e.g. "learn.policy_net.hidden_width"
  FieldPath path;
  Range range;
};

// Every field reachable from `root` (through its message fields, depth first in field order)
// that declares a range; a message type used at two places gives two entries
// (learn.policy_net.hidden_width and learn.value_net.hidden_width). An error when a range does
// not parse or sits on a field that is not a number.
StatusOr<std::vector<FieldRange>> RangesUnder(const google::protobuf::Descriptor* root);

// Checks every number field set in `m`, recursively into the messages set in it and into each
// element of its repeated fields, against its range. The first value outside gives
// InvalidArgument "<where>: <path>: <requirement> (got <value>)", with <path> dotted from `m`
// (a repeated element as "name[i]") and <where> = `locate(path)`; `path` holds the fields down to
// the value, or for a value inside a repeated field down to the message that holds that field.
// A range that does not parse gives Internal (see RangeOf).
Status CheckRanges(const google::protobuf::Message& m,
                   const std::function<std::string(const FieldPath&)>& locate);

}  // namespace truav::config
