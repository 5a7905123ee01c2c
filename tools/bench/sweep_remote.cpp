// vertebra-bench --sweep --servers N: the DDS fan-out; see sweep_remote.h.
// Compiled only when the service layer is built (VERTEBRA_BENCH_WITH_SERVICE).
#include "bench/sweep_remote.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <deque>
#include <future>
#include <map>
#include <optional>
#include <thread>

#include "vertebra/service/vertebra_client.h"

namespace vertebra::bench {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;
using service::PlanReply;
using service::VertebraClient;

namespace {

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s.empty() ? "none" : s;
}

// The cell's row from a final (non-busy) reply.
void FillFromReply(const PlanReply& r, SweepRun* run) {
  run->exit_code = r.code;
  run->message = r.message;
  run->server = r.server_name;
  run->server_instance = r.server_instance;
  run->queue_time_s = r.queue_time_s;
  run->wall_s = r.solve_time_s;   // the server's job time (see SweepRun::wall_s)
  run->solve_time_s = r.solve_time_s;  // replaced by report.json's solve-only time when there is one
  run->status = service::PlanCodeName(r.code);
  if (!r.report_json.empty()) {
    json report = json::parse(r.report_json, nullptr, /*allow_exceptions=*/false);
    if (report.is_discarded()) {
      run->message += (run->message.empty() ? "" : "; ") + std::string("report.json of the reply does not parse");
    } else {
      FillFromReport(report, run);
    }
  }
  if (run->outer == 0 && r.outer_iterations > 0) run->outer = static_cast<int>(r.outer_iterations);
}

}  // namespace

class RemoteSweeper::Impl {
 public:
  RemoteSweepOptions options;
  std::unique_ptr<VertebraClient> client;
  std::vector<std::string> servers;
};

RemoteSweeper::RemoteSweeper(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RemoteSweeper::~RemoteSweeper() = default;

const std::vector<std::string>& RemoteSweeper::servers() const { return impl_->servers; }

std::unique_ptr<RemoteSweeper> RemoteSweeper::Connect(const RemoteSweepOptions& options, int* exit_code,
                                                      std::string* error) {
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  if (impl->options.in_flight <= 0) impl->options.in_flight = 2 * options.servers;
  service::VertebraClientOptions co;
  co.node.domain_id = options.domain;
  co.node.profiles_file = service::DefaultProfilesFile();  // empty: the equivalent built-in QoS
  co.node.participant_name = "vertebra-bench";
  const auto wait = std::chrono::milliseconds(static_cast<int64_t>(options.server_timeout_s * 1000.0));
  co.discovery_timeout = wait;
  auto client = VertebraClient::Create(co);
  if (!client.ok()) {
    *exit_code = 2;
    *error = "cannot join DDS domain " + std::to_string(options.domain) + ": " + client.status().message();
    return nullptr;
  }
  impl->client = std::move(client).value();
  const bool enough = impl->client->WaitForServers(static_cast<size_t>(options.servers), wait);
  impl->servers = impl->client->PlanServers();
  if (!enough) {
    *exit_code = kExitRemoteNoServer;
    char waited[32];
    std::snprintf(waited, sizeof waited, "%.1f", options.server_timeout_s);
    *error = "no server: " + std::to_string(impl->servers.size()) + " of " + std::to_string(options.servers) +
             " plan servers discovered on DDS domain " + std::to_string(options.domain) + " within " + waited +
             " s (found: " + Join(impl->servers) + "); start them with `vertebra-server --config config/server.yaml " +
             "--domain " + std::to_string(options.domain) + " --name NAME` (a unique name each)";
    return nullptr;
  }
  *exit_code = 0;
  return std::unique_ptr<RemoteSweeper>(new RemoteSweeper(std::move(impl)));
}

int RemoteSweeper::Run(const std::vector<ProblemConfig>& problems,
                       const std::function<void(size_t, const SweepRun&)>& on_row, std::vector<SweepRun>* runs,
                       json* info) {
  const RemoteSweepOptions& o = impl_->options;
  VertebraClient& client = *impl_->client;
  const size_t n = problems.size();
  const size_t in_flight = static_cast<size_t>(o.in_flight);
  const double deadline_s = std::min(service::kMaxDeadlineS, in_flight * (o.max_time + 10.0) + 30.0);  // [s]
  constexpr double kFirstBackoffS = 0.1, kMaxBackoffS = 2.0;

  runs->assign(n, SweepRun{});
  for (size_t i = 0; i < n; ++i) {
    SweepRun& r = (*runs)[i];
    r.gait = problems[i].gait;
    r.distance = problems[i].distance;
    r.duration = problems[i].duration;
    r.rigid = problems[i].rigid;
  }

  struct Outstanding {
    size_t cell;
    std::string request_id;
    Clock::time_point sent;
    std::future<Result<PlanReply>> reply;
  };
  std::vector<Outstanding> outstanding;
  std::deque<size_t> to_send;  // cells to send now, in order
  for (size_t i = 0; i < n; ++i) to_send.push_back(i);
  std::vector<std::pair<Clock::time_point, size_t>> backing_off;  // (resend at, cell) after a busy reply
  std::vector<Clock::time_point> first_sent(n);
  std::vector<int> busy_of_cell(n, 0);
  std::vector<bool> done(n, false);
  std::map<std::string, int> answered_by, busy_by;  // server name -> final replies / busy replies
  int busy_total = 0, unanswered = 0, sent_total = 0;
  size_t next_row = 0, finished = 0;

  const auto start = Clock::now();
  auto finish = [&](size_t cell) {
    done[cell] = true;
    ++finished;
    while (next_row < n && done[next_row]) {
      on_row(next_row, (*runs)[next_row]);
      ++next_row;
    }
  };

  while (finished < n) {
    const auto now = Clock::now();
    // Busy cells whose back-off is over go first (in cell order), ahead of cells not yet sent.
    std::vector<size_t> due;
    for (auto it = backing_off.begin(); it != backing_off.end();) {
      if (it->first <= now) {
        due.push_back(it->second);
        it = backing_off.erase(it);
      } else {
        ++it;
      }
    }
    std::sort(due.begin(), due.end());
    to_send.insert(to_send.begin(), due.begin(), due.end());
    while (outstanding.size() < in_flight && !to_send.empty()) {
      const size_t cell = to_send.front();
      to_send.pop_front();
      service::PlanCallOptions call;
      call.target = service::kAnyServer;
      call.deadline_s = deadline_s;
      call.request_id = client.NewRequestId();
      SweepRun& r = (*runs)[cell];
      if (r.attempts == 0) first_sent[cell] = Clock::now();
      ++r.attempts;
      ++sent_total;
      Outstanding out{cell, call.request_id, Clock::now(), client.Plan(problems[cell], call)};
      outstanding.push_back(std::move(out));
    }

    bool progressed = false;
    for (auto it = outstanding.begin(); it != outstanding.end();) {
      if (it->reply.wait_for(std::chrono::seconds(0)) != std::future_status::ready) {
        ++it;
        continue;
      }
      progressed = true;
      const size_t cell = it->cell;
      SweepRun& r = (*runs)[cell];
      Result<PlanReply> reply = it->reply.get();
      r.request_id = it->request_id;
      r.round_trip_s = Seconds(Clock::now() - it->sent);
      if (reply.ok() && reply->code == service::kPlanBusy) {
        ++busy_total;
        ++busy_by[reply->server_name];
        ++busy_of_cell[cell];
        if (Seconds(Clock::now() - first_sent[cell]) < deadline_s) {
          const double backoff = std::min(kMaxBackoffS, kFirstBackoffS * (1 << std::min(busy_of_cell[cell] - 1, 10)));
          backing_off.emplace_back(
              Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(backoff)),
              cell);
        } else {
          r.exit_code = service::kPlanBusy;
          r.status = "busy";
          r.server = reply->server_name;
          r.server_instance = reply->server_instance;
          r.message = "every server was busy for " + std::to_string(static_cast<int>(deadline_s)) +
                      " s (last: " + reply->message + ")";
          ++unanswered;
          finish(cell);
        }
      } else if (reply.ok()) {
        FillFromReply(*reply, &r);
        ++answered_by[r.server];
        finish(cell);
      } else {
        // No reply (vertebra-client's exit codes): no live server, or none in time; anything else
        // is this client's own error (e.g. a request it cannot build), exit code 1.
        const StatusCode code = reply.status().code();
        r.exit_code = code == StatusCode::kUnavailable        ? kExitRemoteNoServer
                      : code == StatusCode::kDeadlineExceeded ? kExitRemoteNoReply
                                                              : 1;
        r.status = code == StatusCode::kUnavailable        ? "no_server"
                   : code == StatusCode::kDeadlineExceeded ? "no_reply"
                                                           : "client_error";
        r.message = reply.status().message();
        ++unanswered;
        finish(cell);
      }
      it = outstanding.erase(it);
    }
    if (!progressed && finished < n) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const double wall = Seconds(Clock::now() - start);

  json requests = json::object(), busy = json::object();
  for (const auto& [name, count] : answered_by) requests[name] = count;
  for (const auto& [name, count] : busy_by) busy[name] = count;
  *info = {{"domain", o.domain},
           {"servers_requested", o.servers},
           {"servers_discovered", impl_->servers},
           {"in_flight", o.in_flight},
           {"deadline_s", deadline_s},
           {"cells", n},
           {"requests_sent", sent_total},
           {"answered", n - static_cast<size_t>(unanswered)},
           {"requests_per_server", requests},
           {"busy_replies", busy_total},
           {"busy_replies_per_server", busy},
           {"wall_time_s", wall}};
  return unanswered == 0 ? 0 : kExitRemoteNoReply;
}

}  // namespace vertebra::bench
