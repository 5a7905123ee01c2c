// The one way Vertebra reads an input file. Only regular files are
// read (a device, FIFO, socket or directory is refused before it is opened for
// reading), and a file larger than `max_bytes` is refused without reading it.
// Limits per file kind: include/vertebra/common/limits.h.
#pragma once

#include <cstddef>
#include <string>

#include "vertebra/common/status.h"

namespace vertebra {

// `what` names the kind of file in messages ("URDF", "role file", ...):
//   "role file '/dev/zero': not a regular file (a character device)".
// Missing or unreadable files give NotFound, everything else InvalidArgument.
Status ReadRegularFile(const std::string& path, std::size_t max_bytes, const std::string& what,
                       std::string* contents);

}  // namespace vertebra
