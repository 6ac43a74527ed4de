// Where the learner gets experience from: an in-process set of environments (EnvSource) or, in
// the distributed setting, actors over DDS. The training loop sees only this interface.
#pragma once

#include "common/policy/policy.h"
#include "common/status.h"
#include "learner/segment.h"

namespace truav::learner {

class ExperienceSource {
 public:
  virtual ~ExperienceSource() = default;
  // Fills *out with the next batch of segments, gathered by `policy` or (for a source whose
  // actors lag) a recent version of it, each segment recording the version that acted. `policy`
  // need only live for the call. Returns an error when no experience can be produced (e.g. the
  // transport failed); *out is then unspecified.
  virtual Status Collect(const policy::Policy& policy, SegmentBatch* out) = 0;
};

}  // namespace truav::learner
