// ServiceClient<Service>: calls one service (traits as in server.h).
//
// Calls are asynchronous and thread-safe; any number may be in flight. Each
// call completes exactly once:
//   - Ok with the reply (whose info.status may still carry the server's
//     error: see ReplyStatus());
//   - kUnavailable if no matching server was ready within
//     min(CallOptions.timeout, ClientOptions.discovery_timeout);
//   - kDeadlineExceeded if the reply did not arrive within CallOptions.timeout;
//   - kUnavailable with a message starting kServerLostPrefix if the server
//     went away with the call in flight (noticed within about 2.5 s);
//   - kInvalidArgument for a bad target or timeout; kInternal if DDS refused the write.
// The wire protocol is rmw_fastrtps's (idl/README.md): the request is written
// with the client's reply-reader GUID in its related_sample_identity write
// parameter, the server answers with related_sample_identity = the request's
// sample identity, and replies are matched to calls by it (every client's
// reply reader sees every reply of the service; others' are dropped).
// How "any" picks one server: see src/service/client_core.cpp (top comment).
#pragma once

#include <future>
#include <memory>

#include "vertebra/service/detail/client_core.h"
#include "vertebra/service/service_ops.h"

namespace vertebra::service {

template <typename Service>
class ServiceClient {
 public:
  using Request = typename Service::Request;
  using Response = typename Service::Response;
  using Callback = std::function<void(Result<Response>)>;

  static Result<std::unique_ptr<ServiceClient>> Create(std::shared_ptr<Node> node, ClientOptions options = {}) {
    auto core = detail::ClientCore::Create(std::move(node), MakeServiceTypeOps<Service>(), options);
    if (!core.ok()) return core.status();
    return std::unique_ptr<ServiceClient>(new ServiceClient(std::move(core).value()));
  }

  // `done` runs on a DDS or client thread: keep it short, do not block.
  void CallAsync(Request request, const CallOptions& options, Callback done) {
    auto shared = std::make_shared<Request>(std::move(request));
    core_->Call(std::move(shared), options, [done = std::move(done)](const Status& status, void* response) {
      if (!status.ok()) return done(status);
      done(Result<Response>(std::move(*static_cast<Response*>(response))));
    });
  }

  // The future is always satisfied (at the latest when the timeout expires or
  // the client is destroyed).
  std::future<Result<Response>> CallAsync(Request request, const CallOptions& options = {}) {
    auto promise = std::make_shared<std::promise<Result<Response>>>();
    auto future = promise->get_future();
    CallAsync(std::move(request), options, [promise](Result<Response> result) { promise->set_value(std::move(result)); });
    return future;
  }

  // Blocks for at most about options.timeout.
  Result<Response> Call(Request request, const CallOptions& options = {}) {
    return CallAsync(std::move(request), options).get();
  }

  // Waits until a server matching `target` (kAnyServer or a name) is ready.
  bool WaitForServer(const std::string& target, std::chrono::milliseconds timeout) const {
    return core_->WaitForServer(target, timeout);
  }
  std::vector<ServerInfo> servers() const { return core_->servers(); }
  const std::string& client_id() const { return core_->client_id(); }
  ClientStats stats() const { return core_->stats(); }

 private:
  explicit ServiceClient(std::unique_ptr<detail::ClientCore> core) : core_(std::move(core)) {}
  std::unique_ptr<detail::ClientCore> core_;
};

}  // namespace vertebra::service
