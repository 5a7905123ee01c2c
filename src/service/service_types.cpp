#include "vertebra/service/service_types.h"

#include <cctype>

namespace vertebra::service {

Status ValidateServerName(const std::string& name) {
  if (name.empty() || name.size() > 64) {
    return InvalidArgument("server name '" + name + "': expected 1..64 characters, got " +
                           std::to_string(name.size()));
  }
  if (name == kAnyServer) return InvalidArgument("server name 'any' is reserved for \"any server\"");
  for (char c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-')) {
      return InvalidArgument("server name '" + name + "': character '" + std::string(1, c) +
                             "' is not one of [A-Za-z0-9_.-]");
    }
  }
  return Status::Ok();
}

Status ReplyStatus(const ReplyInfo& header) {
  if (header.status() == 0) return Status::Ok();
  const int max_code = static_cast<int>(StatusCode::kDeadlineExceeded);
  const StatusCode code = (header.status() > 0 && header.status() <= max_code)
                              ? static_cast<StatusCode>(header.status())
                              : StatusCode::kInternal;
  return Status(code, "server '" + header.server_name() + "': " + header.error());
}

}  // namespace vertebra::service
