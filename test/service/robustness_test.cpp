// Issue 15 items 4-6 over real Fast DDS with real processes: failover of an
// untargeted plan whose server is killed, discovery after kill -9 on the
// shipped shared-memory + UDP profile, and cancel authorization between two
// client processes. Also issue 13's QoS: many concurrent requests, none lost.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <future>
#include <sstream>
#include <thread>

#include "service/child_process.h"
#include "service/service_test_support.h"
#include "vertebra/service/vertebra_client.h"

namespace vertebra::service {
namespace {

using std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;
using vertebra::test::ChildProcess;
using vertebra::test::ClientArgs;
using vertebra::test::ReadFile;
using vertebra::test::ServerArgs;

using vertebra::test::Since;

class RobustnessTest : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = vertebra::test::TestDomain(11);
    dir_ = (std::filesystem::temp_directory_path() / ("vertebra-robustness-" + std::to_string(::getpid()) + "-" +
                                                      ::testing::UnitTest::GetInstance()->current_test_info()->name()))
               .string();
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // A vertebra-server process logging to dir_/<name>.log.
  std::unique_ptr<ChildProcess> StartServer(const std::string& name, const std::string& profile, int workers = 1,
                                            int queue = 16) {
    std::string cmd = "exec";
    for (const auto& a : ServerArgs(domain_, name, profile)) cmd += " '" + a + "'";
    cmd += " --workers " + std::to_string(workers) + " --queue " + std::to_string(queue) + " --lifetime-s 300 > '" +
           dir_ + "/" + name + ".log' 2>&1";
    auto child = std::make_unique<ChildProcess>(std::vector<std::string>{"/bin/sh", "-c", cmd});
    EXPECT_TRUE(child->started());
    return child;
  }

  // `vertebra-client <args>` in the background, stdout and stderr into dir_/<tag>.err.
  std::unique_ptr<ChildProcess> StartCli(const std::string& tag, const std::vector<std::string>& args,
                                         const std::string& profile) {
    std::string cmd = "exec";
    for (const auto& a : ClientArgs(domain_, profile)) cmd += " '" + a + "'";
    for (const auto& a : args) cmd += " '" + a + "'";
    cmd += " > '" + dir_ + "/" + tag + ".err' 2>&1";
    auto child = std::make_unique<ChildProcess>(std::vector<std::string>{"/bin/sh", "-c", cmd});
    EXPECT_TRUE(child->started());
    return child;
  }
  std::string CliOutput(const std::string& tag) { return ReadFile(dir_ + "/" + tag + ".err"); }

  // Waits until `text` appears in `file`; returns false after `seconds`.
  bool WaitForText(const std::string& file, const std::string& text, double seconds) {
    const auto t0 = Clock::now();
    while (Since(t0) < seconds) {
      if (ReadFile(file).find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(milliseconds(20));
    }
    return false;
  }
  // The id a `vertebra-client plan` printed ("request <id>"), or "".
  // Waits for the whole line: the file can be read between "request " and the id.
  std::string RequestId(const std::string& tag, double seconds = 20) {
    const auto t0 = Clock::now();
    while (Since(t0) < seconds) {
      const std::string out = CliOutput(tag);
      std::size_t a = out.rfind("request ", 0) == 0 ? 0 : out.find("\nrequest ");
      if (a != std::string::npos) {
        if (a > 0) ++a;  // past the newline: the line starts with "request "
        const std::size_t b = out.find('\n', a);
        if (b != std::string::npos && b > a + 8) return out.substr(a + 8, b - a - 8);
      }
      std::this_thread::sleep_for(milliseconds(20));
    }
    return "";
  }
  // Waits until the named server announces `busy` busy workers.
  bool WaitBusy(VertebraClient& client, const std::string& name, uint32_t busy, double seconds) {
    const auto t0 = Clock::now();
    while (Since(t0) < seconds) {
      for (const auto& s : client.PlanServerInfos())
        if (s.name == name && s.workers_busy == busy) return true;
      std::this_thread::sleep_for(milliseconds(20));
    }
    return false;
  }

  // The Fast DDS message segments (/dev/shm/fastrtps_<16 hex digits>) that
  // process `pid` owns: it holds their lock files <segment>_el open.
  static std::set<std::string> OwnedMessageSegments(pid_t pid) {
    std::set<std::string> out;
    std::error_code ec;
    const std::filesystem::path fds = "/proc/" + std::to_string(pid) + "/fd";
    for (std::filesystem::directory_iterator it(fds, ec), end; !ec && it != end; it.increment(ec)) {
      std::error_code link_ec;
      const std::string target = std::filesystem::read_symlink(it->path(), link_ec).string();
      const std::string head = "/dev/shm/fastrtps_";
      if (link_ec || target.size() != head.size() + 16 + 3 || target.rfind(head, 0) != 0 ||
          target.substr(target.size() - 3) != "_el" ||
          target.substr(head.size(), 16).find_first_not_of("0123456789abcdef") != std::string::npos) {
        continue;
      }
      out.insert(target.substr(9, target.size() - 9 - 3));  // "fastrtps_<hex>"
    }
    return out;
  }

  int domain_ = 0;
  std::string dir_;
};

// A long plan: seconds of solving on one thread (budget `max_time` s).
std::vector<std::string> LongPlan(const std::string& out, const std::string& max_time) {
  return {"plan", "--gait", "gallop", "--distance", "8", "--duration", "8", "--max-time", max_time, "--threads", "1",
          "--out", out};
}

// Item 6: the requester's own cancel works (Ctrl-C in `vertebra-client
// plan`, its own participant); another process's cancel is refused (exit 10,
// typed refusal) and the plan keeps running.
TEST_F(RobustnessTest, CancelFromAnotherProcessIsRefusedTheSendersOwnCancelWorks) {
  auto server = StartServer("auth", vertebra::test::kUdpProfile);
  auto watcher = vertebra::test::MakeTestClient(domain_);
  ASSERT_TRUE(watcher->WaitForServers(1, milliseconds(20000)));
  auto plan = StartCli("plan", LongPlan(dir_ + "/out", "60"), vertebra::test::kUdpProfile);
  const std::string id = RequestId("plan");
  ASSERT_FALSE(id.empty()) << CliOutput("plan");
  ASSERT_TRUE(WaitBusy(*watcher, "auth", 1, 30)) << CliOutput("plan");

  // Another process (its own participant): refused.
  std::string out;
  std::vector<std::string> argv = ClientArgs(domain_);
  argv.insert(argv.end(), {"cancel", "--id", id});
  EXPECT_EQ(vertebra::test::RunCommand(argv, &out), 10) << out;
  EXPECT_NE(out.find("refused"), std::string::npos) << out;
  EXPECT_NE(out.find("another participant"), std::string::npos) << out;
  // The same refusal through the library, from a third participant.
  auto other = watcher->Cancel(id).get();
  ASSERT_TRUE(other.ok()) << other.status().message();
  EXPECT_FALSE(other->found);
  EXPECT_TRUE(other->refused);
  // Still running after both refusals.
  std::this_thread::sleep_for(milliseconds(500));
  EXPECT_TRUE(plan->running());
  EXPECT_TRUE(WaitBusy(*watcher, "auth", 1, 5));
  EXPECT_NE(ReadFile(dir_ + "/auth.log").find("refused: sent by another participant"), std::string::npos);

  // The sender cancels its own request (SIGINT -> cancel -> reply code 6).
  const auto interrupted = Clock::now();
  const int status = plan->Stop(SIGINT, milliseconds(15000));
  ASSERT_TRUE(WIFEXITED(status)) << CliOutput("plan");
  EXPECT_EQ(WEXITSTATUS(status), kPlanCancelled) << CliOutput("plan");
  EXPECT_LT(Since(interrupted), 10.0);
  EXPECT_NE(CliOutput("plan").find("interrupted: cancelling request " + id), std::string::npos) << CliOutput("plan");
  EXPECT_NE(ReadFile(dir_ + "/auth.log").find("cancel:" + id + " kind=cancel status=0 (running, cancelling)"),
            std::string::npos)
      << ReadFile(dir_ + "/auth.log");
}

// Item 4: two servers, an untargeted plan, its server killed mid-solve: the
// client resends it to the survivor (saying so on stderr), which answers.
TEST_F(RobustnessTest, UntargetedPlanIsResentToTheSurvivorWhenItsServerIsKilled) {
  std::map<std::string, std::unique_ptr<ChildProcess>> servers;
  servers["fo-a"] = StartServer("fo-a", vertebra::test::kUdpProfile);
  servers["fo-b"] = StartServer("fo-b", vertebra::test::kUdpProfile);
  auto watcher = vertebra::test::MakeTestClient(domain_);
  ASSERT_TRUE(watcher->WaitForServers(2, milliseconds(20000)));
  std::this_thread::sleep_for(milliseconds(500));
  auto plan = StartCli("plan", LongPlan(dir_ + "/out", "6"), vertebra::test::kUdpProfile);
  ASSERT_FALSE(RequestId("plan").empty()) << CliOutput("plan");
  std::string busy;
  const auto t0 = Clock::now();
  while (busy.empty() && Since(t0) < 30) {
    for (const auto& s : watcher->PlanServerInfos())
      if (s.workers_busy == 1) busy = s.name;
    std::this_thread::sleep_for(milliseconds(20));
  }
  ASSERT_FALSE(busy.empty()) << CliOutput("plan");
  const std::string survivor = busy == "fo-a" ? "fo-b" : "fo-a";
  servers[busy]->Stop(SIGKILL, milliseconds(2000));
  const auto killed = Clock::now();
  ASSERT_TRUE(WaitForText(dir_ + "/plan.err", "resent to server '" + survivor + "'", 15)) << CliOutput("plan");
  const double resent_after = Since(killed);
  std::cout << "server killed -> request resent after " << resent_after << " s\n";
  EXPECT_LT(resent_after, 5.0);
  const int status = plan->Stop(0, milliseconds(60000));  // wait for the survivor's answer
  ASSERT_TRUE(WIFEXITED(status)) << CliOutput("plan");
  // Solved by the survivor within its 6 s budget: success, infeasible or budget reached, with files.
  const int code = WEXITSTATUS(status);
  EXPECT_TRUE(code == 0 || code == 3 || code == 4) << code << ": " << CliOutput("plan");
  EXPECT_NE(CliOutput("plan").find("server '" + survivor + "': "), std::string::npos) << CliOutput("plan");
  EXPECT_TRUE(std::filesystem::exists(dir_ + "/out/plan.json")) << CliOutput("plan");
  EXPECT_NE(ReadFile(dir_ + "/" + survivor + ".log").find("kind=plan status="), std::string::npos);
}

// Item 4: a client killed mid-plan: the server cancels the request within
// about 2 s (the 1.5 s DDS lease of the shipped profiles) and the worker is free.
TEST_F(RobustnessTest, ClientKilledMidPlanIsCancelledWithinTwoSeconds) {
  auto server = StartServer("lease", vertebra::test::kUdpProfile);
  auto watcher = vertebra::test::MakeTestClient(domain_);
  ASSERT_TRUE(watcher->WaitForServers(1, milliseconds(20000)));
  auto plan = StartCli("plan", LongPlan(dir_ + "/out", "60"), vertebra::test::kUdpProfile);
  ASSERT_FALSE(RequestId("plan").empty()) << CliOutput("plan");
  ASSERT_TRUE(WaitBusy(*watcher, "lease", 1, 30)) << CliOutput("plan");
  plan->Stop(SIGKILL, milliseconds(2000));
  const auto killed = Clock::now();
  ASSERT_TRUE(WaitForText(dir_ + "/lease.log", "left: cancelling 1 running", 15)) << ReadFile(dir_ + "/lease.log");
  const double cancelled_after = Since(killed);
  ASSERT_TRUE(WaitBusy(*watcher, "lease", 0, 10));
  const double free_after = Since(killed);
  std::cout << "client killed -> request cancelled after " << cancelled_after << " s, worker free after "
            << free_after << " s\n";
  EXPECT_LT(cancelled_after, 3.0);  // 1.5 s lease; margin for a loaded machine
}

// Item 5: on the shipped shared-memory + UDP profile, a client killed with
// SIGKILL mid-request (its shared-memory ports left behind) 20 times in a
// row: each time a new client process discovers the server and gets an
// answer. A new client that took over a crashed one's ports was not reached
// over shared memory by the server, which still wrote into the crashed
// one's segment (Node::Create now skips such ids: ScanShmParticipantIds).
// Every round must be answered within 10 s and the median within 2 s
// (process start to answer: discovery, on a shared, loaded machine, takes
// 0.8-1.4 s). Ports left by earlier crashed test processes on this domain are
// not avoided: the id choice must cope with them.
TEST_F(RobustnessTest, KillNineClientsTwentyTimesNewClientsStillDiscoverOverSharedMemory) {
  const std::string profile = vertebra::test::kShmUdpProfile;
  auto server = StartServer("shm", profile, 1, 64);
  auto watcher = vertebra::test::MakeTestClient(domain_, profile);
  ASSERT_TRUE(watcher->WaitForServers(1, milliseconds(20000)));
  std::vector<double> times;
  for (int round = 0; round < 20; ++round) {
    const std::string tag = "doomed" + std::to_string(round);
    auto doomed = StartCli(tag, LongPlan(dir_ + "/out" + std::to_string(round), "60"), profile);
    ASSERT_FALSE(RequestId(tag).empty()) << CliOutput(tag);
    std::this_thread::sleep_for(milliseconds(1000));  // request sent (discovery + write), usually
    doomed->Stop(SIGKILL, milliseconds(2000));
    // A new client process: discovery, then an IK query answered.
    const std::string probe = "probe" + std::to_string(round);
    const auto t0 = Clock::now();
    auto ik = StartCli(probe, {"--discovery-timeout", "10", "ik", "--robot", "spot_articulated"}, profile);
    const int status = ik->Stop(0, milliseconds(30000));
    const double took = Since(t0);
    times.push_back(took);
    int unsafe = 0;
    for (const auto& id : ScanShmParticipantIds(domain_)) unsafe += id.unsafe;
    std::cout << "round " << round << ": new client answered after " << took << " s (" << unsafe
              << " participant ids unsafe after a crash)\n";
    ASSERT_TRUE(WIFEXITED(status)) << CliOutput(probe);
    ASSERT_EQ(WEXITSTATUS(status), 0) << "round " << round << " (" << took << " s): " << CliOutput(probe);
  }
  std::sort(times.begin(), times.end());
  std::cout << "20 kill -9 rounds on " << profile << ": new client, process start to answer: median "
            << times[times.size() / 2] << " s, 3rd slowest " << times[17] << " s, slowest " << times.back()
            << " s\n";
  EXPECT_LT(times[times.size() / 2], 2.0);
  // At least 18 of 20 within 2 s (two slow rounds allowed for a loaded
  // machine). Taking a crashed client's id over costs 2-4 s (until the
  // server's SHM watchdog gives up the old segment) or forever; the earlier
  // id choice (only ids without leftover files) ran out of ids after 15
  // rounds of this test and then failed this bound in 5 of 5 runs.
  EXPECT_LT(times[17], 2.0);
  EXPECT_LT(times.back(), 10.0);
  // The killed clients' requests were cancelled once their lease ran out (a
  // client killed before its request left has nothing to cancel: most, not all).
  auto count = [&] {
    const std::string log = ReadFile(dir_ + "/shm.log");
    int n = 0;
    for (size_t at = log.find("left: cancelling"); at != std::string::npos; at = log.find("left: cancelling", at + 1)) ++n;
    return n;
  };
  const auto t0 = Clock::now();
  while (count() < 20 && Since(t0) < 10) std::this_thread::sleep_for(milliseconds(100));
  std::cout << count() << " of 20 killed clients' requests cancelled by the server\n";
  EXPECT_GE(count(), 15) << ReadFile(dir_ + "/shm.log");
}

// Item 5, the rule behind the id choice: a client killed with SIGKILL
// leaves its participant id's shared-memory ports behind; while the server
// that wrote to it lives, the id is unsafe (the server would keep writing
// into the replaced segment); once the server has exited it is free again.
// Its message segment stays while a live peer maps it, then is removed.
TEST_F(RobustnessTest, KilledClientsParticipantIdIsUnsafeWhileItsServerLives) {
  const std::string profile = vertebra::test::kShmUdpProfile;
  auto ids = [&](bool ShmParticipantId::*flag) {
    std::set<int> out;
    for (const auto& e : ScanShmParticipantIds(domain_))
      if (e.*flag) out.insert(e.id);
    return out;
  };
  auto server = StartServer("scan", profile);
  // Over UDP: a process that has read a peer's message segment keeps it
  // mapped while it lives (Fast DDS caches it), so a shared-memory watcher
  // here would keep the killed client's segment alive to the end.
  auto watcher = vertebra::test::MakeTestClient(domain_, vertebra::test::kUdpProfile);
  ASSERT_TRUE(watcher->WaitForServers(1, milliseconds(20000)));
  const std::set<int> before = ids(&ShmParticipantId::in_use);
  auto doomed = StartCli("doomed", LongPlan(dir_ + "/out", "60"), profile);
  ASSERT_FALSE(RequestId("doomed").empty()) << CliOutput("doomed");
  ASSERT_TRUE(WaitBusy(*watcher, "scan", 1, 30)) << CliOutput("doomed");
  std::set<int> added;
  for (int id : ids(&ShmParticipantId::in_use))
    if (!before.count(id)) added.insert(id);
  ASSERT_EQ(added.size(), 1u) << "the client process is one participant";
  const int id = *added.begin();
  EXPECT_FALSE(ids(&ShmParticipantId::unsafe).count(id));

  const std::set<std::string> left = OwnedMessageSegments(doomed->pid());  // the client's message segment
  ASSERT_EQ(left.size(), 1u);

  doomed->Stop(SIGKILL, milliseconds(2000));
  EXPECT_FALSE(ids(&ShmParticipantId::in_use).count(id));
  EXPECT_TRUE(ids(&ShmParticipantId::unsafe).count(id)) << "participant id " << id;
  for (const auto& name : left) ASSERT_TRUE(std::filesystem::exists("/dev/shm/" + name)) << name;
  // A new participant here does not take the id, and leaves the segment
  // (the server still maps it).
  auto next = vertebra::test::MakeTestClient(domain_, profile);
  ASSERT_TRUE(next->WaitForServers(1, milliseconds(20000)));
  EXPECT_TRUE(ids(&ShmParticipantId::unsafe).count(id));
  EXPECT_FALSE(ids(&ShmParticipantId::in_use).count(id));
  for (const auto& name : left) EXPECT_TRUE(std::filesystem::exists("/dev/shm/" + name)) << name;

  // The server and this process's participants (which wrote to it too) gone: free.
  server->Stop(SIGTERM, milliseconds(10000));
  next.reset();
  watcher.reset();
  EXPECT_FALSE(ids(&ShmParticipantId::unsafe).count(id));
  EXPECT_FALSE(ids(&ShmParticipantId::in_use).count(id));
  // Nobody maps the crashed client's segment now: removed (4 MiB of RAM each).
  // Every shared-memory participant created on this machine sweeps crashed
  // segments too (Node::Create), so a test running alongside may have removed
  // it first: the check is that it is gone, not who removed it.
  RemoveCrashedShmSegments();
  for (const auto& name : left) {
    EXPECT_FALSE(std::filesystem::exists("/dev/shm/" + name)) << name;
    EXPECT_FALSE(std::filesystem::exists("/dev/shm/" + name + "_el")) << name;
  }
}

// Issue 13 QoS: many requests in flight at once from one client and from
// several, none lost: 400 IK queries from one client at once, then 4 clients
// x 100 at once; every call answered exactly once.
TEST_F(RobustnessTest, ManyConcurrentRequestsAreAllAnswered) {
  auto server = StartServer("burst", vertebra::test::kShmUdpProfile, 1, 16);
  std::vector<std::unique_ptr<VertebraClient>> clients;
  for (int i = 0; i < 4; ++i) clients.push_back(vertebra::test::MakeTestClient(domain_, vertebra::test::kShmUdpProfile));
  for (auto& c : clients) ASSERT_TRUE(c->WaitForServers(1, milliseconds(20000)));
  IkService::Request request;
  request.robot("spot_articulated");
  request.base_position().z(0.5);
  for (int f = 0; f < 4; ++f) {  // roughly under the hips; reachable or not, always answered
    vertebra_msgs::msg::Vec3 v;
    v.x(f < 2 ? 0.4 : -0.4), v.y(f % 2 == 0 ? 0.15 : -0.15), v.z(0.0);
    request.feet().push_back(v);
  }
  auto burst = [&](const std::vector<VertebraClient*>& from, int per_client) {
    std::vector<std::future<Result<IkService::Response>>> calls;
    for (VertebraClient* c : from)
      for (int i = 0; i < per_client; ++i) calls.push_back(c->Ik(request, kAnyServer, milliseconds(60000)));
    int answered = 0;
    for (auto& f : calls) {
      auto r = f.get();
      if (r.ok() && (r->code() == 0 || r->code() == 3)) ++answered;
    }
    return answered;
  };
  EXPECT_EQ(burst({clients[0].get()}, 400), 400);
  std::vector<VertebraClient*> all;
  for (auto& c : clients) all.push_back(c.get());
  EXPECT_EQ(burst(all, 100), 400);
  for (auto& c : clients) {
    EXPECT_EQ(c->ik_stats().replies_duplicate, 0u);
    EXPECT_EQ(c->ik_stats().calls_timed_out, 0u);
  }
  // 300 plan requests at once (refused at validation, so no solve: the
  // burst reaches the server's dispatch thread as fast as DDS delivers it).
  auto base = MakePlanRequest(vertebra::test::SmallTrot());
  ASSERT_TRUE(base.ok()) << base.status().message();
  base->problem_yaml("{gait: moonwalk}");
  std::vector<std::future<Result<PlanReply>>> plans;
  for (int i = 0; i < 300; ++i) {
    PlanCallOptions call;
    call.timeout = milliseconds(60000);
    plans.push_back(clients[1]->Plan(*base, call));
  }
  int refused = 0;
  for (auto& f : plans) {
    auto r = f.get();
    if (r.ok() && r->code == kPlanBadRequest && r->error_field == "problem_yaml.gait") ++refused;
  }
  EXPECT_EQ(refused, 300);
  EXPECT_EQ(clients[1]->plan_stats().calls_timed_out, 0u);
}

}  // namespace
}  // namespace vertebra::service
