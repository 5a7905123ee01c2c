// Internal: writes a whole file or nothing (a temporary beside it, renamed
// into place), so a reader never sees a half-written plan or report.
#pragma once

#include <string>

#include "vertebra/common/status.h"

namespace vertebra::internal {

Status WriteFileAtomically(const std::string& path, const std::string& contents);

}  // namespace vertebra::internal
