#include "vertebra/service/vertebra_client.h"

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "dds_util.h"

namespace vertebra::service {

namespace dds = eprosima::fastdds::dds;

Status WritePlanReply(const PlanReply& reply, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return InvalidArgument("--out: cannot create directory '" + dir + "': " + ec.message());
  auto write = [&](const std::string& name, const std::string& text) -> Status {
    const std::string path = dir + "/" + name;
    const std::string tmp = path + ".tmp";
    {
      std::ofstream out(tmp, std::ios::binary);
      if (!out) return InvalidArgument("--out: cannot write '" + path + "'");
      out << text;
      if (!out) return InvalidArgument("--out: cannot write '" + path + "'");
    }
    std::filesystem::rename(tmp, path, ec);
    if (ec) return InvalidArgument("--out: cannot write '" + path + "': " + ec.message());
    return Status::Ok();
  };
  if (!reply.report_json.empty()) VERTEBRA_RETURN_IF_ERROR(write("report.json", reply.report_json));
  if (reply.has_plan) {
    if (!reply.trajectory_csv.empty()) VERTEBRA_RETURN_IF_ERROR(write("trajectory.csv", reply.trajectory_csv));
    VERTEBRA_RETURN_IF_ERROR(write("plan.json", reply.plan_json));
    if (!reply.dense_csv.empty()) VERTEBRA_RETURN_IF_ERROR(write("dense.csv", reply.dense_csv));
  }
  return Status::Ok();
}

Status WriteJointTrajectoryReply(const JointTrajectoryService::Response& reply, const std::string& joints_csv_path,
                                 const std::string& summary_path, const std::string& source) {
  auto jt = JointTrajectoryFromResponse(reply);
  if (!jt.ok()) return jt.status();
  // As vertebra-ik: the two client-side paths, then joints.csv, then the summary.
  jt->summary["source"] = source.empty() ? "vertebra-server:" + reply.info().server_name() : source;
  jt->summary["joints_csv"] = joints_csv_path;
  Status s = WriteJointsCsv(joints_csv_path, *jt);
  if (!s.ok()) return s;
  std::ofstream os(summary_path);
  if (!os) return NotFound(summary_path + ": cannot open for writing");
  os << jt->summary.dump(2) << "\n";
  os.close();
  if (!os) return Internal(summary_path + ": write failed");
  return Status::Ok();
}

class VertebraClient::Impl {
 public:
  struct ProgressListener final : dds::DataReaderListener {
    explicit ProgressListener(Impl* s) : self(s) {}
    void on_data_available(dds::DataReader* reader) override {
      try {
        PlanProgress p;
        dds::SampleInfo info;
        for (int i = 0; i < 1024 && reader->take_next_sample(&p, &info) == ReturnCode_t::RETCODE_OK; ++i) {
          if (!info.valid_data || p.client_id() != self->plan_->client_id()) continue;
          ProgressCallback cb;
          {
            std::lock_guard<std::mutex> lock(self->mu_);
            cb = self->progress_cb_;
          }
          if (cb) cb(p);
        }
      } catch (...) {
      }
    }
    Impl* self;
  };
  using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;

  explicit Impl(std::shared_ptr<Node> node) : node_(std::move(node)), listener_(this) {}
  ~Impl() {
    if (progress_reader_ != nullptr) {
      progress_reader_->set_listener(nullptr);
      node_->subscriber()->delete_datareader(progress_reader_);
    }
    plan_.reset();
    cancel_.reset();
    ik_.reset();
    joint_trajectory_.reset();
  }

  std::shared_ptr<Node> node_;
  std::unique_ptr<ServiceClient<PlanService>> plan_;
  std::unique_ptr<ServiceClient<CancelService>> cancel_;
  std::unique_ptr<ServiceClient<IkService>> ik_;
  std::unique_ptr<ServiceClient<JointTrajectoryService>> joint_trajectory_;
  ProgressListener listener_;
  dds::DataReader* progress_reader_ = nullptr;
  std::mutex mu_;
  ProgressCallback progress_cb_;
  std::atomic<uint64_t> next_request_{0};
};

Result<std::unique_ptr<VertebraClient>> VertebraClient::Create(const VertebraClientOptions& options) {
  auto node = Node::Create(options.node);
  if (!node.ok()) return node.status();
  return Create(*node, options.discovery_timeout);
}

Result<std::unique_ptr<VertebraClient>> VertebraClient::Create(std::shared_ptr<Node> node,
                                                               std::chrono::milliseconds discovery_timeout) {
  if (node == nullptr) return InvalidArgument("VertebraClient: node is null");
  auto impl = std::make_unique<Impl>(node);
  ClientOptions co;
  co.discovery_timeout = discovery_timeout;
  auto plan = ServiceClient<PlanService>::Create(node, co);
  if (!plan.ok()) return plan.status();
  impl->plan_ = std::move(plan).value();
  auto cancel = ServiceClient<CancelService>::Create(node, co);
  if (!cancel.ok()) return cancel.status();
  impl->cancel_ = std::move(cancel).value();
  auto ik = ServiceClient<IkService>::Create(node, co);
  if (!ik.ok()) return ik.status();
  impl->ik_ = std::move(ik).value();
  auto jt = ServiceClient<JointTrajectoryService>::Create(node, co);
  if (!jt.ok()) return jt.status();
  impl->joint_trajectory_ = std::move(jt).value();
  return std::unique_ptr<VertebraClient>(new VertebraClient(std::move(impl)));
}

VertebraClient::VertebraClient(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
VertebraClient::~VertebraClient() = default;

ClientStats VertebraClient::plan_stats() const { return impl_->plan_->stats(); }
ClientStats VertebraClient::ik_stats() const { return impl_->ik_->stats(); }

const std::string& VertebraClient::plan_client_id() const { return impl_->plan_->client_id(); }

std::string VertebraClient::NewRequestId() {
  // "p<n>-<participant GUID prefix without dots>": unique on the domain, and
  // what `vertebra-client cancel --id` takes.
  std::string prefix;
  for (char c : impl_->node_->guid_prefix())
    if (c != '.') prefix += c;
  return "p" + std::to_string(impl_->next_request_++) + "-" + prefix;
}

std::future<Result<PlanReply>> VertebraClient::Plan(const ProblemConfig& problem, const PlanCallOptions& options) {
  auto request = MakePlanRequest(problem, options.deadline_s, options.request_id);
  if (!request.ok()) {
    std::promise<Result<PlanReply>> p;
    p.set_value(request.status());
    return p.get_future();
  }
  return Plan(std::move(request).value(), options);
}

std::future<Result<PlanReply>> VertebraClient::Plan(PlanService::Request request, const PlanCallOptions& options) {
  if (!options.request_id.empty()) request.request_id(options.request_id);
  if (request.request_id().empty()) request.request_id(NewRequestId());
  if (options.deadline_s != 0.0) request.deadline_s(options.deadline_s);
  if (!options.warm_start_id.empty()) {
    request.warm_start_id(options.warm_start_id);
    request.warm_start_elapsed(options.warm_start_elapsed);
  }
  if (options.omit_csv) request.omit_csv(true);  // else the request's own field
  CallOptions call;
  call.target = options.target;
  call.max_resends = options.max_resends;
  call.on_resend = options.on_resend;
  if (options.timeout.count() > 0) {
    call.timeout = options.timeout;
  } else if (std::isfinite(request.deadline_s()) && request.deadline_s() > 0 && request.deadline_s() < 1e5) {
    call.timeout = std::chrono::milliseconds(static_cast<int64_t>(request.deadline_s() * 1000.0)) +
                   std::chrono::seconds(30);
  } else {
    call.timeout = std::chrono::minutes(10);
  }
  auto promise = std::make_shared<std::promise<Result<PlanReply>>>();
  auto future = promise->get_future();
  impl_->plan_->CallAsync(std::move(request), call, [promise](Result<PlanService::Response> result) {
    if (!result.ok()) return promise->set_value(result.status());
    PlanService::Response& r = *result;
    PlanReply out;
    out.code = r.code();
    out.message = r.message();
    out.error_field = r.error_field();
    out.request_id = r.request_id();
    out.server_name = r.info().server_name();
    out.server_instance = r.info().server_instance();
    if (r.info().status() != 0 && r.code() == kPlanOk) {
      // The server core answered for the handler (it threw or dropped the request).
      out.code = kPlanInternal;
      out.message = r.info().error();
    }
    out.has_plan = r.has_plan();
    out.plan_json = std::move(r.plan_json());
    out.report_json = std::move(r.report_json());
    out.trajectory_csv = std::move(r.trajectory_csv());
    out.dense_csv = std::move(r.dense_csv());
    out.outer_iterations = r.outer_iterations();
    out.worst_violation = r.worst_violation();
    out.queue_time_s = r.queue_time_s();
    out.solve_time_s = r.solve_time_s();
    out.warm_start = r.warm_start();
    promise->set_value(std::move(out));
  });
  return future;
}

std::future<Result<CancelReply>> VertebraClient::Cancel(const std::string& request_id,
                                                        std::chrono::milliseconds timeout) {
  ServiceClient<CancelService>* client = impl_->cancel_.get();
  return std::async(std::launch::async, [client, request_id, timeout]() -> Result<CancelReply> {
    std::set<std::string> names;
    if (!client->WaitForServer(kAnyServer, timeout)) {
      return Unavailable("no vertebra/cancel server discovered within " + std::to_string(timeout.count()) + " ms");
    }
    for (const ServerInfo& s : client->servers())
      if (s.ready) names.insert(s.name);
    std::vector<std::future<Result<CancelService::Response>>> calls;
    CancelReply reply;
    for (const std::string& name : names) {
      CancelService::Request rq;
      rq.request_id(request_id);
      CallOptions co;
      co.target = name;
      co.timeout = timeout;
      calls.push_back(client->CallAsync(rq, co));
      reply.servers_asked.push_back(name);
    }
    Status first_error;
    for (auto& f : calls) {
      auto r = f.get();
      if (!r.ok()) {
        if (first_error.ok()) first_error = r.status();
        continue;
      }
      Status s = ReplyStatus(r->info());
      if (!s.ok()) {
        if (first_error.ok()) first_error = s;
        continue;
      }
      if (r->found()) reply.found = true;
      if (r->refused()) {
        reply.refused = true;
        if (reply.message.empty()) reply.message = "server '" + r->info().server_name() + "': " + r->message();
      }
    }
    if (!reply.found && !reply.refused && !first_error.ok()) return first_error;
    return reply;
  });
}

std::future<Result<IkService::Response>> VertebraClient::Ik(IkService::Request request, const std::string& target,
                                                            std::chrono::milliseconds timeout) {
  CallOptions call;
  call.target = target;
  call.timeout = timeout;
  auto promise = std::make_shared<std::promise<Result<IkService::Response>>>();
  auto future = promise->get_future();
  impl_->ik_->CallAsync(std::move(request), call, [promise](Result<IkService::Response> result) {
    if (result.ok() && result->info().status() != 0 && result->code() == 0) {
      result->code(kPlanInternal);  // the server core answered for the handler
      result->message(result->info().error());
    }
    promise->set_value(std::move(result));
  });
  return future;
}

std::future<Result<JointTrajectoryService::Response>> VertebraClient::JointTrajectory(
    JointTrajectoryService::Request request, const std::string& target, std::chrono::milliseconds timeout) {
  CallOptions call;
  call.target = target;
  call.timeout = timeout;
  auto promise = std::make_shared<std::promise<Result<JointTrajectoryService::Response>>>();
  auto future = promise->get_future();
  impl_->joint_trajectory_->CallAsync(
      std::move(request), call, [promise](Result<JointTrajectoryService::Response> result) {
        if (result.ok() && result->info().status() != 0 && result->code() == 0) {
          result->code(kPlanInternal);  // the server core answered for the handler
          result->message(result->info().error());
        }
        promise->set_value(std::move(result));
      });
  return future;
}

Status VertebraClient::SubscribeProgress(ProgressCallback callback) {
  {
    std::lock_guard<std::mutex> lock(impl_->mu_);
    impl_->progress_cb_ = std::move(callback);
    if (impl_->progress_reader_ != nullptr) return Status::Ok();
  }
  auto topic = impl_->node_->GetOrCreateTopic(kPlanProgressTopic,
                                              dds::TypeSupport(new SafeDeserializePubSubType<vertebra_msgs::msg::PlanProgressPubSubType>()));
  if (!topic.ok()) return topic.status();
  dds::TopicDescription* description = *topic;  // other clients' progress is dropped on arrival (client_id)
  dds::DataReaderQos qos = dds::DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = dds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 64;
  auto* reader = impl_->node_->subscriber()->create_datareader(description, qos, &impl_->listener_,
                                                               dds::StatusMask::data_available());
  if (reader == nullptr) return Internal("could not create the progress reader");
  std::lock_guard<std::mutex> lock(impl_->mu_);
  impl_->progress_reader_ = reader;
  return Status::Ok();
}

std::vector<std::string> VertebraClient::PlanServers() const {
  std::set<std::string> names;
  for (const ServerInfo& s : impl_->plan_->servers())
    if (s.ready) names.insert(s.name);
  return {names.begin(), names.end()};
}

std::vector<ServerInfo> VertebraClient::PlanServerInfos() const {
  std::vector<ServerInfo> out;
  for (const ServerInfo& s : impl_->plan_->servers())
    if (s.ready) out.push_back(s);
  return out;
}

bool VertebraClient::WaitForServers(size_t count, std::chrono::milliseconds timeout) const {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (true) {
    if (PlanServers().size() >= count) return true;
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace vertebra::service
