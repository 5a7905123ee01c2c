#include "vertebra/service/reply_checks.h"

#include <cmath>
#include <vector>

#include "vertebra_msgs/action/Plan.h"
#include "vertebra_msgs/msg/PlanProgress.h"
#include "vertebra_msgs/srv/Echo.h"
#include "vertebra_msgs/srv/Ik.h"
#include "vertebra_msgs/srv/JointTrajectory.h"
#include "vertebra_msgs/srv/Plan.h"

namespace vertebra::service {
namespace {

// First non-finite entry of a list of named scalars and arrays, or "".
class Finder {
 public:
  Finder& Scalar(const char* name, double v) {
    if (found_.empty() && !std::isfinite(v)) found_ = name;
    return *this;
  }
  Finder& Array(const char* name, const std::vector<double>& v) {
    if (!found_.empty()) return *this;
    for (size_t i = 0; i < v.size(); ++i) {
      if (!std::isfinite(v[i])) {
        found_ = std::string(name) + "[" + std::to_string(i) + "]";
        break;
      }
    }
    return *this;
  }
  Finder& Named(std::string name, double v) {
    if (found_.empty() && !std::isfinite(v)) found_ = std::move(name);
    return *this;
  }
  std::string result() const { return found_; }

 private:
  std::string found_;
};

}  // namespace

std::string NonFiniteField(const vertebra_msgs::srv::Plan_Response& r) {
  return Finder()
      .Scalar("worst_violation", r.worst_violation())
      .Scalar("queue_time_s", r.queue_time_s())
      .Scalar("solve_time_s", r.solve_time_s())
      .result();
}

std::string NonFiniteField(const vertebra_msgs::srv::Ik_Response& r) {
  Finder f;
  f.Array("q", r.q());
  for (size_t i = 0; i < r.feet().size(); ++i) f.Named("feet[" + std::to_string(i) + "].distance", r.feet()[i].distance());
  return f.result();
}

std::string NonFiniteField(const vertebra_msgs::srv::JointTrajectory_Response& r) {
  return Finder()
      .Array("t", r.t())
      .Array("q", r.q())
      .Array("qd", r.qd())
      .Array("qdd", r.qdd())
      .Array("tau", r.tau())
      .Scalar("convert_time_s", r.convert_time_s())
      .result();
}

std::string NonFiniteField(const vertebra_msgs::srv::Echo_Response& r) {
  return Finder().Scalar("number", r.number()).result();
}

std::string NonFiniteField(const vertebra_msgs::action::Plan_GetResult_Response& r) {
  return Finder()
      .Scalar("result.worst_violation", r.result().worst_violation())
      .Scalar("result.queue_time_s", r.result().queue_time_s())
      .Scalar("result.solve_time_s", r.result().solve_time_s())
      .result();
}

std::string NonFiniteField(const vertebra_msgs::action::Plan_FeedbackMessage& m) {
  return Finder()
      .Scalar("feedback.cost", m.feedback().cost())
      .Scalar("feedback.worst_violation", m.feedback().worst_violation())
      .Scalar("feedback.elapsed_s", m.feedback().elapsed_s())
      .result();
}

std::string NonFiniteField(const vertebra_msgs::msg::PlanProgress& m) {
  return Finder()
      .Scalar("cost", m.cost())
      .Scalar("worst_violation", m.worst_violation())
      .Scalar("elapsed_s", m.elapsed_s())
      .result();
}

}  // namespace vertebra::service
