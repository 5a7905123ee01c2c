// Small helpers shared by the service cores (not installed).
#pragma once

#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/rtps/common/InstanceHandle.h>

#include <sstream>
#include <string>
#include <vector>

#include "vertebra_msgs/msg/ServerStatusPubSubTypes.h"
#include "vertebra/service/node.h"
#include "vertebra/service/service_ops.h"
#include "vertebra/service/service_types.h"

namespace vertebra::service::detail {

template <typename T>
std::string ToString(const T& value) {
  std::ostringstream os;
  os << value;
  return os.str();
}

// The three topics of one service on a node: rq/<service>Request,
// rr/<service>Reply and the shared server announcements.
struct ServiceTopics {
  eprosima::fastdds::dds::Topic* request = nullptr;
  eprosima::fastdds::dds::Topic* reply = nullptr;
  eprosima::fastdds::dds::Topic* announcement = nullptr;
};
inline Result<ServiceTopics> GetServiceTopics(Node& node, const ServiceTypeOps& ops) {
  ServiceTopics t;
  auto request = node.GetOrCreateTopic(RequestTopicName(ops.service_name), ops.request_type);
  if (!request.ok()) return request.status();
  auto reply = node.GetOrCreateTopic(ReplyTopicName(ops.service_name), ops.response_type);
  if (!reply.ok()) return reply.status();
  auto announcement = node.GetOrCreateTopic(
      kAnnouncementTopic,
      eprosima::fastdds::dds::TypeSupport(new SafeDeserializePubSubType<vertebra_msgs::msg::ServerStatusPubSubType>()));
  if (!announcement.ok()) return announcement.status();
  t.request = *request, t.reply = *reply, t.announcement = *announcement;
  return t;
}

inline std::string HandleToGuidString(const eprosima::fastrtps::rtps::InstanceHandle_t& handle) {
  return ToString(eprosima::fastrtps::rtps::iHandle2GUID(handle));
}

// Request and reply endpoints: reliable, volatile (ROS 2's default service
// profile, so they match rmw_fastrtps endpoints: history is not part of
// request/offered matching), but keep-all (with Fast DDS's default resource
// limits) instead of ROS 2's keep-last 10, because keep-last 10 loses
// requests and replies under bursts (measured, idl/README.md "QoS"):
// with depth 10, service.RobustnessTest.ManyConcurrentRequestsAreAllAnswered
// got 53 of 300 simultaneous plan requests answered (247 timed out) and
// service.PlanServiceTest.EightClientsMixedRequestsEachAnsweredOnce 176 of
// 200; with keep-all, every one.
inline eprosima::fastdds::dds::DataWriterQos ServiceWriterQos() {
  eprosima::fastdds::dds::DataWriterQos qos = eprosima::fastdds::dds::DATAWRITER_QOS_DEFAULT;
  qos.reliability().kind = eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS;
  qos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(1, 0);
  qos.durability().kind = eprosima::fastdds::dds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = eprosima::fastdds::dds::KEEP_ALL_HISTORY_QOS;
  return qos;
}
inline eprosima::fastdds::dds::DataWriterQos ServiceReplyWriterQos() { return ServiceWriterQos(); }
inline eprosima::fastdds::dds::DataReaderQos ServiceReaderQos() {
  eprosima::fastdds::dds::DataReaderQos qos = eprosima::fastdds::dds::DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = eprosima::fastdds::dds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = eprosima::fastdds::dds::KEEP_ALL_HISTORY_QOS;
  return qos;
}
// Announcements: the latest one of each server reaches late-joining clients.
inline eprosima::fastdds::dds::DataWriterQos AnnouncementWriterQos() {
  eprosima::fastdds::dds::DataWriterQos qos = eprosima::fastdds::dds::DATAWRITER_QOS_DEFAULT;
  qos.reliability().kind = eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS;
  qos.history().kind = eprosima::fastdds::dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 1;
  return qos;
}
inline eprosima::fastdds::dds::DataReaderQos AnnouncementReaderQos() {
  eprosima::fastdds::dds::DataReaderQos qos = eprosima::fastdds::dds::DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS;
  qos.history().kind = eprosima::fastdds::dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 64;  // unkeyed topic: the depth is shared by all servers
  return qos;
}

}  // namespace vertebra::service::detail
