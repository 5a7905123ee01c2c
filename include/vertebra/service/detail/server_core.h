// Type-erased server; use ServiceServer<Service> (server.h) instead.
#pragma once

#include <memory>

#include "vertebra/service/node.h"
#include "vertebra/service/service_types.h"

namespace vertebra::service::detail {

class ServerCore {
 public:
  // Fills `response` (created by the response TypeSupport) from `request`.
  // Runs on the server's dispatch thread; exceptions are caught by the core.
  using Handler = std::function<Status(const void* request, void* response)>;

  static Result<std::unique_ptr<ServerCore>> Create(std::shared_ptr<Node> node, ServiceTypeOps ops,
                                                    ServerOptions options, Handler handler);
  virtual ~ServerCore() = default;

  virtual const std::string& name() const = 0;
  virtual const std::string& instance() const = 0;
  virtual ServerStats stats() const = 0;
};

}  // namespace vertebra::service::detail
