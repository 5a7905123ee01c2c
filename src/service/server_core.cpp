// ServiceServer implementation. Threads:
//  - DDS listener threads only record events (request data available, reply
//    reader matched) and notify; they never run user code.
//  - the dispatch thread takes requests and runs the handler; a synchronous
//    handler's reply is written there, an asynchronous handler's reply
//    (PendingReply) from whichever thread completes it;
//  - the announcement thread publishes a ServerStatus every period and at
//    once when the set of matched request writers changes.
//
// Wire protocol (rmw_fastrtps's): a request's reply goes to the reader whose
// GUID the client put into the request's related_sample_identity write
// parameter (SampleInfo::related_sample_identity.writer_guid() here), and is
// written with related_sample_identity = the request's sample identity.
//
// Which server answers (the request's `target` field):
//  - a server name or instance id: the server(s) of that name / that instance;
//  - empty ("any"): exactly one server, chosen by an election every server
//    evaluates on the same data, without talking to the others:
//      candidates = the live servers of this service (own state, and peers'
//        ServerStatus announcements within their lease) that list the
//        request's writer W in request_writers with a match time no later than
//        the request's source timestamp + kElectionMatchSlack;
//      winner = candidates sorted by instance id, index
//        FNV-1a-64(W's GUID bytes, sequence number) mod |candidates|
//      (an empty candidate set: every server that got the request answers).
//    Servers announce a new match at once; a request from a writer this server
//    matched less than election_settle ago waits until then, so that the other
//    servers' announcements of W have arrived. Requests are thus spread over
//    servers pseudo-randomly, per request. Not covered: a server that died
//    within its lease (requests elected to it are lost until the lease ends).
#include "vertebra/service/detail/server_core.h"

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastrtps/rtps/common/WriteParams.h>

#include <unistd.h>

#include <atomic>
#include <condition_variable>
#include <algorithm>
#include <deque>
#include <map>
#include <set>
#include <shared_mutex>
#include <thread>

#include "dds_util.h"

namespace vertebra::service::detail {

class ServerCoreImpl;

// Shared by every PendingReply of one server; detached (core = nullptr) when
// the server shuts down, so that late replies do nothing.
struct ReplyChannel {
  std::shared_mutex mu;
  ServerCoreImpl* core = nullptr;
};

class ReplyState {
 public:
  // match_wait: how long a reply waits for the client's reply reader to match.
  // id: the request's sample identity (its writer is the client);
  // reply_reader: the client's reply reader (unknown: the reply is written
  // without waiting for a match).
  ReplyState(std::shared_ptr<ReplyChannel> channel, eprosima::fastrtps::rtps::GUID_t reply_reader,
             eprosima::fastrtps::rtps::SampleIdentity id, std::chrono::milliseconds match_wait)
      : channel_(std::move(channel)), reply_reader_(reply_reader), id_(id), match_wait_(match_wait) {}
  ~ReplyState();
  ReplyState(const ReplyState&) = delete;
  ReplyState& operator=(const ReplyState&) = delete;

  bool Send(const Status& status, void* response);
  bool sent() const { return claimed_.load(); }
  // The request writer's GUID as text (formatted on first use: not per request).
  const std::string& client_id() const {
    std::call_once(client_id_once_, [this] {
      std::ostringstream os;
      os << id_.writer_guid();
      client_id_ = os.str();
    });
    return client_id_;
  }

 private:
  std::shared_ptr<ReplyChannel> channel_;
  mutable std::once_flag client_id_once_;
  mutable std::string client_id_;
  const eprosima::fastrtps::rtps::GUID_t reply_reader_;
  const eprosima::fastrtps::rtps::SampleIdentity id_;
  const std::chrono::milliseconds match_wait_;
  std::atomic<bool> claimed_{false};
};

bool PendingReply::Send(const Status& status, void* response) const {
  return state_ != nullptr && state_->Send(status, response);
}
bool PendingReply::sent() const { return state_ != nullptr && state_->sent(); }
const std::string& PendingReply::client_id() const {
  static const std::string kEmpty;
  return state_ != nullptr ? state_->client_id() : kEmpty;
}

namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using Clock = std::chrono::steady_clock;
using eprosima::fastrtps::rtps::GUID_t;

// Seconds since the Unix epoch on the system clock (comparable across the
// processes of one host, and with DDS source timestamps).
double WallNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}
// A server that matched the request's writer up to this long after the
// request was written still counts as a candidate (reader- and writer-side
// matching are not simultaneous) [s].
constexpr double kElectionMatchSlack = 0.05;

uint64_t ElectionHash(const eprosima::fastrtps::rtps::SampleIdentity& id) {
  uint64_t h = 1469598103934665603ull;  // FNV-1a 64
  auto mix = [&h](uint8_t b) {
    h ^= b;
    h *= 1099511628211ull;
  };
  for (auto b : id.writer_guid().guidPrefix.value) mix(b);
  for (auto b : id.writer_guid().entityId.value) mix(b);
  const uint64_t seq = id.sequence_number().to64long();
  for (int i = 0; i < 8; ++i) mix(static_cast<uint8_t>(seq >> (8 * i)));
  return h;
}

}  // namespace

class ServerCoreImpl final : public ServerCore {
 public:
  ServerCoreImpl(std::shared_ptr<Node> node, ServiceTypeOps ops, ServerOptions options, AsyncHandler handler)
      : node_(std::move(node)), ops_(std::move(ops)), options_(std::move(options)), handler_(std::move(handler)),
        instance_(node_->guid_prefix() + "/" + options_.server_name), request_listener_(this),
        reply_listener_(this) {}

  ~ServerCoreImpl() override { Shutdown(); }

  Status Start();

  // Writes one reply (any thread). Needs the channel's shared lock.
  bool WriteReply(const GUID_t& reply_reader, const eprosima::fastrtps::rtps::SampleIdentity& id, const Status& status, void* response,
                  std::chrono::milliseconds match_wait);
  // A fresh response sample (for replies the handler never filled); delete with DeleteResponse.
  void* NewResponse() { return ops_.response_type.create_data(); }
  void DeleteResponse(void* p) { ops_.response_type.delete_data(p); }

  const std::string& name() const override { return options_.server_name; }
  const std::string& instance() const override { return instance_; }
  ServerStats stats() const override {
    std::lock_guard<std::mutex> lock(mu_);
    return stats_;
  }

 private:
  struct RequestListener final : dds::DataReaderListener {
    explicit RequestListener(ServerCoreImpl* s) : self(s) {}
    void on_data_available(dds::DataReader*) override { self->NotifyData(); }
    void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& status) override {
      self->OnRequestWriterMatched(status);
    }
    ServerCoreImpl* self;
  };
  struct PeerListener final : dds::DataReaderListener {
    explicit PeerListener(ServerCoreImpl* s) : self(s) {}
    void on_data_available(dds::DataReader* reader) override { self->OnPeerStatus(reader); }
    ServerCoreImpl* self;
  };
  // Another server of this service, as its announcements describe it.
  struct Peer {
    std::map<std::string, double> request_writers;  // GUID -> matched since [s, epoch]
    std::chrono::milliseconds period{0};
    Clock::time_point last_seen;
  };
  struct ReplyListener final : dds::DataWriterListener {
    explicit ReplyListener(ServerCoreImpl* s) : self(s) {}
    void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& status) override {
      self->OnReplyMatched(status);
    }
    ServerCoreImpl* self;
  };

  void NotifyData() noexcept {
    if (options_.dispatch_on_dds_thread) {
      if (stopping_.load()) return;
      // Fast DDS holds the reader's mutex during this callback, and take_next_sample
      // needs it: a thread holding take_mu_ while taking would deadlock with a
      // blocking lock here. So only try; if the dispatch thread (or Shutdown) has
      // take_mu_, leave the samples to the dispatch thread.
      std::unique_lock<std::mutex> take(take_mu_, std::try_to_lock);
      if (take.owns_lock()) {
        try {
          TakeRequestsLocked(kMaxBatch);
          return;
        } catch (...) {
          // Nothing may escape into a DDS thread; HandleOne already answers a throwing handler.
        }
      }
    }
    {
      std::lock_guard<std::mutex> lock(mu_);
      data_pending_ = true;
    }
    cv_.notify_all();
  }
  void OnReplyMatched(const dds::PublicationMatchedStatus& status) noexcept {
    try {
      const GUID_t guid = eprosima::fastrtps::rtps::iHandle2GUID(status.last_subscription_handle);
      {
        std::lock_guard<std::mutex> lock(mu_);
        if (status.current_count_change > 0) matched_readers_.insert(guid);
        if (status.current_count_change < 0) {
          matched_readers_.erase(guid);
          if (lost_readers_.size() > 4096) lost_readers_.clear();
          lost_readers_.insert(guid);  // its client is gone: replies to it do not wait
        }
      }
      cv_.notify_all();
    } catch (...) {
      // Nothing may escape into a DDS thread; a missed match only delays a reply.
    }
  }

  void OnRequestWriterMatched(const dds::SubscriptionMatchedStatus& status) noexcept {
    try {
      const std::string guid = HandleToGuidString(status.last_publication_handle);
      {
        std::lock_guard<std::mutex> lock(mu_);
        if (status.current_count_change > 0) request_writers_[guid] = WallNow();
        if (status.current_count_change < 0) request_writers_.erase(guid);
        announce_now_ = true;
      }
      cv_.notify_all();
      if (status.current_count_change < 0 && options_.on_client_gone) options_.on_client_gone(guid);
    } catch (...) {
    }
  }
  void OnPeerStatus(dds::DataReader* reader) noexcept;
  // How to treat a request: answer it, leave it to another server, or decide
  // at `decide_at` (an untargeted request from a client matched too recently).
  enum class Route { kAnswer, kIgnore, kWait };
  Route RouteRequest(const void* request, const dds::SampleInfo& info, Clock::time_point* decide_at);

  static constexpr int kMaxBatch = 256;
  void DispatchLoop();
  // Takes and handles up to max requests (one thread at a time: take_mu_);
  // returns the number taken. The Locked form expects take_mu_ held.
  int TakeRequests(int max);
  int TakeRequestsLocked(int max);
  // Handles one request sample (request_ or a deferred copy); match_wait as in ReplyState.
  // Needs `info`'s sample_identity, related_sample_identity and source_timestamp.
  void HandleOne(const void* request, const dds::SampleInfo& info, std::chrono::milliseconds match_wait);
  bool WaitForReplyReader(const GUID_t& reader_guid, std::chrono::milliseconds timeout);
  // dispatch_on_dds_thread: requests left to the dispatch thread (heap copies).
  struct Deferred {
    std::shared_ptr<void> request;
    dds::SampleInfo info;
  };
  void HandleDeferred();
  void AnnounceLoop();
  void Announce(uint32_t period_ms);
  void Shutdown();

  std::shared_ptr<Node> node_;
  ServiceTypeOps ops_;  // TypeSupport::create_data is non-const
  const ServerOptions options_;
  const AsyncHandler handler_;
  const std::string instance_;
  std::shared_ptr<ReplyChannel> channel_ = std::make_shared<ReplyChannel>();
  bool name_claimed_ = false;

  RequestListener request_listener_;
  ReplyListener reply_listener_;
  PeerListener peer_listener_{this};
  dds::DataReader* request_reader_ = nullptr;
  dds::DataReader* peer_reader_ = nullptr;
  dds::DataWriter* reply_writer_ = nullptr;
  dds::DataWriter* announce_writer_ = nullptr;
  std::string request_reader_guid_, reply_writer_guid_;
  void* request_ = nullptr;   // sample buffer of the generated type, reused
  std::mutex take_mu_;        // one thread takes and handles requests at a time (request_)
  std::atomic<bool> stopping_{false};  // Shutdown began: DDS threads handle nothing more
  std::deque<Deferred> deferred_;      // guarded by mu_

  mutable std::mutex mu_;
  std::condition_variable cv_;
  bool stop_ = false;
  bool data_pending_ = false;
  std::set<GUID_t> matched_readers_;  // reply readers our reply writer matched
  std::set<GUID_t> lost_readers_;     // reply readers that matched and then left
  std::map<std::string, double> request_writers_;  // matched request writers: GUID -> since [s, epoch]
  std::map<std::string, Peer> peers_;              // other servers of this service, by instance
  bool announce_now_ = false;
  ServerStats stats_;
  uint64_t announce_sequence_ = 0;
  std::thread dispatch_thread_, announce_thread_;
};

Status ServerCoreImpl::Start() {
  VERTEBRA_RETURN_IF_ERROR(node_->ClaimServerName(ops_.service_name, options_.server_name));
  name_claimed_ = true;
  auto topics = GetServiceTopics(*node_, ops_);
  if (!topics.ok()) return topics.status();
  reply_writer_ = node_->publisher()->create_datawriter(topics->reply, ServiceReplyWriterQos(), &reply_listener_,
                                                         dds::StatusMask::publication_matched());
  announce_writer_ = node_->publisher()->create_datawriter(topics->announcement, AnnouncementWriterQos());
  request_ = ops_.request_type.create_data();
  if (reply_writer_ == nullptr || announce_writer_ == nullptr || request_ == nullptr) {
    return Internal("could not create the reply or announcement writer of service '" + ops_.service_name + "'");
  }
  request_reader_ = node_->subscriber()->create_datareader(
      topics->request, ServiceReaderQos(), &request_listener_,
      dds::StatusMask::data_available() << dds::StatusMask::subscription_matched());
  if (request_reader_ == nullptr) {
    return Internal("could not create the request reader of service '" + ops_.service_name + "'");
  }
  request_reader_guid_ = ToString(request_reader_->guid());
  peer_reader_ = node_->subscriber()->create_datareader(topics->announcement, AnnouncementReaderQos(), &peer_listener_,
                                                        dds::StatusMask::data_available());
  if (peer_reader_ == nullptr) return Internal("could not create the announcement reader of '" + ops_.service_name + "'");
  reply_writer_guid_ = ToString(reply_writer_->guid());
  {
    std::unique_lock<std::shared_mutex> lock(channel_->mu);
    channel_->core = this;
  }
  dispatch_thread_ = std::thread([this] { DispatchLoop(); });
  announce_thread_ = std::thread([this] { AnnounceLoop(); });
  return Status::Ok();
}

void ServerCoreImpl::DispatchLoop() {
  std::unique_lock<std::mutex> lock(mu_);
  while (!stop_) {
    // The timeout bounds the cost of a missed notification (without
    // dispatch_on_dds_thread; with it, DDS threads set data_pending_ for
    // whatever they leave to this thread).
    cv_.wait_for(lock, std::chrono::milliseconds(200),
                 [this] { return stop_ || data_pending_ || !deferred_.empty(); });
    if (stop_) break;
    // With dispatch_on_dds_thread, DDS threads take; this thread takes only
    // what they left to it (data_pending_).
    const bool take = data_pending_ || !options_.dispatch_on_dds_thread;
    data_pending_ = false;
    lock.unlock();
    HandleDeferred();
    const int taken = take ? TakeRequests(kMaxBatch) : 0;
    lock.lock();
    if (taken == kMaxBatch) data_pending_ = true;
  }
}

void ServerCoreImpl::HandleDeferred() {
  for (;;) {
    Deferred d;
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (deferred_.empty() || stop_) return;
      d = deferred_.front();
    }
    const GUID_t reader = d.info.related_sample_identity.writer_guid();
    const bool matched = reader == GUID_t::unknown() ||
                         WaitForReplyReader(reader, options_.reply_match_timeout);  // outside take_mu_
    {
      std::lock_guard<std::mutex> take(take_mu_);  // handlers run one at a time
      if (matched) HandleOne(d.request.get(), d.info, std::chrono::milliseconds(0));
      std::lock_guard<std::mutex> lock(mu_);
      if (!matched) ++stats_.replies_unsent;  // the client never matched: it is gone
      deferred_.pop_front();
    }
  }
}

int ServerCoreImpl::TakeRequests(int max) {
  std::lock_guard<std::mutex> take(take_mu_);
  return TakeRequestsLocked(max);
}

int ServerCoreImpl::TakeRequestsLocked(int max) {
  int taken = 0;
  dds::SampleInfo info;
  while (taken < max && request_reader_->take_next_sample(request_, &info) == ReturnCode_t::RETCODE_OK) {
    ++taken;
    if (!info.valid_data) continue;
    if (!options_.dispatch_on_dds_thread) {
      HandleOne(request_, info, options_.reply_match_timeout);
      continue;
    }
    // On a DDS thread: never wait here (for a match or an election: the
    // match may need this very thread).
    Clock::time_point decide_at;
    const Route route = RouteRequest(request_, info, &decide_at);
    if (route == Route::kIgnore) continue;
    bool defer;
    {
      std::lock_guard<std::mutex> lock(mu_);
      const GUID_t reader = info.related_sample_identity.writer_guid();
      defer = route == Route::kWait || !deferred_.empty() ||
              (reader != GUID_t::unknown() && matched_readers_.count(reader) == 0);
      if (defer) {
        deferred_.push_back({std::shared_ptr<void>(ops_.copy_request(request_),
                                                   [type = ops_.request_type](void* p) mutable {
                                                     type.delete_data(p);
                                                   }),
                             info});
      }
    }
    if (defer) {
      cv_.notify_all();
    } else {
      HandleOne(request_, info, std::chrono::milliseconds(0));
    }
  }
  if (taken == max && options_.dispatch_on_dds_thread) {  // leave the rest to the dispatch thread
    {
      std::lock_guard<std::mutex> lock(mu_);
      data_pending_ = true;
    }
    cv_.notify_all();
  }
  return taken;
}

ServerCoreImpl::Route ServerCoreImpl::RouteRequest(const void* request, const dds::SampleInfo& info,
                                                   Clock::time_point* decide_at) {
  if (options_.route) {
    const int route = options_.route(request);
    if (route > 0) return Route::kAnswer;
    if (route < 0) return Route::kIgnore;
  }
  const std::string* target_field = ops_.request_target(const_cast<void*>(request));
  const std::string target = target_field != nullptr ? *target_field : std::string();
  if (!target.empty()) {
    if (target == options_.server_name || target == instance_) return Route::kAnswer;
    std::lock_guard<std::mutex> lock(mu_);
    ++stats_.requests_ignored;
    return Route::kIgnore;
  }
  const std::string writer = ToString(info.sample_identity.writer_guid());
  const double written = static_cast<double>(info.source_timestamp.to_ns()) * 1e-9;
  const double now = WallNow();
  const double settle = std::chrono::duration<double>(options_.election_settle).count();
  std::vector<std::string> candidates;
  {
    std::lock_guard<std::mutex> lock(mu_);
    auto own = request_writers_.find(writer);
    const double since = own != request_writers_.end() ? own->second : now;
    if (now < since + settle) {
      *decide_at = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(since + settle - now));
      return Route::kWait;
    }
    if (since <= written + kElectionMatchSlack) candidates.push_back(instance_);
    const auto steady_now = Clock::now();
    for (const auto& [instance, peer] : peers_) {
      const auto lease = std::max(std::chrono::milliseconds(1000), 5 * peer.period);
      if (steady_now - peer.last_seen > lease) continue;
      auto it = peer.request_writers.find(writer);
      if (it != peer.request_writers.end() && it->second <= written + kElectionMatchSlack) {
        candidates.push_back(instance);
      }
    }
  }
  if (candidates.empty()) return Route::kAnswer;
  std::sort(candidates.begin(), candidates.end());
  if (candidates[ElectionHash(info.sample_identity) % candidates.size()] == instance_) return Route::kAnswer;
  std::lock_guard<std::mutex> lock(mu_);
  ++stats_.requests_ignored;
  return Route::kIgnore;
}

void ServerCoreImpl::OnPeerStatus(dds::DataReader* reader) noexcept {
  try {
    ServerStatus a;
    dds::SampleInfo info;
    bool changed = false;
    for (int i = 0; i < 1024 && reader->take_next_sample(&a, &info) == ReturnCode_t::RETCODE_OK; ++i) {
      if (!info.valid_data || a.service_name() != ops_.service_name || a.server_instance() == instance_) continue;
      std::lock_guard<std::mutex> lock(mu_);
      changed = true;
      if (a.announce_period_ms() == 0) {
        peers_.erase(a.server_instance());
        continue;
      }
      Peer& peer = peers_[a.server_instance()];
      peer.period = std::chrono::milliseconds(a.announce_period_ms());
      peer.last_seen = Clock::now();
      peer.request_writers.clear();
      const size_t n = std::min(a.request_writers().size(), a.request_writers_since().size());
      for (size_t k = 0; k < n; ++k) peer.request_writers[a.request_writers()[k]] = a.request_writers_since()[k];
    }
    if (changed) cv_.notify_all();
  } catch (...) {
  }
}

void ServerCoreImpl::HandleOne(const void* request, const dds::SampleInfo& info, std::chrono::milliseconds match_wait) {
  Clock::time_point decide_at;
  Route route = RouteRequest(request, info, &decide_at);
  while (route == Route::kWait) {  // only on the dispatch thread (DDS threads defer kWait)
    {
      std::unique_lock<std::mutex> lock(mu_);
      if (cv_.wait_until(lock, decide_at, [this] { return stop_; })) return;
    }
    route = RouteRequest(request, info, &decide_at);
  }
  if (route == Route::kIgnore) return;
  const GUID_t reader = info.related_sample_identity.writer_guid();
  PendingReply reply(std::make_shared<ReplyState>(channel_, reader, info.sample_identity, match_wait));
  Status thrown;
  try {
    handler_(request, reply);
  } catch (const std::exception& e) {
    thrown = Internal(std::string("handler threw: ") + e.what());
  } catch (...) {
    thrown = Internal("handler threw a non-standard exception");
  }
  if (!thrown.ok() && !reply.sent()) {
    void* response = NewResponse();
    reply.Send(thrown, response);
    DeleteResponse(response);
  }
}

bool ServerCoreImpl::WriteReply(const GUID_t& reply_reader, const eprosima::fastrtps::rtps::SampleIdentity& id, const Status& status,
                                void* response, std::chrono::milliseconds match_wait) {
  // Nothing non-finite leaves the server: a reply with a NaN / Inf field is
  // replaced by an empty one whose info names the field (reply_checks.h).
  Status sent_status = status;
  void* replacement = nullptr;
  if (ops_.nonfinite_field != nullptr) {
    const std::string field = ops_.nonfinite_field(response);
    if (!field.empty()) {
      replacement = NewResponse();
      if (replacement == nullptr) return false;
      response = replacement;
      sent_status = Internal("reply field '" + field + "' is not finite (NaN or Inf); the result was not sent");
      std::lock_guard<std::mutex> lock(mu_);
      ++stats_.replies_nonfinite;
    }
  }
  if (ReplyInfo* reply_header = ops_.reply_info(response)) {
    reply_header->server_name(options_.server_name);
    reply_header->server_instance(instance_);
    reply_header->status(static_cast<int32_t>(sent_status.code()));
    reply_header->error(sent_status.message());
  }
  bool sent = false;
  if (reply_reader == GUID_t::unknown() || WaitForReplyReader(reply_reader, match_wait)) {
    eprosima::fastrtps::rtps::WriteParams params;
    params.related_sample_identity(id);
    sent = reply_writer_->write(response, params);
  }
  if (replacement != nullptr) DeleteResponse(replacement);
  std::lock_guard<std::mutex> lock(mu_);
  if (!sent_status.ok()) ++stats_.handler_errors;
  if (sent) {
    ++stats_.requests_handled;
  } else {
    ++stats_.replies_unsent;
  }
  return sent;
}

// Discovery is asymmetric: the client saw our request reader, but our reply
// writer may not have matched its reply reader yet, and a volatile reply
// written before that match would reach nobody.
bool ServerCoreImpl::WaitForReplyReader(const GUID_t& reader_guid, std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mu_);
  return cv_.wait_for(lock, timeout,
                      [&] {
                        return stop_ || matched_readers_.count(reader_guid) > 0 || lost_readers_.count(reader_guid) > 0;
                      }) &&
         matched_readers_.count(reader_guid) > 0 &&
         !stop_;
}

void ServerCoreImpl::AnnounceLoop() {
  const auto period = std::max(options_.announce_period, std::chrono::milliseconds(10));
  std::unique_lock<std::mutex> lock(mu_);
  while (!stop_) {
    lock.unlock();
    Announce(static_cast<uint32_t>(period.count()));
    lock.lock();
    cv_.wait_for(lock, period, [this] { return stop_ || announce_now_; });
    announce_now_ = false;
  }
}

void ServerCoreImpl::Announce(uint32_t period_ms) {
  ServerStatus a;
  a.service_name(ops_.service_name);
  a.server_name(options_.server_name);
  a.server_instance(instance_);
  a.request_reader(request_reader_guid_);
  a.reply_writer(reply_writer_guid_);
  a.announce_period_ms(period_ms);
  a.announcement_count(announce_sequence_++);
  a.process_id(static_cast<int32_t>(::getpid()));
  if (options_.load) {
    uint32_t queue = 0, busy = 0, workers = 0;
    options_.load(&queue, &busy, &workers);
    a.queue_length(queue);
    a.workers_busy(busy);
    a.workers(workers);
  }
  {
    std::lock_guard<std::mutex> lock(mu_);
    for (const auto& [guid, since] : request_writers_) {
      a.request_writers().push_back(guid);
      a.request_writers_since().push_back(since);
    }
  }
  announce_writer_->write(&a);
}

void ServerCoreImpl::Shutdown() {
  stopping_ = true;
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  if (dispatch_thread_.joinable()) dispatch_thread_.join();
  if (announce_thread_.joinable()) announce_thread_.join();
  {
    // Waits for replies being written (they return promptly: stop_ is set).
    std::unique_lock<std::shared_mutex> lock(channel_->mu);
    channel_->core = nullptr;
  }
  // Period 0 withdraws this instance: clients forget it at once.
  if (announce_writer_ != nullptr && !request_reader_guid_.empty()) {
    Announce(0);
    announce_writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(0, 300000000));
  }
  if (request_reader_ != nullptr) {
    request_reader_->set_listener(nullptr);
    std::lock_guard<std::mutex> take(take_mu_);  // a DDS thread may still be in TakeRequests
    node_->subscriber()->delete_datareader(request_reader_);
  }
  if (reply_writer_ != nullptr) {
    // Replies written just before shutdown (e.g. cancelled solves) are lost
    // if the writer goes before the readers acknowledged them.
    reply_writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
    reply_writer_->set_listener(nullptr);
    node_->publisher()->delete_datawriter(reply_writer_);
  }
  if (announce_writer_ != nullptr) node_->publisher()->delete_datawriter(announce_writer_);
  if (peer_reader_ != nullptr) {
    peer_reader_->set_listener(nullptr);
    node_->subscriber()->delete_datareader(peer_reader_);
  }
  if (request_ != nullptr) ops_.request_type.delete_data(request_);
  if (name_claimed_) node_->ReleaseServerName(ops_.service_name, options_.server_name);
}

ReplyState::~ReplyState() {
  if (claimed_.load()) return;
  try {
    std::shared_lock<std::shared_mutex> lock(channel_->mu);
    if (channel_->core == nullptr) return;
    void* response = channel_->core->NewResponse();
    if (response == nullptr) return;
    claimed_ = true;
    channel_->core->WriteReply(reply_reader_, id_,
                               Internal("the server dropped the request without answering it"), response,
                               match_wait_);
    channel_->core->DeleteResponse(response);
  } catch (...) {
  }
}

bool ReplyState::Send(const Status& status, void* response) {
  if (response == nullptr || claimed_.exchange(true)) return false;
  try {
    std::shared_lock<std::shared_mutex> lock(channel_->mu);
    return channel_->core != nullptr &&
           channel_->core->WriteReply(reply_reader_, id_, status, response, match_wait_);
  } catch (...) {
    return false;
  }
}

Result<std::unique_ptr<ServerCore>> ServerCore::CreateAsync(std::shared_ptr<Node> node, ServiceTypeOps ops,
                                                            ServerOptions options, AsyncHandler handler) {
  if (node == nullptr) return InvalidArgument("ServiceServer: node is null");
  if (!handler) return InvalidArgument("ServiceServer: handler is empty");
  VERTEBRA_RETURN_IF_ERROR(ValidateServerName(options.server_name).WithContext("ServerOptions.server_name"));
  if (options.announce_period <= std::chrono::milliseconds(0)) {
    return InvalidArgument("ServerOptions.announce_period: must be > 0 ms, got " +
                           std::to_string(options.announce_period.count()));
  }
  auto server = std::make_unique<ServerCoreImpl>(std::move(node), std::move(ops), std::move(options),
                                                 std::move(handler));
  VERTEBRA_RETURN_IF_ERROR(server->Start().WithContext("ServiceServer '" + server->name() + "'"));
  return std::unique_ptr<ServerCore>(std::move(server));
}

Result<std::unique_ptr<ServerCore>> ServerCore::Create(std::shared_ptr<Node> node, ServiceTypeOps ops,
                                                       ServerOptions options, Handler handler) {
  if (!handler) return InvalidArgument("ServiceServer: handler is empty");
  // A synchronous handler is an asynchronous one that always answers at once,
  // into a response buffer reused by the (single) dispatch thread.
  auto buffer = std::shared_ptr<void>(ops.response_type.create_data(),
                                      [type = ops.response_type](void* p) mutable { type.delete_data(p); });
  if (buffer == nullptr) return Internal("ServiceServer: could not create a response sample");
  AsyncHandler async = [handler = std::move(handler), buffer](const void* request, PendingReply reply) {
    Status status;
    try {
      status = handler(request, buffer.get());
    } catch (const std::exception& e) {
      status = Internal(std::string("handler threw: ") + e.what());
    } catch (...) {
      status = Internal("handler threw a non-standard exception");
    }
    reply.Send(status, buffer.get());
  };
  return CreateAsync(std::move(node), std::move(ops), std::move(options), std::move(async));
}

}  // namespace vertebra::service::detail
