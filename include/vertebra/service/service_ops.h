// Builds the type-erased ServiceTypeOps of a service traits struct.
#pragma once

#include "vertebra/service/service_types.h"

namespace vertebra::service {

template <typename Service>
ServiceTypeOps MakeServiceTypeOps() {
  using Request = typename Service::Request;
  using Response = typename Service::Response;
  static_assert(std::is_same_v<decltype(std::declval<Request&>().target()), std::string&>,
                "Service::Request needs a member 'string target' (empty: any server)");
  static_assert(std::is_same_v<decltype(std::declval<Response&>().info()), ReplyInfo&>,
                "Service::Response needs a member 'vertebra_msgs/ReplyInfo info'");
  ServiceTypeOps ops;
  ops.service_name = Service::kName;
  ops.request_type = eprosima::fastdds::dds::TypeSupport(new typename Service::RequestPubSubType());
  ops.response_type = eprosima::fastdds::dds::TypeSupport(new typename Service::ResponsePubSubType());
  ops.request_target = [](void* p) -> std::string& { return static_cast<Request*>(p)->target(); };
  ops.reply_info = [](void* p) -> ReplyInfo& { return static_cast<Response*>(p)->info(); };
  // TypeSupport::delete_data of a fastddsgen PubSubType is `delete (T*)p`.
  ops.copy_request = [](const void* p) -> void* { return new Request(*static_cast<const Request*>(p)); };
  return ops;
}

}  // namespace vertebra::service
