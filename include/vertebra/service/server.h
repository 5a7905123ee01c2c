// ServiceServer<Service>: answers requests of one service on a Node.
//
// `Service` is a traits struct (see echo.h):
//   using Request = vertebra_msgs::srv::<Name>_Request;    // has `string target`
//   using Response = vertebra_msgs::srv::<Name>_Response;  // has `ReplyInfo info`
//   using RequestPubSubType = ...; using ResponsePubSubType = ...;  // fastddsgen
//   static constexpr const char* kName = "<pkg>/<name>";  // ROS 2 service name
//
// Requests are taken on the server's own dispatch thread (never a DDS thread)
// and handed to the handler one at a time, in arrival order. The handler fills
// the response body; the server fills its `info` (server name and instance,
// status = the handler's Status, error message). A handler that throws
// produces a kInternal reply; nothing escapes into DDS.
//
// CreateAsync takes a handler that gets a Responder instead of filling the
// response in place: it may answer at once or hand the Responder to another
// thread (a worker pool) and answer later. Requests keep being taken while
// earlier ones are pending. A Responder dropped unanswered sends kInternal.
#pragma once

#include <memory>

#include "vertebra/service/detail/server_core.h"
#include "vertebra/service/service_ops.h"

namespace vertebra::service {

// The right to answer one request (copyable; the first Reply wins).
template <typename Service>
class Responder {
 public:
  using Response = typename Service::Response;
  Responder() = default;
  explicit Responder(detail::PendingReply reply) : reply_(std::move(reply)) {}
  // Sends `response` with its info filled from `status` (any thread). False
  // if already answered, the server is gone, or the client is unreachable.
  bool Reply(const Status& status, Response response = Response()) const {
    return reply_.Send(status, &response);
  }
  bool answered() const { return reply_.sent(); }
  bool valid() const { return reply_.valid(); }
  const std::string& client_id() const { return reply_.client_id(); }

 private:
  detail::PendingReply reply_;
};

template <typename Service>
class ServiceServer {
 public:
  using Request = typename Service::Request;
  using Response = typename Service::Response;
  // `response` starts value-initialized; its info is overwritten after the call.
  using Handler = std::function<Status(const Request& request, Response& response)>;
  // `request` is valid only during the call: copy what a later reply needs.
  using AsyncHandler = std::function<void(const Request& request, Responder<Service> responder)>;

  static Result<std::unique_ptr<ServiceServer>> CreateAsync(std::shared_ptr<Node> node, ServerOptions options,
                                                            AsyncHandler handler) {
    if (!handler) return InvalidArgument("ServiceServer: handler is empty");
    auto erased = [handler = std::move(handler)](const void* request, detail::PendingReply reply) {
      handler(*static_cast<const Request*>(request), Responder<Service>(std::move(reply)));
    };
    auto core = detail::ServerCore::CreateAsync(std::move(node), MakeServiceTypeOps<Service>(),
                                                std::move(options), std::move(erased));
    if (!core.ok()) return core.status();
    return std::unique_ptr<ServiceServer>(new ServiceServer(std::move(core).value()));
  }

  // Starts serving: announces itself and answers requests whose target is
  // options.server_name or this instance, and untargeted requests it wins
  // the election for (server_core.cpp).
  static Result<std::unique_ptr<ServiceServer>> Create(std::shared_ptr<Node> node, ServerOptions options,
                                                       Handler handler) {
    if (!handler) return InvalidArgument("ServiceServer: handler is empty");
    auto erased = [handler = std::move(handler)](const void* request, void* response) -> Status {
      auto& typed = *static_cast<Response*>(response);
      typed = Response();
      return handler(*static_cast<const Request*>(request), typed);
    };
    auto core = detail::ServerCore::Create(std::move(node), MakeServiceTypeOps<Service>(), std::move(options),
                                           std::move(erased));
    if (!core.ok()) return core.status();
    return std::unique_ptr<ServiceServer>(new ServiceServer(std::move(core).value()));
  }

  const std::string& name() const { return core_->name(); }
  // "<participant guid prefix>/<name>": unique on the domain.
  const std::string& instance() const { return core_->instance(); }
  ServerStats stats() const { return core_->stats(); }

 private:
  explicit ServiceServer(std::unique_ptr<detail::ServerCore> core) : core_(std::move(core)) {}
  std::unique_ptr<detail::ServerCore> core_;
};

}  // namespace vertebra::service
