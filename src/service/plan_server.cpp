#include "vertebra/service/plan_server.h"

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <iomanip>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "vertebra/model/robot_model.h"
#include "vertebra/service/ik_service.h"
#include "vertebra/service/joint_trajectory_service.h"
#include "vertebra/service/plan_service.h"
#include "vertebra/job/plan_job.h"

namespace vertebra::service {

namespace dds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

Status PlanServerConfig::Validate() const {
  VERTEBRA_RETURN_IF_ERROR(ValidateServerName(name).WithContext("name"));
  if (domain < 0 || domain > 232) return InvalidArgument("domain: " + std::to_string(domain) + " is outside 0..232");
  if (robots.empty()) return InvalidArgument("robots: must name at least one robot");
  if (workers < 0 || workers > 256) return InvalidArgument("workers: must be in 0..256");
  if (queue_capacity < 0 || queue_capacity > 100000) return InvalidArgument("queue_capacity: must be in 0..100000");
  if (!std::isfinite(default_deadline_s) || default_deadline_s <= 0 || default_deadline_s > kMaxDeadlineS)
    return InvalidArgument("default_deadline_s: must be in (0, 3600]");
  if (threads_per_job < 1 || threads_per_job > 256) return InvalidArgument("threads_per_job: must be in 1..256");
  if (announce_ms < 10 || announce_ms > 10000) return InvalidArgument("announce_ms: must be in 10..10000");
  if (warm_start_cache < 0 || warm_start_cache > 64) return InvalidArgument("warm_start_cache: must be in 0..64");
  if (warm_start_clients < 1 || warm_start_clients > 4096)
    return InvalidArgument("warm_start_clients: must be in 1..4096");
  return Status::Ok();
}

Result<PlanServerConfig> PlanServerConfig::LoadYaml(const std::string& path) {
  PlanServerConfig c;
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    return NotFound(path + ": cannot be opened");
  } catch (const YAML::Exception& e) {
    return InvalidArgument(path + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) return InvalidArgument(path + ": expected a mapping at the top level");
  const std::set<std::string> known = {"name", "domain", "robots", "workers", "queue_capacity", "default_deadline_s",
                                       "threads_per_job", "announce_ms", "profiles_file", "participant_profile",
                                       "security", "warm_start_cache", "warm_start_clients"};
  std::string key;
  try {
    for (const auto& kv : root) {
      key = kv.first.as<std::string>();
      if (!known.count(key)) return InvalidArgument(path + ": unknown key '" + key + "'");
      const YAML::Node& v = kv.second;
      if (key == "name") c.name = v.as<std::string>();
      if (key == "domain") c.domain = v.as<int>();
      if (key == "robots") c.robots = v.as<std::vector<std::string>>();
      if (key == "workers") c.workers = v.as<int>();
      if (key == "queue_capacity") c.queue_capacity = v.as<int>();
      if (key == "default_deadline_s") c.default_deadline_s = v.as<double>();
      if (key == "threads_per_job") c.threads_per_job = v.as<int>();
      if (key == "announce_ms") c.announce_ms = v.as<int>();
      if (key == "warm_start_cache") c.warm_start_cache = v.as<int>();
      if (key == "warm_start_clients") c.warm_start_clients = v.as<int>();
      if (key == "profiles_file") {
        c.profiles_file = v.as<std::string>();
        if (!c.profiles_file.empty() && c.profiles_file[0] != '/')
          c.profiles_file = (std::filesystem::path(path).parent_path() / c.profiles_file).string();
      }
      if (key == "participant_profile") c.participant_profile = v.as<std::string>();
      if (key == "security" && !v.IsNull()) {
        if (!v.IsMap()) return InvalidArgument(path + ": key 'security': expected {dir: DIR, identity: NAME}");
        for (const auto& sk : v) {
          const std::string k = sk.first.as<std::string>();
          if (k == "dir") {
            c.security_dir = sk.second.as<std::string>();
            if (!c.security_dir.empty() && c.security_dir[0] != '/')
              c.security_dir = (std::filesystem::path(path).parent_path() / c.security_dir).string();
          } else if (k == "identity") {
            c.security_identity = sk.second.as<std::string>();
          } else {
            return InvalidArgument(path + ": key 'security': unknown key '" + k + "' (dir, identity)");
          }
        }
      }
    }
  } catch (const YAML::Exception& e) {
    return InvalidArgument(path + ": key '" + key + "': " + e.what());
  }
  Status valid = c.Validate();
  if (!valid.ok()) return valid.WithContext(path);
  return c;
}

namespace {

enum class CancelReason : int { kNone = 0, kUser = 1, kDeadline = 2, kShutdown = 3, kClientGone = 4 };

// Sends the outcome of a plan: to the service client's Responder, or to the
// action goal's get_result callers.
using ReplyFn = std::function<void(const Status& status, PlanService::Response response)>;

struct Job {
  std::string key, client_id, request_id;
  std::string goal_id;  // non-empty for an action goal (its UUID in hex)
  ProblemConfig config;
  RobotModelPtr model;
  std::string warm_start_id;     // the request's (empty: cold start)
  double warm_start_elapsed = 0; // [s]
  bool omit_csv = false;          // the reply without trajectory_csv and dense_csv
  ReplyFn reply;
  std::atomic<bool> cancel{false};
  std::atomic<int> reason{0};
  Clock::time_point received, deadline, started;
  double deadline_s = 0;
  bool running = false;  // guarded by Impl::mu_
};

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// The participant part of a request writer's GUID ("01.0f...|0.0.1.3" ->
// "01.0f..."): every endpoint of one DDS participant shares it, so a client's
// plan and cancel writers (or an action client's send_goal and cancel_goal
// writers) have the same prefix. With DDS Security the prefix is bound to the
// authenticated identity (a participant cannot claim another's prefix).
std::string ParticipantOf(const std::string& writer_guid) { return writer_guid.substr(0, writer_guid.find('|')); }

std::string Fixed(double v, int digits = 3) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(digits) << v;
  return os.str();
}

StatusCode HeaderCode(int32_t code) {
  switch (code) {
    case kPlanInternal: return StatusCode::kInternal;
    case kPlanBadRequest: return StatusCode::kInvalidArgument;
    case kPlanBusy: return StatusCode::kUnavailable;
    default: return StatusCode::kOk;
  }
}

}  // namespace

class PlanServer::Impl {
 public:
  Impl(std::shared_ptr<Node> node, PlanServerConfig config, Log log)
      : node_(std::move(node)), config_(std::move(config)), log_(std::move(log)) {}
  ~Impl() { Shutdown(); }

  Status Start();
  void Shutdown();
  const std::string& instance() const { return instance_; }
  PlanServerStats stats() const {
    std::lock_guard<std::mutex> lock(mu_);
    return stats_;
  }

 private:
  void OnPlan(const PlanService::Request& request, Responder<PlanService> responder);
  // Validates and queues a plan (service request or action goal).
  void Submit(const PlanService::Request& request, const std::string& client_id, ReplyFn reply,
              const std::string& goal_id);
  // Sets the cancel flag of request `request_id` of a client on participant
  // `participant` (ParticipantOf), removes it from the queue (answered code
  // 6); returns its PlanState, 0 if not found. A request of that id from
  // another participant only sets *refused (when given) and is left alone.
  uint32_t CancelRequest(const std::string& request_id, const std::string& participant, bool* refused = nullptr);
  // Cancels every request of client `client_id` (its request writer left):
  // running ones stop at the next iteration, queued ones as soon as a worker
  // takes them (no DDS thread waits for a reply that goes nowhere).
  void CancelClient(const std::string& client_id) noexcept;
  // The action (vertebra/plan/_action/*).
  void OnSendGoal(const PlanSendGoalService::Request& request, Responder<PlanSendGoalService> responder);
  void OnGetResult(const PlanGetResultService::Request& request, Responder<PlanGetResultService> responder);
  void OnCancelGoal(const PlanCancelGoalService::Request& request, Responder<PlanCancelGoalService> responder);
  void FinishGoal(const std::string& id, const PlanService::Response& r);
  void SetGoalStatus(const std::string& id, int8_t status);
  void PublishGoalStatus() noexcept;
  bool OwnsGoal(const std::array<uint8_t, 16>& uuid) const;
  void OnCancel(const CancelService::Request& request, Responder<CancelService> responder);
  Status OnIk(const IkService::Request& request, IkService::Response& response);
  Status OnJointTrajectory(const JointTrajectoryService::Request& request, JointTrajectoryService::Response& response);
  void WorkerLoop();
  void WatchdogLoop();
  void RunJob(const std::shared_ptr<Job>& job);
  void Reply(const std::shared_ptr<Job>& job, PlanService::Response response);
  void ReplyNow(const ReplyFn& reply, const std::string& client_id, const std::string& request_id,
                int32_t code, const std::string& field, const std::string& message, Clock::time_point received);
  void Publish(const Job& job, uint32_t state, const OuterIteration* it) noexcept;
  void LogLine(const std::string& line) noexcept {
    try {
      if (log_) log_(line);
    } catch (...) {
    }
  }

  std::shared_ptr<Node> node_;
  const PlanServerConfig config_;
  const Log log_;
  std::map<std::string, RobotModelPtr> models_;
  std::string robot_list_;
  std::string instance_;
  std::unique_ptr<ServiceServer<PlanService>> plan_server_;
  std::unique_ptr<ServiceServer<CancelService>> cancel_server_;
  std::unique_ptr<ServiceServer<IkService>> ik_server_;
  std::atomic<uint64_t> ik_sequence_{0};  // IK requests received (their log id)
  std::unique_ptr<ServiceServer<JointTrajectoryService>> joint_trajectory_server_;
  std::map<std::string, std::shared_ptr<const RobotIk>> iks_;
  dds::DataWriter* progress_writer_ = nullptr;
  dds::DataWriter* feedback_writer_ = nullptr;  // action feedback, guarded by progress_mu_
  dds::DataWriter* status_writer_ = nullptr;    // action status, guarded by progress_mu_
  std::mutex progress_mu_;
  std::unique_ptr<ServiceServer<PlanSendGoalService>> send_goal_server_;
  std::unique_ptr<ServiceServer<PlanGetResultService>> get_result_server_;
  std::unique_ptr<ServiceServer<PlanCancelGoalService>> cancel_goal_server_;
  struct ActionGoal {
    std::array<uint8_t, 16> uuid{};
    std::string participant;  // of the send_goal client (ParticipantOf): only it may cancel
    builtin_interfaces::msg::Time stamp;
    int8_t status = kGoalAccepted;
    bool done = false;
    vertebra_msgs::action::Plan_Result result;
    std::vector<Responder<PlanGetResultService>> waiting;  // get_result calls before the end
  };
  mutable std::mutex goals_mu_;
  std::map<std::string, ActionGoal> goals_;  // by GoalIdHex
  std::deque<std::string> finished_goals_;    // oldest first; at most kKeptGoals are kept
  static constexpr size_t kKeptGoals = 256;

  // The warm-start cache (PlanServerConfig::warm_start_cache): per client/robot pair
  // (key: participant + "\n" + robot) its last solved plans, most recently used first;
  // the pairs likewise. A plan is shared with the jobs warm-starting from it, and its
  // mutex keeps two of them from reading its problem at once (constraints keep scratch
  // space).
  struct CachedPlan {
    std::string request_id;
    std::shared_ptr<const PlanJobResult> job;
    std::shared_ptr<std::mutex> in_use = std::make_shared<std::mutex>();
  };
  struct CacheSlot {
    std::string key;
    std::deque<CachedPlan> plans;
  };
  static std::string CacheKey(const std::string& client_id, const std::string& robot) {
    return ParticipantOf(client_id) + "\n" + robot;
  }
  std::optional<CachedPlan> CacheFind(const std::string& key, const std::string& request_id);
  // Returns the plans it evicted: the caller destroys them after the reply has
  // gone out (a cached PlanJobResult holds a whole Ceres problem; freeing one took
  // about 1 ms, which sat between the solve and the reply).
  std::vector<CachedPlan> CacheInsert(const std::string& key, CachedPlan plan);
  void CacheDropClient(const std::string& client_id);
  std::mutex cache_mu_;
  std::deque<CacheSlot> cache_;

  mutable std::mutex mu_;
  std::condition_variable cv_;        // workers: queue or stop
  std::condition_variable watch_cv_;  // watchdog
  bool accepting_ = false, stop_workers_ = false, stop_watchdog_ = false, shut_down_ = false;
  std::deque<std::shared_ptr<Job>> queue_;
  std::map<std::string, std::shared_ptr<Job>> active_;  // queued or running, by key
  std::vector<std::thread> workers_;
  std::thread watchdog_;
  std::atomic<uint64_t> next_id_{0};
  PlanServerStats stats_;
};

Status PlanServer::Impl::Start() {
  for (const std::string& id : config_.robots) {
    auto model = LoadRobot(id);
    if (!model.ok()) return model.status().WithContext("robots: '" + id + "'");
    models_[id] = *model;
    auto ik = RobotIk::FromModel(**model);
    if (!ik.ok()) return ik.status().WithContext("robots: '" + id + "': IK");
    iks_[id] = std::make_shared<const RobotIk>(std::move(ik).value());
  }
  for (const auto& m : models_) robot_list_ += (robot_list_.empty() ? "" : ", ") + m.first;

  auto topic = node_->GetOrCreateTopic(kPlanProgressTopic, dds::TypeSupport(new vertebra_msgs::msg::PlanProgressPubSubType()));
  if (!topic.ok()) return topic.status();
  dds::DataWriterQos qos = dds::DATAWRITER_QOS_DEFAULT;
  qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  qos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(0, 50000000);
  qos.durability().kind = dds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 32;
  progress_writer_ = node_->publisher()->create_datawriter(*topic, qos);
  if (progress_writer_ == nullptr) return Internal("could not create the progress writer");
  // The action's topics, with rcl_action's default QoS: feedback reliable,
  // volatile, keep last 10; status reliable, transient local, keep last 1.
  auto feedback_topic = node_->GetOrCreateTopic(
      kPlanFeedbackTopic, dds::TypeSupport(new vertebra_msgs::action::Plan_FeedbackMessagePubSubType()));
  if (!feedback_topic.ok()) return feedback_topic.status();
  auto status_topic = node_->GetOrCreateTopic(kPlanStatusTopic,
                                              dds::TypeSupport(new action_msgs::msg::GoalStatusArrayPubSubType()));
  if (!status_topic.ok()) return status_topic.status();
  dds::DataWriterQos feedback_qos = qos;
  feedback_qos.history().depth = 10;
  dds::DataWriterQos status_qos = qos;
  status_qos.durability().kind = dds::TRANSIENT_LOCAL_DURABILITY_QOS;
  status_qos.history().depth = 1;
  feedback_writer_ = node_->publisher()->create_datawriter(*feedback_topic, feedback_qos);
  status_writer_ = node_->publisher()->create_datawriter(*status_topic, status_qos);
  if (feedback_writer_ == nullptr || status_writer_ == nullptr) return Internal("could not create the action writers");

  const int workers = config_.workers > 0 ? config_.workers
                                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  {
    std::lock_guard<std::mutex> lock(mu_);
    accepting_ = true;
  }
  for (int i = 0; i < workers; ++i) workers_.emplace_back([this] { WorkerLoop(); });
  watchdog_ = std::thread([this] { WatchdogLoop(); });

  ServerOptions options;
  options.server_name = config_.name;
  options.announce_period = std::chrono::milliseconds(config_.announce_ms);
  options.load = [this, workers](uint32_t* queue, uint32_t* busy, uint32_t* count) {
    std::lock_guard<std::mutex> lock(mu_);
    *queue = static_cast<uint32_t>(queue_.size());
    *busy = static_cast<uint32_t>(active_.size() - std::min(active_.size(), queue_.size()));
    *count = static_cast<uint32_t>(workers);
  };
  auto cancel = ServiceServer<CancelService>::CreateAsync(
      node_, options, [this](const CancelService::Request& rq, Responder<CancelService> r) { OnCancel(rq, r); });
  if (!cancel.ok()) return cancel.status();
  cancel_server_ = std::move(cancel).value();
  ServerOptions ik_options = options;
  ik_options.dispatch_on_dds_thread = true;  // an IK query takes microseconds
  auto ik = ServiceServer<IkService>::Create(
      node_, ik_options, [this](const IkService::Request& rq, IkService::Response& rs) { return OnIk(rq, rs); });
  if (!ik.ok()) return ik.status();
  ik_server_ = std::move(ik).value();
  auto jt = ServiceServer<JointTrajectoryService>::Create(
      node_, options, [this](const JointTrajectoryService::Request& rq, JointTrajectoryService::Response& rs) {
        return OnJointTrajectory(rq, rs);
      });
  if (!jt.ok()) return jt.status();
  joint_trajectory_server_ = std::move(jt).value();
  auto send_goal = ServiceServer<PlanSendGoalService>::CreateAsync(
      node_, options, [this](const PlanSendGoalService::Request& rq, Responder<PlanSendGoalService> r) {
        OnSendGoal(rq, r);
      });
  if (!send_goal.ok()) return send_goal.status();
  send_goal_server_ = std::move(send_goal).value();
  ServerOptions owner_options = options;  // only the server that has the goal answers
  owner_options.route = [this](const void* rq) {
    return OwnsGoal(static_cast<const PlanGetResultService::Request*>(rq)->goal_id().uuid()) ? 1 : -1;
  };
  auto get_result = ServiceServer<PlanGetResultService>::CreateAsync(
      node_, owner_options,
      [this](const PlanGetResultService::Request& rq, Responder<PlanGetResultService> r) { OnGetResult(rq, r); });
  if (!get_result.ok()) return get_result.status();
  get_result_server_ = std::move(get_result).value();
  owner_options.route = [this](const void* rq) {
    const auto& uuid = static_cast<const PlanCancelGoalService::Request*>(rq)->goal_info().goal_id().uuid();
    const bool all = uuid == std::array<uint8_t, 16>{};
    return all || OwnsGoal(uuid) ? 1 : -1;
  };
  auto cancel_goal = ServiceServer<PlanCancelGoalService>::CreateAsync(
      node_, owner_options, [this](const PlanCancelGoalService::Request& rq, Responder<PlanCancelGoalService> r) {
        OnCancelGoal(rq, r);
      });
  if (!cancel_goal.ok()) return cancel_goal.status();
  cancel_goal_server_ = std::move(cancel_goal).value();
  ServerOptions plan_options = options;
  plan_options.on_client_gone = [this](const std::string& writer) {
    CancelClient(writer);
    CacheDropClient(writer);
  };
  auto plan = ServiceServer<PlanService>::CreateAsync(
      node_, plan_options, [this](const PlanService::Request& rq, Responder<PlanService> r) { OnPlan(rq, std::move(r)); });
  if (!plan.ok()) return plan.status();
  plan_server_ = std::move(plan).value();
  instance_ = plan_server_->instance();
  LogLine("serving '" + config_.name + "' (" + instance_ + ") on domain " + std::to_string(node_->domain_id()) +
          ": robots " + robot_list_ + "; " + std::to_string(workers) + " workers, queue " +
          std::to_string(config_.queue_capacity) + ", " + std::to_string(config_.threads_per_job) +
          " solver thread(s) per job");
  return Status::Ok();
}

void PlanServer::Impl::Publish(const Job& job, uint32_t state, const OuterIteration* it) noexcept {
  try {
    PlanProgress p;
    p.client_id(job.client_id);
    p.request_id(job.request_id);
    p.server_name(config_.name);
    p.state(state);
    if (it != nullptr) {
      p.outer_iteration(static_cast<uint32_t>(it->outer));
      p.inner_iterations(static_cast<uint32_t>(it->inner_iterations));
      p.cost(it->cost);
      p.worst_violation(it->violations.Worst());
    }
    p.elapsed_s(Seconds(Clock::now() - job.received));
    if (!job.goal_id.empty() && state == kPlanRunning && it == nullptr) SetGoalStatus(job.goal_id, kGoalExecuting);
    // Nothing non-finite is published: an iterate with a NaN / Inf cost or
    // violation gets no progress or feedback sample (the reply says the rest).
    if (!NonFiniteField(p).empty()) return;
    std::lock_guard<std::mutex> lock(progress_mu_);
    if (progress_writer_ != nullptr) progress_writer_->write(&p);
    if (!job.goal_id.empty() && it != nullptr && feedback_writer_ != nullptr) {
      vertebra_msgs::action::Plan_FeedbackMessage f;
      {
        std::lock_guard<std::mutex> goals(goals_mu_);
        auto g = goals_.find(job.goal_id);
        if (g != goals_.end()) f.goal_id().uuid(g->second.uuid);
      }
      f.feedback().outer_iteration(p.outer_iteration());
      f.feedback().inner_iterations(p.inner_iterations());
      f.feedback().cost(p.cost());
      f.feedback().worst_violation(p.worst_violation());
      f.feedback().elapsed_s(p.elapsed_s());
      feedback_writer_->write(&f);
    }
  } catch (...) {
  }
}

void PlanServer::Impl::ReplyNow(const ReplyFn& reply, const std::string& client_id,
                                const std::string& request_id, int32_t code, const std::string& field,
                                const std::string& message, Clock::time_point received) {
  PlanService::Response r;
  r.request_id(request_id);
  r.code(code);
  r.error_field(field);
  r.message(message);
  reply(Status(HeaderCode(code), HeaderCode(code) == StatusCode::kOk ? "" : message), std::move(r));
  LogLine("request " + client_id + " " + request_id + " kind=plan status=" + std::to_string(code) + " (" +
          PlanCodeName(code) + ") time=" + Fixed(Seconds(Clock::now() - received)) + "s" +
          (message.empty() ? "" : ": " + message));
}

void PlanServer::Impl::OnPlan(const PlanService::Request& request, Responder<PlanService> responder) {
  Submit(request, responder.client_id(),
         [responder](const Status& status, PlanService::Response r) { responder.Reply(status, std::move(r)); }, "");
}

void PlanServer::Impl::Submit(const PlanService::Request& request, const std::string& client_id, ReplyFn responder,
                              const std::string& goal_id) {
  const auto received = Clock::now();
  std::string request_id = request.request_id();
  {
    std::lock_guard<std::mutex> lock(mu_);
    ++stats_.received;
  }
  std::string field;
  auto config = PlanRequestToConfig(request, &field);
  if (!config.ok()) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      ++stats_.bad_requests;
    }
    return ReplyNow(responder, client_id, request_id, kPlanBadRequest, field, config.status().message(), received);
  }
  auto model = models_.find(config->robot);
  if (model == models_.end()) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      ++stats_.bad_requests;
    }
    return ReplyNow(responder, client_id, request_id, kPlanBadRequest, "robot",
                    "field 'robot': '" + config->robot + "' is not loaded by server '" + config_.name +
                        "' (loaded: " + robot_list_ + ")",
                    received);
  }
  if (config->threads <= 0 || config->threads > config_.threads_per_job) config->threads = config_.threads_per_job;
  if (request_id.empty()) request_id = "server-" + std::to_string(next_id_++);

  auto job = std::make_shared<Job>();
  job->client_id = client_id;
  job->request_id = request_id;
  job->key = client_id + "\n" + request_id;
  job->config = std::move(config).value();
  job->model = model->second;
  job->warm_start_id = request.warm_start_id();
  job->warm_start_elapsed = request.warm_start_elapsed();
  job->omit_csv = request.omit_csv();
  job->reply = responder;
  job->goal_id = goal_id;
  job->received = received;
  job->deadline_s = request.deadline_s() > 0 ? request.deadline_s() : config_.default_deadline_s;
  job->deadline = received + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(job->deadline_s));

  int32_t refuse = kPlanOk;
  std::string why;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (!accepting_) {
      refuse = kPlanBusy;
      why = "server '" + config_.name + "' is shutting down";
    } else if (active_.count(job->key)) {
      refuse = kPlanBadRequest;
      why = "field 'request_id': '" + request_id + "' is already queued or running for this client";
    } else if (queue_.size() >= static_cast<size_t>(config_.queue_capacity)) {
      refuse = kPlanBusy;
      why = "server '" + config_.name + "' is busy: " + std::to_string(queue_.size()) + " requests queued (capacity " +
            std::to_string(config_.queue_capacity) + ")";
    }
    if (refuse == kPlanBusy) ++stats_.busy;
    if (refuse == kPlanBadRequest) ++stats_.bad_requests;
    if (refuse == kPlanOk) {
      queue_.push_back(job);
      active_[job->key] = job;
    }
  }
  if (refuse != kPlanOk) {
    return ReplyNow(responder, client_id, request_id, refuse, refuse == kPlanBadRequest ? "request_id" : "", why,
                    received);
  }
  Publish(*job, kPlanQueued, nullptr);
  cv_.notify_one();
  watch_cv_.notify_all();
}

// Authorization: a cancel is honoured only from the participant that sent the
// request (ParticipantOf its request writer); from any other it is refused
// (refused = true, ReplyInfo status 0: the service worked, the cancel did not).
void PlanServer::Impl::OnCancel(const CancelService::Request& request, Responder<CancelService> responder) {
  const auto received = Clock::now();
  CancelService::Response response;
  if (request.request_id().empty() || request.request_id().size() > kMaxIdLength) {
    responder.Reply(InvalidArgument("field 'request_id': must have 1.." + std::to_string(kMaxIdLength) + " characters"),
                    response);
    return;
  }
  bool refused = false;
  const uint32_t state = CancelRequest(request.request_id(), ParticipantOf(responder.client_id()), &refused);
  response.found(state != 0);
  response.state(state);
  response.refused(refused && state == 0);
  if (response.refused()) {
    response.message("refused: request '" + request.request_id() +
                     "' was sent by another participant; only the client that sent a request may cancel it");
  }
  const std::string outcome = state == kPlanRunning   ? "running, cancelling"
                              : state == kPlanQueued  ? "queued, cancelled"
                              : response.refused()    ? "refused: sent by another participant"
                                                      : "not found";
  responder.Reply(Status::Ok(), response);
  LogLine("request " + responder.client_id() + " cancel:" + request.request_id() + " kind=cancel status=0 (" + outcome +
          ") time=" + Fixed(Seconds(Clock::now() - received)) + "s");
}

void PlanServer::Impl::CancelClient(const std::string& client_id) noexcept {
  try {
    int running = 0, queued = 0;
    {
      std::lock_guard<std::mutex> lock(mu_);
      for (auto& [key, job] : active_) {
        if (job->client_id != client_id) continue;
        int expected = 0;
        job->reason.compare_exchange_strong(expected, static_cast<int>(CancelReason::kClientGone));
        job->cancel = true;  // a queued job ends as soon as a worker takes it
        ++(job->running ? running : queued);
      }
    }
    cv_.notify_all();
    if (running + queued == 0) return;
    LogLine("client " + client_id + " left: cancelling " + std::to_string(running) + " running and " +
            std::to_string(queued) + " queued request(s)");
  } catch (...) {
  }
}

uint32_t PlanServer::Impl::CancelRequest(const std::string& request_id, const std::string& participant,
                                         bool* refused) {
  std::vector<std::shared_ptr<Job>> dequeued;
  uint32_t state = 0;
  {
    std::lock_guard<std::mutex> lock(mu_);
    for (auto& [key, job] : active_) {
      if (job->request_id != request_id) continue;
      if (ParticipantOf(job->client_id) != participant) {
        if (refused != nullptr) *refused = true;
        continue;
      }
      int expected = 0;
      job->reason.compare_exchange_strong(expected, static_cast<int>(CancelReason::kUser));
      job->cancel = true;
      if (job->running) {
        state = std::max<uint32_t>(state, kPlanRunning);
      } else {
        state = std::max<uint32_t>(state, kPlanQueued);
        dequeued.push_back(job);
      }
    }
    for (const auto& job : dequeued) {
      active_.erase(job->key);
      queue_.erase(std::remove(queue_.begin(), queue_.end(), job), queue_.end());
      ++stats_.cancelled;
    }
  }
  for (const auto& job : dequeued) {
    ReplyNow(job->reply, job->client_id, job->request_id, kPlanCancelled, "", "cancelled while queued",
             job->received);
  }
  return state;
}

// IK queries take microseconds: answered on the DDS thread that delivers them
// (ServerOptions::dispatch_on_dds_thread), never queued behind plans. Logged
// like every request, with a per-server sequence number as the id (IK
// requests carry no request_id).
Status PlanServer::Impl::OnIk(const IkService::Request& request, IkService::Response& response) {
  const auto received = Clock::now();
  const uint64_t seq = ++ik_sequence_;
  auto log = [&](const Status& s) {
    LogLine("request - ik#" + std::to_string(seq) +
            " kind=ik status=" + std::to_string(response.code()) + (s.ok() ? "" : " (" + s.message().substr(0, 200) + ")") +
            " time=" + Fixed(Seconds(Clock::now() - received), 6) + "s");
  };
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (!accepting_) {
      Status s = Unavailable("server '" + config_.name + "' is shutting down");
      log(s);
      return s;
    }
  }
  auto model = models_.find(request.robot());
  if (model == models_.end()) {
    response.code(kPlanBadRequest);
    response.error_field("robot");
    response.message("field 'robot': '" + request.robot().substr(0, kMaxIdLength) + "' is not loaded by server '" +
                     config_.name + "' (loaded: " + robot_list_ + ")");
    Status s = InvalidArgument(response.message());
    log(s);
    return s;
  }
  std::string field;
  Status s = SolveIkRequest(*model->second, *iks_.at(model->first), request, &response, &field);
  if (!s.ok()) {
    response.code(s.code() == StatusCode::kInvalidArgument ? kPlanBadRequest : kPlanInternal);
    response.error_field(field);
    response.message(s.message());
  }
  log(s);
  return s;
}

// Whole-plan conversions run inline on the joint-trajectory server's own
// dispatch thread (not a DDS thread: they take milliseconds), one at a time
// in arrival order, not on the plan worker pool: a conversion costs about
// 10 us per sample (tens of milliseconds for a typical plan at 1 kHz, under a
// second at the reply-size limit), so it neither waits behind minutes-long
// solves nor takes a solver worker, and it needs no queue, deadline or
// cancel. It uses threads_per_job threads (PlanToJoints gives the same output
// for any count). One log line per request.
Status PlanServer::Impl::OnJointTrajectory(const JointTrajectoryService::Request& request,
                                           JointTrajectoryService::Response& response) {
  const auto received = Clock::now();
  bool accepting;
  {
    std::lock_guard<std::mutex> lock(mu_);
    ++stats_.joint_trajectories;
    accepting = accepting_;
  }
  Status s;
  std::string robot;
  if (!accepting) {
    response.code(kPlanBusy);
    response.message("server '" + config_.name + "' is shutting down");
    s = Unavailable(response.message());
  } else {
    s = ConvertJointTrajectoryRequest(models_, request, &response, &robot, config_.threads_per_job);
  }
  response.convert_time_s(Seconds(Clock::now() - received));
  if (response.code() == kPlanBadRequest) {
    std::lock_guard<std::mutex> lock(mu_);
    ++stats_.bad_requests;
  }
  const size_t samples = response.t().size(), joints = response.joint_names().size();
  LogLine("request - kind=joint_trajectory status=" +
          std::to_string(response.code()) + " (" + JointTrajectoryCodeName(response.code()) + ") time=" +
          Fixed(response.convert_time_s()) + "s robot=" + (robot.empty() ? "-" : robot) +
          " samples=" + std::to_string(samples) + " joints=" + std::to_string(joints) +
          " plan_bytes=" + std::to_string(request.plan_json().size()) +
          (response.message().empty() ? "" : ": " + response.message()));
  return s;
}

std::optional<PlanServer::Impl::CachedPlan> PlanServer::Impl::CacheFind(const std::string& key,
                                                                       const std::string& request_id) {
  std::lock_guard<std::mutex> lock(cache_mu_);
  for (size_t i = 0; i < cache_.size(); ++i) {
    if (cache_[i].key != key) continue;
    std::deque<CachedPlan>& plans = cache_[i].plans;
    for (size_t j = 0; j < plans.size(); ++j) {
      if (plans[j].request_id != request_id) continue;
      CachedPlan found = plans[j];
      plans.erase(plans.begin() + j);
      plans.push_front(found);
      CacheSlot slot = std::move(cache_[i]);
      cache_.erase(cache_.begin() + i);
      cache_.push_front(std::move(slot));
      return found;
    }
    return std::nullopt;
  }
  return std::nullopt;
}

std::vector<PlanServer::Impl::CachedPlan> PlanServer::Impl::CacheInsert(const std::string& key, CachedPlan plan) {
  std::vector<CachedPlan> evicted;
  if (config_.warm_start_cache <= 0) return evicted;
  std::lock_guard<std::mutex> lock(cache_mu_);
  auto slot = std::find_if(cache_.begin(), cache_.end(), [&](const CacheSlot& c) { return c.key == key; });
  CacheSlot moved;
  if (slot != cache_.end()) {
    moved = std::move(*slot);
    cache_.erase(slot);
  } else {
    moved.key = key;
  }
  auto same = std::find_if(moved.plans.begin(), moved.plans.end(),
                           [&](const CachedPlan& c) { return c.request_id == plan.request_id; });
  if (same != moved.plans.end()) {
    evicted.push_back(std::move(*same));
    moved.plans.erase(same);
  }
  moved.plans.push_front(std::move(plan));
  while (moved.plans.size() > static_cast<size_t>(config_.warm_start_cache)) {
    evicted.push_back(std::move(moved.plans.back()));
    moved.plans.pop_back();
  }
  cache_.push_front(std::move(moved));
  while (cache_.size() > static_cast<size_t>(config_.warm_start_clients)) {
    for (CachedPlan& c : cache_.back().plans) evicted.push_back(std::move(c));
    cache_.pop_back();
  }
  return evicted;
}

void PlanServer::Impl::CacheDropClient(const std::string& client_id) {
  const std::string prefix = ParticipantOf(client_id) + "\n";
  std::lock_guard<std::mutex> lock(cache_mu_);
  cache_.erase(std::remove_if(cache_.begin(), cache_.end(),
                              [&](const CacheSlot& c) { return c.key.compare(0, prefix.size(), prefix) == 0; }),
               cache_.end());
}

void PlanServer::Impl::WatchdogLoop() {
  std::unique_lock<std::mutex> lock(mu_);
  while (!stop_watchdog_) {
    const auto now = Clock::now();
    auto wake = now + std::chrono::milliseconds(200);
    std::vector<std::shared_ptr<Job>> expired;
    for (auto& [key, job] : active_) {
      if (job->deadline <= now) {
        if (job->cancel.load()) continue;
        int expected = 0;
        job->reason.compare_exchange_strong(expected, static_cast<int>(CancelReason::kDeadline));
        job->cancel = true;
        if (!job->running) expired.push_back(job);
      } else {
        wake = std::min(wake, job->deadline);
      }
    }
    for (const auto& job : expired) {
      active_.erase(job->key);
      queue_.erase(std::remove(queue_.begin(), queue_.end(), job), queue_.end());
      ++stats_.deadlines;
    }
    if (!expired.empty()) {
      lock.unlock();
      for (const auto& job : expired) {
        ReplyNow(job->reply, job->client_id, job->request_id, kPlanTimeLimit, "",
                 "deadline of " + Fixed(job->deadline_s) + " s reached while queued; no iterate", job->received);
      }
      lock.lock();
      continue;
    }
    watch_cv_.wait_until(lock, wake);
  }
}

void PlanServer::Impl::WorkerLoop() {
  while (true) {
    std::shared_ptr<Job> job;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [this] { return stop_workers_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stop_workers_
      job = queue_.front();
      queue_.pop_front();
      job->running = true;
      job->started = Clock::now();
    }
    try {
      RunJob(job);
    } catch (const std::exception& e) {
      ReplyNow(job->reply, job->client_id, job->request_id, kPlanInternal, "",
               std::string("internal error: ") + e.what(), job->received);
    } catch (...) {
      ReplyNow(job->reply, job->client_id, job->request_id, kPlanInternal, "", "internal error", job->received);
    }
    {
      std::lock_guard<std::mutex> lock(mu_);
      active_.erase(job->key);
    }
  }
}

void PlanServer::Impl::RunJob(const std::shared_ptr<Job>& job) {
  // The warm start: a cached plan of this client and robot, or a cold start that says why.
  const std::string cache_key = CacheKey(job->client_id, job->config.robot);
  std::optional<CachedPlan> previous;
  std::string warm_note = "cold start";
  if (!job->warm_start_id.empty()) {
    previous = CacheFind(cache_key, job->warm_start_id);
    if (previous) {
      const double horizon = previous->job->problem->trajectory().duration();
      if (!(job->warm_start_elapsed < horizon)) {
        {
          std::lock_guard<std::mutex> lock(mu_);
          ++stats_.bad_requests;
          active_.erase(job->key);
        }
        Publish(*job, kPlanDone, nullptr);
        return ReplyNow(job->reply, job->client_id, job->request_id, kPlanBadRequest, "warm_start_elapsed",
                        "field 'warm_start_elapsed': " + Fixed(job->warm_start_elapsed, 4) +
                            " s, expected a time in [0, " + Fixed(horizon, 4) + ") s (the horizon of plan '" +
                            job->warm_start_id + "')",
                        job->received);
      }
      std::ostringstream os;
      os << "warm start from '" << job->warm_start_id << "' shifted by " << job->warm_start_elapsed << " s";
      warm_note = os.str();
    } else {
      warm_note = "cold start: no cached plan '" + job->warm_start_id + "' of this client and robot on server '" +
                  config_.name + "' (" + instance_ + ")";
    }
    std::lock_guard<std::mutex> lock(mu_);
    ++(previous ? stats_.warm_starts : stats_.warm_start_misses);
  }
  Publish(*job, kPlanRunning, nullptr);
  PlanJobOptions options;
  options.model = job->model;
  options.cancel = &job->cancel;
  std::unique_lock<std::mutex> previous_in_use;
  if (previous) {
    previous_in_use = std::unique_lock<std::mutex>(*previous->in_use);
    const PlanningProblem* p = previous->job->problem.get();
    options.warm_start = PlanWarmStart{&p->trajectory(), job->warm_start_elapsed, p,
                                       "cached plan '" + job->warm_start_id + "'"};
  }
  Job* raw = job.get();
  options.on_outer_iteration = [this, raw](const OuterIteration& it) { Publish(*raw, kPlanRunning, &it); };
  PlanJobResult result;
  if (!job->cancel.load()) result = RunPlanJob(job->config, options);
  if (previous_in_use.owns_lock()) previous_in_use.unlock();
  previous.reset();
  if (!result.report.is_null()) {
    if (!job->warm_start_id.empty() && !result.report.contains("warm_start"))
      result.report["warm_start"] = {{"requested", job->warm_start_id}, {"used", false}, {"note", warm_note}};
    else if (result.report.contains("warm_start"))
      result.report["warm_start"].update({{"requested", job->warm_start_id}, {"used", true}, {"note", warm_note}});
  }

  std::vector<CachedPlan> evicted;  // destroyed after the reply (CacheInsert)
  PlanService::Response r;
  r.request_id(job->request_id);
  const auto reason = static_cast<CancelReason>(job->reason.load());
  int32_t code = result.exit_code;
  std::string message = result.message;
  if (job->cancel.load() && !result.problem && result.exit_code == kExitBadInput && result.message.empty()) {
    code = kPlanCancelled;  // cancelled before the solve began
    message = "cancelled";
  }
  if (code == kExitCancelled || code == kPlanCancelled) {
    if (reason == CancelReason::kDeadline) {
      code = kPlanTimeLimit;
      message = "deadline of " + Fixed(job->deadline_s) + " s reached; best iterate returned";
    } else if (reason == CancelReason::kClientGone) {
      message = "cancelled: the requesting client left the domain";
    } else if (reason == CancelReason::kShutdown) {
      message = "cancelled: server '" + config_.name + "' is shutting down";
    } else {
      message = "cancelled by request";
    }
  }
  if (code == kExitBadInput) {
    const std::string key = "field '";
    const size_t a = message.find(key);
    if (a != std::string::npos) {
      const size_t b = message.find('\'', a + key.size());
      if (b != std::string::npos) r.error_field(message.substr(a + key.size(), b - a - key.size()));
    }
    if (r.error_field().empty()) r.error_field("request");
  }
  if (result.problem) {
    // The texts vertebra-solve writes (SerializePlanOutputs shares every
    // serializer with WritePlanOutputs), straight into the reply.
    Result<PlanOutputs> outputs = SerializePlanOutputs(result, /*with_csv=*/!job->omit_csv);
    if (outputs.ok()) {
      r.has_plan(true);
      r.plan_json(std::move(outputs->plan_json));
      r.report_json(std::move(outputs->report_json));
      r.trajectory_csv(std::move(outputs->trajectory_csv));
      r.dense_csv(std::move(outputs->dense_csv));
    } else {
      code = kPlanInternal;
      message = "serializing the outputs failed: " + outputs.status().message();
    }
    r.outer_iterations(static_cast<uint32_t>(result.solve.outer_iterations));
    r.worst_violation(result.solve.violations.Worst());
  } else if (!result.report.is_null()) {
    r.report_json(result.report.dump(2) + "\n");
  }
  r.code(code);
  r.message(message);
  r.warm_start(warm_note);
  // Kept for later warm starts by id before the reply goes out (the client's next
  // request may name this one at once).
  if (r.has_plan() && code != kPlanInternal && config_.warm_start_cache > 0) {
    CachedPlan entry;
    entry.request_id = job->request_id;
    entry.job = std::make_shared<const PlanJobResult>(std::move(result));
    evicted = CacheInsert(cache_key, std::move(entry));
  }
  r.queue_time_s(Seconds(job->started - job->received));
  r.solve_time_s(Seconds(Clock::now() - job->started));
  Publish(*job, kPlanDone, nullptr);
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (code == kPlanOk || code == kPlanInfeasible) ++stats_.solved;
    if (code == kPlanCancelled) ++stats_.cancelled;
    if (code == kPlanTimeLimit) ++stats_.deadlines;
    // Finished before the reply goes out, so a cancel that follows the
    // reply finds nothing.
    active_.erase(job->key);
    if (code == kPlanBadRequest) ++stats_.bad_requests;
  }
  const double queue_s = r.queue_time_s(), solve_s = r.solve_time_s();
  job->reply(Status(HeaderCode(code), HeaderCode(code) == StatusCode::kOk ? "" : message), std::move(r));
  LogLine("request " + job->client_id + " " + job->request_id + " kind=plan status=" + std::to_string(code) + " (" +
          PlanCodeName(code) + ") time=" + Fixed(Seconds(Clock::now() - job->received)) + "s queue=" + Fixed(queue_s) +
          "s solve=" + Fixed(solve_s) + "s" + (message.empty() ? "" : ": " + message) +
          (job->warm_start_id.empty() ? "" : " [" + warm_note + "]"));
}

// ------------------------------------------------------------------ action
// A goal is accepted at once (unless its id is in use) and planned exactly
// like a vertebra/plan request whose request_id is the goal id in hex; every
// outcome, including a bad request (code 2) or a full queue (code 5), is the
// goal's result: code 0 SUCCEEDED, 6 CANCELED, anything else ABORTED. The
// result's plan files are those of the plan service, byte for byte.
void PlanServer::Impl::OnSendGoal(const PlanSendGoalService::Request& request,
                                  Responder<PlanSendGoalService> responder) {
  PlanSendGoalService::Response response;
  const std::string id = GoalIdHex(request.goal_id().uuid());
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  builtin_interfaces::msg::Time stamp;
  stamp.sec(static_cast<int32_t>(std::chrono::duration_cast<std::chrono::seconds>(now).count()));
  stamp.nanosec(static_cast<uint32_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(now).count() % 1000000000));
  {
    std::lock_guard<std::mutex> lock(goals_mu_);
    if (goals_.count(id)) {
      response.accepted(false);  // a goal id in use
      response.stamp(stamp);
      responder.Reply(Status::Ok(), response);
      return;
    }
    ActionGoal& g = goals_[id];
    g.uuid = request.goal_id().uuid();
    g.participant = ParticipantOf(responder.client_id());
    g.stamp = stamp;
  }
  response.accepted(true);
  response.stamp(stamp);
  responder.Reply(Status::Ok(), response);
  PublishGoalStatus();
  Submit(PlanRequestFromGoal(request.goal(), id), responder.client_id(),
         [this, id](const Status&, PlanService::Response r) { FinishGoal(id, r); }, id);
}

void PlanServer::Impl::FinishGoal(const std::string& id, const PlanService::Response& r) {
  std::vector<Responder<PlanGetResultService>> waiting;
  PlanGetResultService::Response reply;
  {
    std::lock_guard<std::mutex> lock(goals_mu_);
    auto it = goals_.find(id);
    if (it == goals_.end()) return;
    ActionGoal& g = it->second;
    vertebra_msgs::action::Plan_Result& out = g.result;
    out.server_name(config_.name);
    out.code(r.code());
    out.error_field(r.error_field());
    out.message(r.message());
    out.has_plan(r.has_plan());
    out.plan_json(r.plan_json());
    out.report_json(r.report_json());
    out.trajectory_csv(r.trajectory_csv());
    out.dense_csv(r.dense_csv());
    out.outer_iterations(r.outer_iterations());
    out.worst_violation(r.worst_violation());
    out.queue_time_s(r.queue_time_s());
    out.solve_time_s(r.solve_time_s());
    out.warm_start(r.warm_start());
    g.status = r.code() == kPlanOk ? kGoalSucceeded : r.code() == kPlanCancelled ? kGoalCanceled : kGoalAborted;
    g.done = true;
    waiting.swap(g.waiting);
    reply.status(g.status);
    reply.result(g.result);
    finished_goals_.push_back(id);
    while (finished_goals_.size() > kKeptGoals) {
      goals_.erase(finished_goals_.front());
      finished_goals_.pop_front();
    }
  }
  PublishGoalStatus();
  for (auto& w : waiting) w.Reply(Status::Ok(), reply);
}

void PlanServer::Impl::OnGetResult(const PlanGetResultService::Request& request,
                                   Responder<PlanGetResultService> responder) {
  PlanGetResultService::Response reply;
  {
    std::lock_guard<std::mutex> lock(goals_mu_);
    auto it = goals_.find(GoalIdHex(request.goal_id().uuid()));
    if (it != goals_.end() && !it->second.done) {
      it->second.waiting.push_back(std::move(responder));
      return;
    }
    if (it != goals_.end()) {
      reply.status(it->second.status);
      reply.result(it->second.result);
    } else {
      reply.status(kGoalUnknown);
    }
  }
  responder.Reply(Status::Ok(), reply);
}

// rcl_action's semantics, plus authorization: only the participant that sent
// a goal may cancel it (a goal id of zeros: all of the caller's goals).
// Another participant's goal is refused with ERROR_REJECTED (1).
void PlanServer::Impl::OnCancelGoal(const PlanCancelGoalService::Request& request,
                                    Responder<PlanCancelGoalService> responder) {
  PlanCancelGoalService::Response response;
  const std::string participant = ParticipantOf(responder.client_id());
  const auto& uuid = request.goal_info().goal_id().uuid();
  const bool all = uuid == std::array<uint8_t, 16>{};
  std::vector<std::string> ids;
  bool terminated = false, refused = false;
  {
    std::lock_guard<std::mutex> lock(goals_mu_);
    for (auto& [id, g] : goals_) {
      if (!all && g.uuid != uuid) continue;
      if (g.participant != participant) {
        refused = refused || !all;  // "all" means all of the caller's goals
        continue;
      }
      if (g.done) {
        terminated = true;
        continue;
      }
      ids.push_back(id);
      action_msgs::msg::GoalInfo info;
      info.goal_id().uuid(g.uuid);
      info.stamp(g.stamp);
      response.goals_canceling().push_back(info);
    }
  }
  // ERROR_NONE / ERROR_REJECTED / ERROR_GOAL_TERMINATED / ERROR_UNKNOWN_GOAL_ID
  response.return_code(!ids.empty() ? 0 : refused ? 1 : terminated ? 3 : 2);
  for (const auto& id : ids) {
    SetGoalStatus(id, kGoalCanceling);
    CancelRequest(id, participant);
  }
  responder.Reply(Status::Ok(), response);
  LogLine("request " + responder.client_id() + " cancel_goal:" + (all ? std::string("all") : GoalIdHex(uuid)) +
          " kind=cancel status=0 (" +
          (refused && ids.empty() ? std::string("refused: sent by another participant")
                                  : std::to_string(ids.size()) + " goal(s) cancelling") +
          ")");
}

void PlanServer::Impl::SetGoalStatus(const std::string& id, int8_t status) {
  {
    std::lock_guard<std::mutex> lock(goals_mu_);
    auto it = goals_.find(id);
    if (it == goals_.end() || it->second.done) return;
    it->second.status = status;
  }
  PublishGoalStatus();
}

void PlanServer::Impl::PublishGoalStatus() noexcept {
  try {
    action_msgs::msg::GoalStatusArray array;
    {
      std::lock_guard<std::mutex> lock(goals_mu_);
      for (const auto& [id, g] : goals_) {
        action_msgs::msg::GoalStatus st;
        st.goal_info().goal_id().uuid(g.uuid);
        st.goal_info().stamp(g.stamp);
        st.status(g.status);
        array.status_list().push_back(st);
      }
    }
    std::lock_guard<std::mutex> lock(progress_mu_);
    if (status_writer_ != nullptr) status_writer_->write(&array);
  } catch (...) {
  }
}

bool PlanServer::Impl::OwnsGoal(const std::array<uint8_t, 16>& uuid) const {
  std::lock_guard<std::mutex> lock(goals_mu_);
  return goals_.count(GoalIdHex(uuid)) > 0;
}

void PlanServer::Impl::Shutdown() {
  std::vector<std::shared_ptr<Job>> dequeued;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (shut_down_) return;
    shut_down_ = true;
    accepting_ = false;
    dequeued.assign(queue_.begin(), queue_.end());
    queue_.clear();
    for (const auto& job : dequeued) active_.erase(job->key);
    for (auto& [key, job] : active_) {
      int expected = 0;
      job->reason.compare_exchange_strong(expected, static_cast<int>(CancelReason::kShutdown));
      job->cancel = true;
    }
    stop_workers_ = true;
  }
  cv_.notify_all();
  for (const auto& job : dequeued) {
    ReplyNow(job->reply, job->client_id, job->request_id, kPlanCancelled, "",
             "cancelled while queued: server '" + config_.name + "' is shutting down", job->received);
  }
  for (auto& w : workers_)
    if (w.joinable()) w.join();
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_watchdog_ = true;
  }
  watch_cv_.notify_all();
  if (watchdog_.joinable()) watchdog_.join();
  plan_server_.reset();
  send_goal_server_.reset();
  get_result_server_.reset();
  cancel_goal_server_.reset();
  cancel_server_.reset();
  ik_server_.reset();
  joint_trajectory_server_.reset();
  {
    std::lock_guard<std::mutex> lock(progress_mu_);
    if (progress_writer_ != nullptr) node_->publisher()->delete_datawriter(progress_writer_);
    if (feedback_writer_ != nullptr) node_->publisher()->delete_datawriter(feedback_writer_);
    if (status_writer_ != nullptr) node_->publisher()->delete_datawriter(status_writer_);
    progress_writer_ = feedback_writer_ = status_writer_ = nullptr;
  }
}

Result<std::unique_ptr<PlanServer>> PlanServer::Create(std::shared_ptr<Node> node, const PlanServerConfig& config,
                                                       Log log) {
  if (node == nullptr) return InvalidArgument("PlanServer: node is null");
  VERTEBRA_RETURN_IF_ERROR(config.Validate());
  auto impl = std::make_unique<Impl>(std::move(node), config, std::move(log));
  Status started = impl->Start();
  if (!started.ok()) return started;
  return std::unique_ptr<PlanServer>(new PlanServer(std::move(impl)));
}

PlanServer::PlanServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PlanServer::~PlanServer() { impl_->Shutdown(); }
void PlanServer::Shutdown() { impl_->Shutdown(); }
const std::string& PlanServer::instance() const { return impl_->instance(); }
PlanServerStats PlanServer::stats() const { return impl_->stats(); }

}  // namespace vertebra::service
