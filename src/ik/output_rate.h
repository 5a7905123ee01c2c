// Internal to the IK layer: the output-rate check shared by PlanToJoints and
// ResampleSamples.
#pragma once

#include "vertebra/common/status.h"

namespace vertebra::internal {

// Output rate [Hz] over `span` [s]: limits::kMaxIkRate and limits::kMaxSamples.
// InvalidArgument naming "rate".
Status CheckRate(double rate_hz, double span);

}  // namespace vertebra::internal
