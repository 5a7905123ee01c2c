// Type-erased server; use ServiceServer<Service> (server.h) instead.
#pragma once

#include <memory>

#include "vertebra/service/node.h"
#include "vertebra/service/service_types.h"

namespace vertebra::service::detail {

class ReplyState;  // server_core.cpp

// The right to answer one request, exactly once, from any thread. Copies
// share that right: the first Send wins, later ones return false. When the
// last copy goes away unanswered, the client gets kInternal ("the server
// dropped the request") so that no call is left hanging until its timeout.
// After the server is destroyed, Send does nothing and returns false.
class PendingReply {
 public:
  PendingReply() = default;
  explicit PendingReply(std::shared_ptr<ReplyState> state) : state_(std::move(state)) {}

  // Fills the reply info of `response` (a sample of the response type) from
  // `status` and writes it. Thread-safe. False if already sent, the server is
  // gone, the client's reply reader never matched, or the write failed.
  bool Send(const Status& status, void* response) const;
  bool sent() const;
  bool valid() const { return state_ != nullptr; }
  // The requesting client: the GUID of the request's writer ("01.0f...|0.0.1.3").
  const std::string& client_id() const;

 private:
  std::shared_ptr<ReplyState> state_;
};

class ServerCore {
 public:
  // Fills `response` (created by the response TypeSupport) from `request`.
  // Runs on the server's dispatch thread; exceptions are caught by the core.
  using Handler = std::function<Status(const void* request, void* response)>;
  // Runs on the dispatch thread with the request (valid only during the call)
  // and the reply to send now or later, from any thread. Exceptions are
  // caught and answered with kInternal unless the reply was already sent.
  using AsyncHandler = std::function<void(const void* request, PendingReply reply)>;

  static Result<std::unique_ptr<ServerCore>> Create(std::shared_ptr<Node> node, ServiceTypeOps ops,
                                                    ServerOptions options, Handler handler);
  static Result<std::unique_ptr<ServerCore>> CreateAsync(std::shared_ptr<Node> node, ServiceTypeOps ops,
                                                         ServerOptions options, AsyncHandler handler);
  virtual ~ServerCore() = default;

  virtual const std::string& name() const = 0;
  virtual const std::string& instance() const = 0;
  virtual ServerStats stats() const = 0;
};

}  // namespace vertebra::service::detail
