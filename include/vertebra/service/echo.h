// The Echo service (idl/Echo.idl): the minimal real service that exercises
// the service layer end to end. vertebra-echo-server serves it.
#pragma once

#include <atomic>
#include <memory>

#include "vertebra/idl/EchoPubSubTypes.h"
#include "vertebra/service/client.h"
#include "vertebra/service/server.h"

namespace vertebra::service {

struct EchoService {
  using Request = vertebra::srv::dds_::Echo_Request_;
  using Response = vertebra::srv::dds_::Echo_Response_;
  using RequestPubSubType = vertebra::srv::dds_::Echo_Request_PubSubType;
  using ResponsePubSubType = vertebra::srv::dds_::Echo_Response_PubSubType;
  static constexpr const char* kName = "vertebra/echo";
};

using EchoServer = ServiceServer<EchoService>;
using EchoClient = ServiceClient<EchoService>;

// Echoes text and number after sleeping request.delay_ms. Rejects, naming the
// field: text longer than kMaxEchoText, a non-finite number, delay_ms > 10000.
// response.server_request_count counts the requests handled before this one.
inline constexpr size_t kMaxEchoText = 1 << 20;
EchoServer::Handler MakeEchoHandler();

}  // namespace vertebra::service
