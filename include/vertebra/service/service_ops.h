// Builds the type-erased ServiceTypeOps of a service traits struct.
#pragma once

#include <type_traits>

#include "vertebra/service/reply_checks.h"
#include "vertebra/service/service_types.h"

namespace vertebra::service {
namespace detail {
// Which of the Vertebra conventions a generated type follows.
template <typename T, typename = void>
struct HasTarget : std::false_type {};
template <typename T>
struct HasTarget<T, std::enable_if_t<std::is_same_v<decltype(std::declval<T&>().target()), std::string&>>>
    : std::true_type {};
template <typename T, typename = void>
struct HasGoalTarget : std::false_type {};
template <typename T>
struct HasGoalTarget<T, std::enable_if_t<std::is_same_v<decltype(std::declval<T&>().goal().target()), std::string&>>>
    : std::true_type {};
template <typename T, typename = void>
struct HasInfo : std::false_type {};
template <typename T>
struct HasInfo<T, std::enable_if_t<std::is_same_v<decltype(std::declval<T&>().info()), ReplyInfo&>>>
    : std::true_type {};
}  // namespace detail

// A fastddsgen PubSubType whose deserialize never throws: fastcdr throws on
// some malformed payloads (e.g. BadParamException for a bool byte other than
// 0 or 1, found by test/fuzz/fuzz_dds_request.cpp) and the generated code
// catches only NotEnoughMemoryException, so the exception would leave
// DataReader::take_next_sample and end the server's dispatch thread
// (std::terminate). Here any exception is a failed decode: Fast DDS then
// drops the sample.
template <typename PubSub>
class SafeDeserializePubSubType : public PubSub {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return PubSub::deserialize(payload, data);
    } catch (...) {
      return false;
    }
  }
};

template <typename Service>
ServiceTypeOps MakeServiceTypeOps() {
  using Request = typename Service::Request;
  using Response = typename Service::Response;
  ServiceTypeOps ops;
  ops.service_name = Service::kName;
  ops.request_type =
      eprosima::fastdds::dds::TypeSupport(new SafeDeserializePubSubType<typename Service::RequestPubSubType>());
  ops.response_type =
      eprosima::fastdds::dds::TypeSupport(new SafeDeserializePubSubType<typename Service::ResponsePubSubType>());
  ops.request_target = [](void* p) -> std::string* {
    if constexpr (detail::HasTarget<Request>::value) {
      return &static_cast<Request*>(p)->target();
    } else if constexpr (detail::HasGoalTarget<Request>::value) {
      return &static_cast<Request*>(p)->goal().target();  // an action's send_goal
    } else {
      return nullptr;
    }
  };
  ops.reply_info = [](void* p) -> ReplyInfo* {
    if constexpr (detail::HasInfo<Response>::value) {
      return &static_cast<Response*>(p)->info();
    } else {
      return nullptr;
    }
  };
  // TypeSupport::delete_data of a fastddsgen PubSubType is `delete (T*)p`.
  ops.copy_request = [](const void* p) -> void* { return new Request(*static_cast<const Request*>(p)); };
  ops.nonfinite_field = [](const void* p) -> std::string { return NonFiniteField(*static_cast<const Response*>(p)); };
  return ops;
}

}  // namespace vertebra::service
