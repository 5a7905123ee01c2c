// The IK service (idl/vertebra_msgs/srv/Ik.srv): one whole-robot IK query per request.
//   vertebra/ik  Ik_Request_ -> Ik_Response_  (IkService)
#pragma once

#include <string>

#include "vertebra_msgs/srv/IkPubSubTypes.h"
#include "vertebra/ik/robot_ik.h"
#include "vertebra/service/client.h"
#include "vertebra/service/server.h"

namespace vertebra::service {

struct IkService {
  using Request = vertebra_msgs::srv::Ik_Request;
  using Response = vertebra_msgs::srv::Ik_Response;
  using RequestPubSubType = vertebra_msgs::srv::Ik_RequestPubSubType;
  using ResponsePubSubType = vertebra_msgs::srv::Ik_ResponsePubSubType;
  static constexpr const char* kName = "vertebra/ik";
};

// Solves `request` for `model` (whose robot id the caller has matched): the
// torso joints (or nominal) place the torso segments by forward kinematics,
// then RobotIk gives the leg joints. Fills response.code (0 / 3), q,
// joint_names and feet, or returns InvalidArgument naming the field
// (`*field` gets it) for a malformed request (sizes, NaN/Inf, |values| > 1e3).
Status SolveIkRequest(const RobotModel& model, const RobotIk& ik, const IkService::Request& request,
                      IkService::Response* response, std::string* field = nullptr);

}  // namespace vertebra::service
