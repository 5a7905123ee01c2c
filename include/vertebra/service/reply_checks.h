// Nothing non-finite leaves a server: the floating-point fields of every
// Vertebra reply are checked before it is written (ServerCore::WriteReply).
//
// NonFiniteField(response) returns the name of the first NaN or +-Inf field
// ("q[3]", "feet[1].distance", "result.worst_violation"), or "" when every
// field is finite. The server core then sends, instead of that reply, a
// fresh one whose info.status is kInternal and whose info.error names the
// field (VertebraClient maps it to code 1, internal). Types without floating-
// point fields (Cancel, an action's send_goal / cancel_goal) have no overload
// and are not checked (the generic template returns "").
#pragma once

#include <string>

namespace vertebra_msgs::srv {
class Plan_Response;
class Ik_Response;
class JointTrajectory_Response;
class Echo_Response;
}  // namespace vertebra_msgs::srv
namespace vertebra_msgs::action {
class Plan_GetResult_Response;
class Plan_FeedbackMessage;
}  // namespace vertebra_msgs::action
namespace vertebra_msgs::msg {
class PlanProgress;
}  // namespace vertebra_msgs::msg

namespace vertebra::service {

std::string NonFiniteField(const vertebra_msgs::srv::Plan_Response& r);
std::string NonFiniteField(const vertebra_msgs::srv::Ik_Response& r);
std::string NonFiniteField(const vertebra_msgs::srv::JointTrajectory_Response& r);
std::string NonFiniteField(const vertebra_msgs::srv::Echo_Response& r);
std::string NonFiniteField(const vertebra_msgs::action::Plan_GetResult_Response& r);
// Topics, not replies, checked by the plan server before it publishes.
std::string NonFiniteField(const vertebra_msgs::action::Plan_FeedbackMessage& m);
std::string NonFiniteField(const vertebra_msgs::msg::PlanProgress& m);
// Any other type: nothing to check.
template <typename T>
std::string NonFiniteField(const T&) {
  return "";
}

}  // namespace vertebra::service
