// Builds the type-erased ServiceTypeOps of a service traits struct.
#pragma once

#include "vertebra/service/service_types.h"

namespace vertebra::service {

template <typename Service>
ServiceTypeOps MakeServiceTypeOps() {
  using Request = typename Service::Request;
  using Response = typename Service::Response;
  static_assert(std::is_same_v<decltype(std::declval<Request&>().header()), RequestHeader&>,
                "Service::Request needs a member 'vertebra::msg::dds_::RequestHeader_ header'");
  static_assert(std::is_same_v<decltype(std::declval<Response&>().header()), ReplyHeader&>,
                "Service::Response needs a member 'vertebra::msg::dds_::ReplyHeader_ header'");
  // TypeObjects (for Fast DDS's DDS-SQL content filters) are registered once
  // by Node::Create, not by the generated constructors
  // (cmake/VertebraStripTypeRegistration.cmake).
  ServiceTypeOps ops;
  ops.service_name = Service::kName;
  ops.request_type = eprosima::fastdds::dds::TypeSupport(new typename Service::RequestPubSubType());
  ops.response_type = eprosima::fastdds::dds::TypeSupport(new typename Service::ResponsePubSubType());
  ops.request_header = [](void* p) -> RequestHeader& { return static_cast<Request*>(p)->header(); };
  ops.reply_header = [](void* p) -> ReplyHeader& { return static_cast<Response*>(p)->header(); };
  // TypeSupport::delete_data of a fastddsgen PubSubType is `delete (T*)p`.
  ops.copy_request = [](const void* p) -> void* { return new Request(*static_cast<const Request*>(p)); };
  return ops;
}

}  // namespace vertebra::service
