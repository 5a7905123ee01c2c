#include "vertebra/service/echo.h"

#include <cmath>
#include <thread>

namespace vertebra::service {

EchoServer::Handler MakeEchoHandler() {
  auto count = std::make_shared<std::atomic<uint64_t>>(0);
  return [count](const EchoService::Request& request, EchoService::Response& response) -> Status {
    response.server_request_count(count->fetch_add(1));
    if (request.text().size() > kMaxEchoText) {
      return InvalidArgument("Echo_Request.text: " + std::to_string(request.text().size()) +
                             " bytes, expected at most " + std::to_string(kMaxEchoText));
    }
    if (!std::isfinite(request.number())) {
      return InvalidArgument("Echo_Request.number: " + std::to_string(request.number()) + ", expected a finite value");
    }
    if (request.delay_ms() > 10000) {
      return InvalidArgument("Echo_Request.delay_ms: " + std::to_string(request.delay_ms()) +
                             ", expected at most 10000");
    }
    if (request.delay_ms() > 0) std::this_thread::sleep_for(std::chrono::milliseconds(request.delay_ms()));
    response.text(request.text());
    response.number(request.number());
    return Status::Ok();
  };
}

}  // namespace vertebra::service
