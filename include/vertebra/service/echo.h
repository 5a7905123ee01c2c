// The Echo service (idl/vertebra_msgs/srv/Echo.srv): the minimal real service that exercises
// the service layer end to end. vertebra-echo-server serves it.
#pragma once

#include <atomic>
#include <memory>

#include "vertebra_msgs/srv/EchoPubSubTypes.h"
#include "vertebra/service/client.h"
#include "vertebra/service/server.h"

namespace vertebra::service {

struct EchoService {
  using Request = vertebra_msgs::srv::Echo_Request;
  using Response = vertebra_msgs::srv::Echo_Response;
  using RequestPubSubType = vertebra_msgs::srv::Echo_RequestPubSubType;
  using ResponsePubSubType = vertebra_msgs::srv::Echo_ResponsePubSubType;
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
