// Type-erased client; use ServiceClient<Service> (client.h) instead.
#pragma once

#include <memory>
#include <vector>

#include "vertebra/service/node.h"
#include "vertebra/service/service_types.h"

namespace vertebra::service::detail {

class ClientCore {
 public:
  // Called exactly once per call: with Ok and the response (valid only during
  // the call; the callee may move from it), or with an error and nullptr.
  // Runs on a DDS listener thread, the client's timer thread or the caller's
  // thread; it must not block and must not throw (it is guarded anyway).
  using Completion = std::function<void(const Status& status, void* response)>;

  static Result<std::unique_ptr<ClientCore>> Create(std::shared_ptr<Node> node, ServiceTypeOps ops,
                                                    ClientOptions options);
  virtual ~ClientCore() = default;

  // `request` is a sample of the request type; its `target` is overwritten
  // with the resolved server instance.
  virtual void Call(std::shared_ptr<void> request, const CallOptions& options, Completion done) = 0;

  virtual const std::string& client_id() const = 0;
  virtual std::vector<ServerInfo> servers() const = 0;
  // Blocks until a server matching `target` is ready or `timeout` passes.
  virtual bool WaitForServer(const std::string& target, std::chrono::milliseconds timeout) const = 0;
  virtual ClientStats stats() const = 0;
};

}  // namespace vertebra::service::detail
