// Names, options and statistics shared by ServiceServer and ServiceClient, and
// the type-erased description of one service (ServiceTypeOps) that the typed
// templates in server.h / client.h build from a service traits struct.
#pragma once

#include <fastdds/dds/topic/TypeSupport.hpp>

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

#include "vertebra/common/status.h"
#include "vertebra_msgs/msg/ReplyInfo.h"
#include "vertebra_msgs/msg/ServerStatus.h"

namespace vertebra::service {

// First member of every Vertebra service response (msg/ReplyInfo.msg).
using ReplyInfo = vertebra_msgs::msg::ReplyInfo;
// A server's announcement and load (msg/ServerStatus.msg).
using ServerStatus = vertebra_msgs::msg::ServerStatus;

// First word of the kUnavailable message of a call whose server was lost while
// the call was in flight (ClientStats::calls_server_lost); vertebra-client exits 9.
inline constexpr const char* kServerLostPrefix = "server lost:";

// Target of a call that any live server of the service may answer.
inline constexpr const char* kAnyServer = "any";

// ROS 2 mapping of service "vertebra/echo": request topic "rq/vertebra/echoRequest",
// reply topic "rr/vertebra/echoReply".
inline std::string RequestTopicName(const std::string& service) { return "rq/" + service + "Request"; }
inline std::string ReplyTopicName(const std::string& service) { return "rr/" + service + "Reply"; }
// One announcement topic for all services (ROS 2 topic "vertebra/service_servers").
inline constexpr const char* kAnnouncementTopic = "rt/vertebra/service_servers";

// Server names: 1..64 characters of [A-Za-z0-9_.-], not "any".
Status ValidateServerName(const std::string& name);

// The reply info's status as a Status (Ok when status == 0).
Status ReplyStatus(const ReplyInfo& info);

// Everything the type-erased cores need to know about one service's types.
struct ServiceTypeOps {
  std::string service_name;                          // "vertebra/echo"
  eprosima::fastdds::dds::TypeSupport request_type;  // <Name>_Request_PubSubType
  eprosima::fastdds::dds::TypeSupport response_type; // <Name>_Response_PubSubType
  // The request's `target` field (server name or instance; empty: any), or
  // nullptr for a type without one (e.g. an action's get_result).
  std::string* (*request_target)(void* request) = nullptr;
  // The response's `info` field (filled by the server core), or nullptr for a
  // type without one (the standard action types).
  ReplyInfo* (*reply_info)(void* response) = nullptr;
  // A heap copy of a request sample (delete with request_type.delete_data).
  void* (*copy_request)(const void* request) = nullptr;
  // The first NaN / Inf field of a response ("q[3]"), "" if none
  // (reply_checks.h); nullptr: not checked.
  std::string (*nonfinite_field)(const void* response) = nullptr;
};

struct ServerOptions {
  std::string server_name;                                // required, see ValidateServerName
  std::chrono::milliseconds announce_period{200};         // announcement period
  std::chrono::milliseconds reply_match_timeout{3000};    // wait for the client's reply reader to match
  // Run the handler on the DDS thread that delivers the request instead of
  // handing it to the server's dispatch thread: one thread wake-up less per
  // request. Only for handlers that answer in microseconds (IK); a slow one
  // would hold up that DDS receive thread. Requests are still handled one at
  // a time, in arrival order. A request whose client's reply reader has not
  // matched the reply writer yet (a client that just started) goes to the
  // dispatch thread, which waits for the match; so do all requests after it
  // until that backlog is empty.
  bool dispatch_on_dds_thread = false;
  // Called for announcements: the server's current load (queue length,
  // workers busy, workers), published in ServerStatus. Empty: zeros.
  std::function<void(uint32_t* queue_length, uint32_t* workers_busy, uint32_t* workers)> load;
  // An untargeted request from a client this server matched less than this
  // long ago waits until then before the election (see server_core.cpp), so
  // that every server's announcement of that client has arrived.
  std::chrono::milliseconds election_settle{300};
  // Optional routing before the target rule: > 0 answer, < 0 leave to
  // another server, 0 apply the target / election rule. An action's
  // get_result and cancel_goal use it: only the server that has the goal answers.
  std::function<int(const void* request)> route;
  // Called (on a DDS thread: return quickly) when a client's request writer
  // leaves (its process exited, or its DDS lease of 1.5 s ran out),
  // with the writer's GUID (PendingReply::client_id()).
  std::function<void(const std::string& request_writer)> on_client_gone;
};

struct ServerStats {
  uint64_t requests_handled = 0;    // replies written
  uint64_t handler_errors = 0;      // handler returned an error or threw
  uint64_t requests_ignored = 0;    // addressed to another server, or untargeted and elected another
  uint64_t replies_unsent = 0;      // client reader never matched, or write failed
  uint64_t replies_nonfinite = 0;   // a reply with a NaN / Inf field, replaced by a kInternal reply naming it
};

struct ClientOptions {
  // How long a call waits for a matching live server when none is known.
  std::chrono::milliseconds discovery_timeout{5000};
  // A server is live until this long after its last announcement; 0 means
  // max(1 s, 5 announce periods of that server).
  std::chrono::milliseconds server_lease{0};
};

struct CallOptions {
  std::string target = kAnyServer;          // kAnyServer or a server name
  std::chrono::milliseconds timeout{10000}; // whole call: discovery, request and reply
  // target kAnyServer only: when the server is lost with the call in flight
  // (kServerLostPrefix), resend the same request to another live server, at
  // most this many times (each to a server not lost before), within the same
  // timeout. Only for requests that may run twice (a plan: the lost server's
  // solve died with it). 0: fail at once.
  int max_resends = 0;
  // Called (on the client's worker thread; keep it short) before each resend,
  // with the lost and the next server's names and the resend count n of max.
  std::function<void(const std::string& lost, const std::string& next, int n, int max)> on_resend;
};

struct ClientStats {
  uint64_t requests_sent = 0;
  uint64_t replies_matched = 0;     // replies that completed a call
  uint64_t replies_duplicate = 0;   // a second reply to an already completed call
  uint64_t replies_unmatched = 0;   // replies no call of this client was waiting for (incl. late ones)
  uint64_t replies_foreign = 0;     // replies to another client's requests (every client sees every reply)
  uint64_t calls_timed_out = 0;
  uint64_t calls_no_server = 0;
  uint64_t calls_server_lost = 0;   // the server went away with the call in flight (resent or failed)
  uint64_t calls_resent = 0;        // of those, resent to another server (CallOptions::max_resends)
};

// A server as a client knows it from its announcements.
struct ServerInfo {
  std::string name;
  std::string instance;
  bool ready = false;  // live, and both its request reader and reply writer matched ours
  uint32_t queue_length = 0, workers_busy = 0, workers = 0;  // load, as last announced
};

}  // namespace vertebra::service
