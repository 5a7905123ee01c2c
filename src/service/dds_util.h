// Small helpers shared by the service cores (not installed).
#pragma once

#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/rtps/common/InstanceHandle.h>

#include <sstream>
#include <string>
#include <vector>

#include "vertebra/idl/ServiceCommonPubSubTypes.h"
#include "vertebra/service/node.h"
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
      eprosima::fastdds::dds::TypeSupport(new msg::dds_::ServerAnnouncement_PubSubType()));
  if (!announcement.ok()) return announcement.status();
  t.request = *request, t.reply = *reply, t.announcement = *announcement;
  return t;
}

// A content-filtered view of `topic` when `enabled` and Fast DDS accepts the
// filter, else nullptr (the caller then reads `topic` and filters by header).
inline eprosima::fastdds::dds::ContentFilteredTopic* OptionalFilter(
    Node& node, bool enabled, const std::string& base_name, eprosima::fastdds::dds::Topic* topic,
    const std::string& expression, const std::vector<std::string>& parameters) {
  if (!enabled) return nullptr;
  auto filtered = node.CreateFilteredTopic(base_name, topic, expression, parameters);
  return filtered.ok() ? *filtered : nullptr;
}

inline std::string HandleToGuidString(const eprosima::fastrtps::rtps::InstanceHandle_t& handle) {
  return ToString(eprosima::fastrtps::rtps::iHandle2GUID(handle));
}

// Single quotes delimit a string parameter of a DDS-SQL filter expression.
inline std::string SqlString(const std::string& s) { return "'" + s + "'"; }

// Request and reply endpoints: reliable, volatile, keep-all (with Fast DDS's
// default resource limits), like ROS 2 services but without KEEP_LAST's
// silent overwrite when a burst of requests arrives.
inline eprosima::fastdds::dds::DataWriterQos ServiceWriterQos() {
  eprosima::fastdds::dds::DataWriterQos qos = eprosima::fastdds::dds::DATAWRITER_QOS_DEFAULT;
  qos.reliability().kind = eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS;
  qos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(1, 0);
  qos.durability().kind = eprosima::fastdds::dds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = eprosima::fastdds::dds::KEEP_ALL_HISTORY_QOS;
  return qos;
}
// The reply writer filters on the reader side only. With writer-side content
// filtering, Fast DDS 2.9 adds the content-filter-info inline QoS to every
// DATA_FRAG without shrinking the fragments, so a reply larger than one UDP
// datagram ("Cannot add RTPS submesage to the CDRMessage. Buffer too small")
// is never delivered over UDP. (Over SHM such replies fit one message.)
inline eprosima::fastdds::dds::DataWriterQos ServiceReplyWriterQos() {
  eprosima::fastdds::dds::DataWriterQos qos = ServiceWriterQos();
  qos.writer_resource_limits().reader_filters_allocation = eprosima::fastrtps::ResourceLimitedContainerConfig(0u, 0u, 0u);
  return qos;
}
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
