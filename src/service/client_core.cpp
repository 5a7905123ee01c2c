// ServiceClient implementation.
//
// "Any server" protocol (resolved in the client, never on the wire):
//  1. Every server publishes a ServerAnnouncement_ every announce period on
//     rt/vertebra/service_servers (reliable, transient local, depth 1) and a
//     withdrawal (period 0) when it shuts down.
//  2. A client knows a server instance as *ready* when its last announcement
//     is younger than the lease AND the client's request writer has matched
//     the announced request reader AND the client's reply reader has matched
//     the announced reply writer (exact GUIDs, from the listeners).
//  3. A call with target "any" takes the next ready instance round-robin
//     (ordered by instance id); a named target takes a ready instance with
//     that name. The request carries the instance id in its `target` field;
//     every server receives it, only that instance answers (server_core.cpp).
//     (A stock ROS 2 client leaves `target` empty; the servers then elect one.)
//  Replies: the request is written with related_sample_identity.writer_guid =
//  this client's reply reader (rmw_fastrtps's convention); the server answers
//  with related_sample_identity = the request's sample identity. Every client's
//  reply reader receives every reply of the service; replies to other
//  writers' requests are dropped (ClientStats::replies_foreign).
//  4. No ready server within the discovery timeout -> kUnavailable. A server
//     lost after it got the request (ServerLost: about 2.5 s after a crash)
//     -> kUnavailable "server lost:", unless the call allows resends
//     (CallOptions::max_resends, target "any" only: requests need not be
//     idempotent, so the caller opts in): then the same request goes to
//     another ready server not lost before, with a new sample identity.
#include "vertebra/service/detail/client_core.h"

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastrtps/rtps/common/WriteParams.h>

#include <condition_variable>
#include <deque>
#include <list>
#include <map>
#include <optional>
#include <set>
#include <thread>

#include "dds_util.h"

namespace vertebra::service::detail {
namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::SampleIdentity;
using eprosima::fastrtps::types::ReturnCode_t;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

struct PendingCall {
  std::shared_ptr<void> request;
  std::string target;
  std::string server, instance;  // resolved server, once sent
  Clock::time_point discovery_deadline, deadline;
  milliseconds timeout{0};
  ClientCore::Completion done;
  int max_resends = 0, resends = 0;
  std::set<std::string> lost;  // instances lost with this call in flight
  std::function<void(const std::string&, const std::string&, int, int)> on_resend;
};

struct KnownServer {
  std::string name, request_reader, reply_writer;
  uint32_t queue_length = 0, workers_busy = 0, workers = 0;
  bool withdrawn = false;          // announced period 0 (shutting down)
  Clock::time_point gone_since{};  // first seen withdrawn or with its request reader unmatched
  milliseconds period{0};
  Clock::time_point last_seen;
};

class ClientCoreImpl final : public ClientCore {
 public:
  ClientCoreImpl(std::shared_ptr<Node> node, ServiceTypeOps ops, ClientOptions options)
      : node_(std::move(node)), ops_(std::move(ops)), options_(options),
        writer_listener_(this), reply_listener_(this), announce_listener_(this) {}
  ~ClientCoreImpl() override { Shutdown(); }

  Status Start();

  void Call(std::shared_ptr<void> request, const CallOptions& options, Completion done) override;
  const std::string& client_id() const override { return client_id_; }
  std::vector<ServerInfo> servers() const override;
  bool WaitForServer(const std::string& target, milliseconds timeout) const override;
  ClientStats stats() const override {
    std::lock_guard<std::mutex> lock(mu_);
    return stats_;
  }

 private:
  struct WriterListener final : dds::DataWriterListener {
    explicit WriterListener(ClientCoreImpl* s) : self(s) {}
    void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& st) override {
      self->OnMatched(self->matched_request_readers_, st.last_subscription_handle, st.current_count_change);
    }
    ClientCoreImpl* self;
  };
  struct ReplyListener final : dds::DataReaderListener {
    explicit ReplyListener(ClientCoreImpl* s) : self(s) {}
    void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& st) override {
      self->OnMatched(self->matched_reply_writers_, st.last_publication_handle, st.current_count_change);
    }
    void on_data_available(dds::DataReader* reader) override { self->OnReplies(reader); }
    ClientCoreImpl* self;
  };
  struct AnnounceListener final : dds::DataReaderListener {
    explicit AnnounceListener(ClientCoreImpl* s) : self(s) {}
    void on_data_available(dds::DataReader* reader) override { self->OnAnnouncements(reader); }
    ClientCoreImpl* self;
  };

  void OnMatched(std::set<std::string>& set, const eprosima::fastrtps::rtps::InstanceHandle_t& handle,
                 int32_t change) noexcept;
  // Use the reader passed by the callback: Fast DDS may call back (e.g. with
  // transient-local data) before create_datareader has returned.
  void OnReplies(dds::DataReader* reader) noexcept;
  void OnAnnouncements(dds::DataReader* reader) noexcept;
  void WorkerLoop();
  void Send(const std::shared_ptr<PendingCall>& call, const std::string& name, const std::string& instance);
  static void Complete(const std::shared_ptr<PendingCall>& call, const Status& status, void* response) noexcept;
  bool IsReady(const KnownServer& s, Clock::time_point now) const;
  bool UnannouncedServerMatched(Clock::time_point now) const;  // needs mu_
  bool ServerLost(const PendingCall& call, Clock::time_point now);  // needs mu_
  // Picks an instance for `target` (advancing round-robin if `advance`), never
  // one in `exclude`; needs mu_.
  std::optional<std::pair<std::string, std::string>> Resolve(const std::string& target, Clock::time_point now,
                                                             bool advance,
                                                             const std::set<std::string>* exclude = nullptr);
  void RememberCompleted(const SampleIdentity& id, bool timed_out);
  void Shutdown();

  std::shared_ptr<Node> node_;
  ServiceTypeOps ops_;  // TypeSupport::create_data is non-const
  const ClientOptions options_;
  std::string client_id_;  // the request writer's GUID (set by Start)
  const Clock::time_point created_ = Clock::now();
  WriterListener writer_listener_;
  ReplyListener reply_listener_;
  AnnounceListener announce_listener_;
  dds::DataWriter* request_writer_ = nullptr;
  dds::DataReader* reply_reader_ = nullptr;
  dds::DataReader* announce_reader_ = nullptr;
  eprosima::fastrtps::rtps::GUID_t reply_reader_guid_;
  eprosima::fastrtps::rtps::GUID_t request_writer_guid_;

  using Buffer = std::unique_ptr<void, std::function<void(void*)>>;
  mutable std::mutex mu_;
  mutable std::condition_variable cv_;
  bool stop_ = false, kicked_ = false;
  Clock::time_point worker_wake_ = Clock::time_point::max();  // when the sleeping worker wakes
  std::set<std::string> matched_request_readers_, matched_reply_writers_;
  std::map<std::string, KnownServer> servers_;  // by instance id
  size_t round_robin_ = 0;
  std::list<std::shared_ptr<PendingCall>> waiting_;                      // no server yet
  std::map<SampleIdentity, std::shared_ptr<PendingCall>> pending_;       // sent, awaiting reply
  std::map<SampleIdentity, std::pair<Buffer, Clock::time_point>> early_; // reply before pending_ entry
  std::map<SampleIdentity, bool> completed_;                             // -> timed out; bounded
  std::deque<SampleIdentity> completed_order_;
  ClientStats stats_;
  std::thread worker_;
};

Status ClientCoreImpl::Start() {
  auto topics = GetServiceTopics(*node_, ops_);
  if (!topics.ok()) return topics.status();
  const dds::StatusMask reply_mask = dds::StatusMask::subscription_matched() << dds::StatusMask::data_available();
  reply_reader_ =
      node_->subscriber()->create_datareader(topics->reply, ServiceReaderQos(), &reply_listener_, reply_mask);
  if (reply_reader_ == nullptr) return Internal("could not create the reply reader of '" + ops_.service_name + "'");
  reply_reader_guid_ = reply_reader_->guid();
  request_writer_ = node_->publisher()->create_datawriter(topics->request, ServiceWriterQos(), &writer_listener_,
                                                           dds::StatusMask::publication_matched());
  if (request_writer_ == nullptr) return Internal("could not create the request writer of '" + ops_.service_name + "'");
  request_writer_guid_ = request_writer_->guid();
  client_id_ = ToString(request_writer_guid_);
  worker_ = std::thread([this] { WorkerLoop(); });
  announce_reader_ = node_->subscriber()->create_datareader(topics->announcement, AnnouncementReaderQos(),
                                                             &announce_listener_, dds::StatusMask::data_available());
  if (announce_reader_ == nullptr) return Internal("could not create the announcement reader");
  return Status::Ok();
}

void ClientCoreImpl::OnMatched(std::set<std::string>& set, const eprosima::fastrtps::rtps::InstanceHandle_t& handle,
                               int32_t change) noexcept {
  try {
    const std::string guid = HandleToGuidString(handle);
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (change > 0) set.insert(guid);
      if (change < 0) set.erase(guid);
      kicked_ = true;
    }
    cv_.notify_all();
  } catch (...) {
  }
}

void ClientCoreImpl::OnAnnouncements(dds::DataReader* reader) noexcept {
  try {
    ServerStatus a;
    dds::SampleInfo info;
    for (int i = 0; i < 1024 && reader->take_next_sample(&a, &info) == ReturnCode_t::RETCODE_OK; ++i) {
      if (!info.valid_data || a.service_name() != ops_.service_name) continue;
      std::lock_guard<std::mutex> lock(mu_);
      if (a.announce_period_ms() == 0) {
        // Kept a while: replies it wrote before shutting down may still arrive.
        auto it = servers_.find(a.server_instance());
        if (it != servers_.end()) it->second.withdrawn = true;
      } else {
        KnownServer& s = servers_[a.server_instance()];
        s.name = a.server_name();
        s.request_reader = a.request_reader();
        s.reply_writer = a.reply_writer();
        s.period = milliseconds(a.announce_period_ms());
        s.queue_length = a.queue_length();
        s.workers_busy = a.workers_busy();
        s.workers = a.workers();
        s.last_seen = Clock::now();
      }
      kicked_ = true;
    }
    cv_.notify_all();
  } catch (...) {
  }
}

void ClientCoreImpl::OnReplies(dds::DataReader* reader) noexcept {
  try {
    for (int i = 0; i < 1024; ++i) {
      Buffer buffer(ops_.response_type.create_data(), [this](void* p) { ops_.response_type.delete_data(p); });
      dds::SampleInfo info;
      if (reader->take_next_sample(buffer.get(), &info) != ReturnCode_t::RETCODE_OK) break;
      if (!info.valid_data) continue;
      std::shared_ptr<PendingCall> call;
      {
        std::lock_guard<std::mutex> lock(mu_);
        const SampleIdentity& id = info.related_sample_identity;
        if (id.writer_guid() != request_writer_guid_) {  // a reply to another client
          ++stats_.replies_foreign;
          continue;
        }
        auto it = pending_.find(id);
        if (it != pending_.end()) {
          call = std::move(it->second);
          pending_.erase(it);
          ++stats_.replies_matched;
          RememberCompleted(id, false);
        } else if (auto done = completed_.find(id); done != completed_.end()) {
          ++(done->second ? stats_.replies_unmatched : stats_.replies_duplicate);
        } else if (id.writer_guid() == request_writer_guid_) {
          early_[id] = {std::move(buffer), Clock::now()};  // Send() has not filed the call yet
        } else {
          ++stats_.replies_unmatched;
        }
      }
      if (call) Complete(call, Status::Ok(), buffer.get());
    }
  } catch (...) {
  }
}

void ClientCoreImpl::RememberCompleted(const SampleIdentity& id, bool timed_out) {
  constexpr size_t kRemember = 4096;
  completed_[id] = timed_out;
  completed_order_.push_back(id);
  if (completed_order_.size() > kRemember) {
    completed_.erase(completed_order_.front());
    completed_order_.pop_front();
  }
}

void ClientCoreImpl::Complete(const std::shared_ptr<PendingCall>& call, const Status& status,
                              void* response) noexcept {
  try {
    call->done(status, response);
  } catch (...) {
  }
}

// A server that does not announce itself (a stock ROS 2 service server): our
// request writer matched a reader and our reply reader a writer that no
// announcement names. Only for target "any", and only after a grace period
// (2.5 s from the client's creation) in which the announcements of Vertebra
// servers (transient local, sent at match) have arrived even on a loaded machine. Such a call goes out untargeted.
bool ClientCoreImpl::UnannouncedServerMatched(Clock::time_point now) const {
  if (now - created_ < milliseconds(2500)) return false;
  std::set<std::string> announced_readers, announced_writers;
  for (const auto& entry : servers_) {
    announced_readers.insert(entry.second.request_reader);
    announced_writers.insert(entry.second.reply_writer);
  }
  bool reader = false, writer = false;
  for (const auto& g : matched_request_readers_) reader = reader || announced_readers.count(g) == 0;
  for (const auto& g : matched_reply_writers_) writer = writer || announced_writers.count(g) == 0;
  return reader && writer;
}

// A call's server is lost when its instance withdrew, its request reader
// left our request writer (DDS lease: a dead process after about 1.5 s), or it
// has not announced itself for max(2 s, 10 periods) (a killed server: about
// 2.5 s); the first two only after 2 s (replies written before a shutdown). An untargeted call (a server that does not announce) is lost when
// no request reader is matched any more.
bool ClientCoreImpl::ServerLost(const PendingCall& call, Clock::time_point now) {
  if (call.instance.empty()) return matched_request_readers_.empty();
  auto it = servers_.find(call.instance);
  if (it == servers_.end()) return true;
  KnownServer& s = it->second;
  if (now - s.last_seen > std::max(milliseconds(2000), 10 * s.period)) return true;
  // A server shutting down withdraws and deletes its request reader before
  // its last replies are acknowledged: give those 2 s to arrive.
  const bool gone = s.withdrawn || matched_request_readers_.count(s.request_reader) == 0;
  if (!gone) {
    s.gone_since = Clock::time_point();
    return false;
  }
  if (s.gone_since == Clock::time_point()) s.gone_since = now;
  return now - s.gone_since > milliseconds(2000);
}

bool ClientCoreImpl::IsReady(const KnownServer& s, Clock::time_point now) const {
  const milliseconds lease = options_.server_lease.count() > 0
                                 ? options_.server_lease
                                 : std::max(milliseconds(1000), 5 * s.period);
  return !s.withdrawn && now - s.last_seen <= lease && matched_request_readers_.count(s.request_reader) > 0 &&
         matched_reply_writers_.count(s.reply_writer) > 0;
}

std::optional<std::pair<std::string, std::string>> ClientCoreImpl::Resolve(const std::string& target,
                                                                           Clock::time_point now, bool advance,
                                                                           const std::set<std::string>* exclude) {
  std::vector<const std::pair<const std::string, KnownServer>*> ready;
  for (const auto& entry : servers_) {
    if (exclude != nullptr && exclude->count(entry.first)) continue;
    if ((target == kAnyServer || entry.second.name == target) && IsReady(entry.second, now)) ready.push_back(&entry);
  }
  if (ready.empty()) {
    if (exclude != nullptr) return std::nullopt;  // a resend goes to an announced server only
    if (target == kAnyServer && UnannouncedServerMatched(now)) return std::make_pair(std::string(), std::string());
    return std::nullopt;
  }
  const auto* chosen = ready[round_robin_ % ready.size()];
  if (advance) ++round_robin_;
  return std::make_pair(chosen->second.name, chosen->first);
}

void ClientCoreImpl::Call(std::shared_ptr<void> request, const CallOptions& options, Completion done) {
  auto call = std::make_shared<PendingCall>();
  call->request = std::move(request);
  call->target = options.target;
  call->timeout = options.timeout;
  call->done = std::move(done);
  call->max_resends = options.target == kAnyServer ? std::max(0, options.max_resends) : 0;
  call->on_resend = options.on_resend;
  if (call->target != kAnyServer) {
    Status valid = ValidateServerName(call->target).WithContext("CallOptions.target");
    if (!valid.ok()) return Complete(call, valid, nullptr);
  }
  if (options.timeout <= milliseconds(0)) {
    return Complete(call, InvalidArgument("CallOptions.timeout: must be > 0 ms, got " +
                                          std::to_string(options.timeout.count())),
                    nullptr);
  }
  const auto now = Clock::now();
  call->deadline = now + options.timeout;
  call->discovery_deadline = now + std::min(options.timeout, options_.discovery_timeout);
  std::optional<std::pair<std::string, std::string>> server;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (stop_) return Complete(call, Unavailable("ServiceClient is shutting down"), nullptr);
    server = Resolve(call->target, now, true);
    if (!server) {
      waiting_.push_back(call);
      kicked_ = true;
    }
  }
  if (server) {
    Send(call, server->first, server->second);
  } else {
    cv_.notify_all();
  }
}

void ClientCoreImpl::Send(const std::shared_ptr<PendingCall>& call, const std::string& name,
                          const std::string& instance) {
  call->server = name;
  call->instance = instance;
  if (std::string* target = ops_.request_target(call->request.get())) *target = instance;
  eprosima::fastrtps::rtps::WriteParams params;
  params.related_sample_identity().writer_guid(reply_reader_guid_);  // where the reply goes
  if (!request_writer_->write(call->request.get(), params)) {
    return Complete(call, Internal("writing the request to server '" + name + "' failed"), nullptr);
  }
  Buffer early;
  bool kick = false;
  {
    std::lock_guard<std::mutex> lock(mu_);
    ++stats_.requests_sent;
    auto it = early_.find(params.sample_identity());
    if (it != early_.end()) {
      early = std::move(it->second.first);
      early_.erase(it);
      ++stats_.replies_matched;
      RememberCompleted(params.sample_identity(), false);
    } else {
      pending_[params.sample_identity()] = call;
      // Wake the worker only when this deadline comes before its next wake-up
      // (a wake-up per request costs latency on a busy machine).
      kick = call->deadline < worker_wake_;
      if (kick) kicked_ = true;
    }
  }
  if (early) {
    Complete(call, Status::Ok(), early.get());
  } else if (kick) {
    cv_.notify_all();
  }
}

void ClientCoreImpl::WorkerLoop() {
  std::unique_lock<std::mutex> lock(mu_);
  while (!stop_) {
    const auto now = Clock::now();
    std::vector<std::pair<std::shared_ptr<PendingCall>, Status>> failed;
    std::vector<std::pair<std::shared_ptr<PendingCall>, std::pair<std::string, std::string>>> to_send;
    struct Resend {
      std::shared_ptr<PendingCall> call;
      std::string lost_name;
      std::pair<std::string, std::string> next;  // name, instance
    };
    std::vector<Resend> resent;
    auto wake = now + milliseconds(500);
    for (auto it = pending_.begin(); it != pending_.end();) {
      if (it->second->deadline <= now) {
        ++stats_.calls_timed_out;
        failed.emplace_back(it->second, DeadlineExceeded("no reply from server '" + it->second->server + "' (" +
                                                         it->second->instance + ") within " +
                                                         std::to_string(it->second->timeout.count()) + " ms"));
        RememberCompleted(it->first, true);
        it = pending_.erase(it);
      } else if (ServerLost(*it->second, now)) {
        ++stats_.calls_server_lost;
        std::shared_ptr<PendingCall> call = it->second;
        RememberCompleted(it->first, true);
        it = pending_.erase(it);
        std::optional<std::pair<std::string, std::string>> next;
        if (call->resends < call->max_resends && !call->instance.empty()) {
          call->lost.insert(call->instance);
          next = Resolve(call->target, now, true, &call->lost);
        }
        if (next) {
          ++stats_.calls_resent;
          ++call->resends;
          resent.push_back({call, call->server, *next});
        } else {
          const std::string retried =
              call->resends > 0 ? "; resent " + std::to_string(call->resends) + " time(s) already"
              : call->max_resends > 0 ? "; no other live server to resend it to"
                                      : "; the call was not retried";
          failed.emplace_back(call, Unavailable(std::string(kServerLostPrefix) + " server '" + call->server + "' (" +
                                                call->instance +
                                                ") stopped announcing itself or left the domain while the call "
                                                "was in flight" + retried));
        }
      } else {
        wake = std::min(wake, it->second->deadline);
        ++it;
      }
    }
    for (auto it = waiting_.begin(); it != waiting_.end();) {
      if (auto server = Resolve((*it)->target, now, true)) {
        to_send.emplace_back(*it, *server);
        it = waiting_.erase(it);
      } else if ((*it)->discovery_deadline <= now) {
        ++stats_.calls_no_server;
        const milliseconds waited = std::min((*it)->timeout, options_.discovery_timeout);
        failed.emplace_back(*it, Unavailable("no server discovered for service '" + ops_.service_name +
                                             "' (target '" + (*it)->target + "') within " +
                                             std::to_string(waited.count()) + " ms"));
        it = waiting_.erase(it);
      } else {
        wake = std::min({wake, (*it)->discovery_deadline, now + milliseconds(100)});
        ++it;
      }
    }
    for (auto it = early_.begin(); it != early_.end();) {  // replies whose Send() never claimed them
      if (now - it->second.second > std::chrono::seconds(10)) {
        ++stats_.replies_unmatched;
        it = early_.erase(it);
      } else {
        ++it;
      }
    }
    if (!pending_.empty()) wake = std::min(wake, now + milliseconds(250));  // ServerLost checks
    for (auto it = servers_.begin(); it != servers_.end();) {  // forget long-dead instances
      it = (now - it->second.last_seen > std::chrono::minutes(1)) ? servers_.erase(it) : std::next(it);
    }
    lock.unlock();
    for (auto& f : failed) Complete(f.first, f.second, nullptr);
    for (auto& s : to_send) Send(s.first, s.second.first, s.second.second);
    for (auto& r : resent) {
      if (r.call->on_resend) {
        try {
          r.call->on_resend(r.lost_name, r.next.first, r.call->resends, r.call->max_resends);
        } catch (...) {
        }
      }
      Send(r.call, r.next.first, r.next.second);
    }
    lock.lock();
    worker_wake_ = wake;
    cv_.wait_until(lock, wake, [this] { return stop_ || kicked_; });
    worker_wake_ = Clock::time_point::max();  // awake: every new call kicks (its deadline is not in `wake`)
    kicked_ = false;
  }
}

std::vector<ServerInfo> ClientCoreImpl::servers() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<ServerInfo> out;
  const auto now = Clock::now();
  for (const auto& entry : servers_) {
    const KnownServer& s = entry.second;
    out.push_back({s.name, entry.first, IsReady(s, now), s.queue_length, s.workers_busy, s.workers});
  }
  return out;
}

bool ClientCoreImpl::WaitForServer(const std::string& target, milliseconds timeout) const {
  const auto deadline = Clock::now() + timeout;
  std::unique_lock<std::mutex> lock(mu_);
  while (true) {
    const auto now = Clock::now();
    for (const auto& entry : servers_) {
      if ((target == kAnyServer || entry.second.name == target) && IsReady(entry.second, now)) return true;
    }
    if (target == kAnyServer && UnannouncedServerMatched(now)) return true;
    if (now >= deadline || stop_) return false;
    cv_.wait_until(lock, std::min(deadline, now + milliseconds(100)));
  }
}

void ClientCoreImpl::Shutdown() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  if (worker_.joinable()) worker_.join();
  // Deleting an entity waits for its listener callbacks to return.
  if (announce_reader_ != nullptr) {
    announce_reader_->set_listener(nullptr);
    node_->subscriber()->delete_datareader(announce_reader_);
  }
  if (reply_reader_ != nullptr) {
    reply_reader_->set_listener(nullptr);
    node_->subscriber()->delete_datareader(reply_reader_);
  }
  if (request_writer_ != nullptr) {
    request_writer_->set_listener(nullptr);
    node_->publisher()->delete_datawriter(request_writer_);
  }
  std::vector<std::shared_ptr<PendingCall>> left;
  {
    std::lock_guard<std::mutex> lock(mu_);
    for (auto& p : pending_) left.push_back(p.second);
    for (auto& w : waiting_) left.push_back(w);
    pending_.clear();
    waiting_.clear();
    early_.clear();
  }
  for (auto& call : left) Complete(call, Unavailable("ServiceClient destroyed before the call completed"), nullptr);
}

}  // namespace

Result<std::unique_ptr<ClientCore>> ClientCore::Create(std::shared_ptr<Node> node, ServiceTypeOps ops,
                                                       ClientOptions options) {
  if (node == nullptr) return InvalidArgument("ServiceClient: node is null");
  if (options.discovery_timeout < milliseconds(0)) {
    return InvalidArgument("ClientOptions.discovery_timeout: must be >= 0 ms, got " +
                           std::to_string(options.discovery_timeout.count()));
  }
  auto client = std::make_unique<ClientCoreImpl>(std::move(node), std::move(ops), options);
  VERTEBRA_RETURN_IF_ERROR(client->Start().WithContext("ServiceClient '" + client->client_id() + "'"));
  return std::unique_ptr<ClientCore>(std::move(client));
}

}  // namespace vertebra::service::detail
