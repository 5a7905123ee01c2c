// Replans on a vertebra-server over DDS (vertebra-mpc --server, vertebra-bench
// --replan): each replan is one Plan request to the named server, warm-started from
// the server's cached plan in force by id (warm_start_id = its request_id,
// warm_start_elapsed = the shift), so a request carries the problem and the state only.
// The plan comes back as plan.json and is rebuilt here (PlanFromJson) to be executed.
#pragma once

#include <memory>
#include <string>

#include "mpc/mpc_loop.h"
#include "vertebra/io/plan_io.h"
#include "vertebra/service/vertebra_client.h"

namespace vertebra::mpc {

class RemoteReplanner : public Replanner {
 public:
  // `client` is shared (e.g. with other replanners); `target` a server name.
  RemoteReplanner(std::shared_ptr<service::VertebraClient> client, std::string target, RobotModelPtr model,
                  double deadline_s)
      : client_(std::move(client)), target_(std::move(target)), model_(std::move(model)), deadline_s_(deadline_s) {}
  ReplanOutcome Replan(const ProblemConfig& config, bool warm, double elapsed) override;
  void Accept() override {
    good_ = std::move(last_);
    good_id_ = last_id_;
    good_phase_ = last_phase_;
  }
  bool has_plan_in_force() const override { return good_.trajectory != nullptr; }
  const Trajectory& plan_in_force() const override { return *good_.trajectory; }
  std::array<double, kNumFeet> plan_in_force_phase_time() const override { return good_phase_; }
  // The request_id of the plan in force (the next warm start's warm_start_id).
  const std::string& plan_in_force_id() const { return good_id_; }

 private:
  std::shared_ptr<service::VertebraClient> client_;
  std::string target_;
  RobotModelPtr model_;
  double deadline_s_;
  LoadedPlan last_, good_;
  std::string last_id_, good_id_;
  std::array<double, kNumFeet> last_phase_{}, good_phase_{};
};

}  // namespace vertebra::mpc
