// A service client and server written the way rmw_fastrtps_cpp writes them,
// against nothing but Fast DDS and the types fastddsgen generates from the
// interface package (idl/vertebra_msgs). No Vertebra header is
// included here: this is what a ROS 2 node on rmw_fastrtps puts on the wire.
//
// ROS 2's mapping of service "<name>":
//   request topic "rq/<name>Request", reply topic "rr/<name>Reply",
//   QoS rmw_qos_profile_services_default: reliable, volatile, keep last 10.
// Client: writes a request with WriteParams::related_sample_identity()
//   .writer_guid() = its reply reader's GUID, and takes the reply whose
//   SampleInfo::related_sample_identity is the request's sample identity
//   (writer GUID = its request writer, sequence number = the request's).
// Server: takes a request, answers with WriteParams::related_sample_identity
//   = the request's SampleInfo::sample_identity, once its reply writer has
//   matched the reader named by the request's related_sample_identity.
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastrtps/rtps/common/WriteParams.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>

namespace rmw_style {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::GUID_t;
using eprosima::fastrtps::rtps::SampleIdentity;
using eprosima::fastrtps::rtps::WriteParams;

// rmw_qos_profile_services_default (reliable, volatile, keep last 10).
inline dds::DataWriterQos ServiceWriterQos() {
  dds::DataWriterQos qos = dds::DATAWRITER_QOS_DEFAULT;
  qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = dds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 10;
  return qos;
}
inline dds::DataReaderQos ServiceReaderQos() {
  dds::DataReaderQos qos = dds::DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = dds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 10;
  return qos;
}

// A participant from an XML profile (as FASTRTPS_DEFAULT_PROFILES_FILE would give a ROS 2 node).
class Participant {
 public:
  Participant(int domain, const std::string& profiles_file, const std::string& profile) {
    auto* factory = dds::DomainParticipantFactory::get_instance();
    factory->load_XML_profiles_file(profiles_file);
    participant_ = factory->create_participant_with_profile(domain, profile);
    if (participant_ != nullptr) {
      publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
      subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    }
  }
  ~Participant() {
    if (participant_ == nullptr) return;
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  bool ok() const { return participant_ != nullptr && publisher_ != nullptr && subscriber_ != nullptr; }
  dds::DomainParticipant* get() const { return participant_; }
  dds::Publisher* publisher() const { return publisher_; }
  dds::Subscriber* subscriber() const { return subscriber_; }

  dds::Topic* Topic(const std::string& name, dds::TypeSupport type) {
    type.register_type(participant_);
    if (auto* d = participant_->lookup_topicdescription(name)) return static_cast<dds::Topic*>(d);
    return participant_->create_topic(name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  }

 private:
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
};

template <typename Request, typename RequestPubSub, typename Response, typename ResponsePubSub>
class Client {
 public:
  Client(Participant& p, const std::string& service) : p_(p) {
    auto* rq = p.Topic("rq/" + service + "Request", dds::TypeSupport(new RequestPubSub()));
    auto* rr = p.Topic("rr/" + service + "Reply", dds::TypeSupport(new ResponsePubSub()));
    reader_ = p.subscriber()->create_datareader(rr, ServiceReaderQos());
    writer_ = p.publisher()->create_datawriter(rq, ServiceWriterQos());
  }
  ~Client() {
    if (writer_) p_.publisher()->delete_datawriter(writer_);
    if (reader_) p_.subscriber()->delete_datareader(reader_);
  }
  bool ok() const { return reader_ != nullptr && writer_ != nullptr; }

  // rclcpp's wait_for_service: the request writer and the reply reader have matched a server.
  bool WaitForService(std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      dds::PublicationMatchedStatus pub;
      dds::SubscriptionMatchedStatus sub;
      writer_->get_publication_matched_status(pub);
      reader_->get_subscription_matched_status(sub);
      if (pub.current_count > 0 && sub.current_count > 0) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }

  // Sends `request`; returns its sequence number (0 if the write failed).
  int64_t Send(Request request) {
    WriteParams params;
    params.related_sample_identity().writer_guid(reader_->guid());  // where the reply goes
    if (!writer_->write(&request, params)) return 0;
    return params.sample_identity().sequence_number().to64long();
  }

  // The next reply to one of this client's requests within `timeout`, with
  // the sequence number of the request it answers; replies to other clients
  // (their related_sample_identity names another writer) are skipped.
  std::optional<std::pair<int64_t, Response>> Receive(std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      Response response;
      dds::SampleInfo info;
      while (reader_->take_next_sample(&response, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data || info.related_sample_identity.writer_guid() != writer_->guid()) continue;
        return std::make_pair(info.related_sample_identity.sequence_number().to64long(), std::move(response));
      }
      const auto now = std::chrono::steady_clock::now();
      if (now >= end) return std::nullopt;
      const auto left = std::chrono::duration<double>(end - now).count();
      reader_->wait_for_unread_message(eprosima::fastrtps::Duration_t(std::min(left, 0.1)));
    }
  }

  // One call: send, then wait for the reply to exactly that request.
  std::optional<Response> Call(const Request& request, std::chrono::milliseconds timeout) {
    const int64_t seq = Send(request);
    if (seq == 0) return std::nullopt;
    const auto end = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
      if (left.count() <= 0) return std::nullopt;
      auto reply = Receive(left);
      if (!reply) return std::nullopt;
      if (reply->first == seq) return std::move(reply->second);
    }
  }

  GUID_t request_writer_guid() const { return writer_->guid(); }

 private:
  Participant& p_;
  dds::DataReader* reader_ = nullptr;
  dds::DataWriter* writer_ = nullptr;
};

template <typename Request, typename RequestPubSub, typename Response, typename ResponsePubSub>
class Server {
 public:
  using Handler = std::function<Response(const Request&)>;
  Server(Participant& p, const std::string& service, Handler handler)
      : p_(p), handler_(std::move(handler)), listener_(this) {
    auto* rq = p.Topic("rq/" + service + "Request", dds::TypeSupport(new RequestPubSub()));
    auto* rr = p.Topic("rr/" + service + "Reply", dds::TypeSupport(new ResponsePubSub()));
    writer_ = p.publisher()->create_datawriter(rr, ServiceWriterQos(), &listener_,
                                               dds::StatusMask::publication_matched());
    reader_ = p.subscriber()->create_datareader(rq, ServiceReaderQos());
    if (ok()) thread_ = std::thread([this] { Loop(); });
  }
  ~Server() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    if (reader_) p_.subscriber()->delete_datareader(reader_);
    if (writer_) {
      writer_->set_listener(nullptr);
      p_.publisher()->delete_datawriter(writer_);
    }
  }
  bool ok() const { return reader_ != nullptr && writer_ != nullptr; }
  uint64_t handled() const { return handled_.load(); }

 private:
  struct Listener final : dds::DataWriterListener {
    explicit Listener(Server* s) : self(s) {}
    void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& st) override {
      std::lock_guard<std::mutex> lock(self->mu_);
      const GUID_t g = eprosima::fastrtps::rtps::iHandle2GUID(st.last_subscription_handle);
      if (st.current_count_change > 0) self->clients_.insert(g);
      if (st.current_count_change < 0) self->clients_.erase(g);
      self->cv_.notify_all();
    }
    Server* self;
  };

  void Loop() {
    while (!stop_) {
      Request request;
      dds::SampleInfo info;
      if (reader_->take_next_sample(&request, &info) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        reader_->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 100000000));
        continue;
      }
      if (!info.valid_data) continue;
      Response response = handler_(request);
      {
        // As rmw_fastrtps: the client's reply reader must have matched, or the reply is lost.
        std::unique_lock<std::mutex> lock(mu_);
        cv_.wait_for(lock, std::chrono::seconds(2),
                     [&] { return clients_.count(info.related_sample_identity.writer_guid()) > 0; });
      }
      WriteParams params;
      params.related_sample_identity(info.sample_identity);
      if (writer_->write(&response, params)) ++handled_;
    }
  }

  Participant& p_;
  Handler handler_;
  Listener listener_;
  dds::DataReader* reader_ = nullptr;
  dds::DataWriter* writer_ = nullptr;
  std::mutex mu_;
  std::condition_variable cv_;
  std::set<GUID_t> clients_;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> handled_{0};
  std::thread thread_;
};

}  // namespace rmw_style
