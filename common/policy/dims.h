// The sizes where the learner meets the environment: the policy's input is the observation of
// Eq. 10 and its output the four throttles, both defined in common/sim/observation.h.
#pragma once

#include "common/sim/observation.h"

namespace truav::policy {

using sim::kActDim;
using sim::kObsDim;

}  // namespace truav::policy
