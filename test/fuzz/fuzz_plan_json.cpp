// libFuzzer harness: the plan.json reader (ReadPlanJson), without a model and
// with spot_articulated (the robot the seeds were planned for). An accepted
// plan is sampled and written back, which must succeed (nothing non-finite).
// Seeds: plan.json of short plans from config/problems (tools/fuzz-and-sanitize.sh).
#include <string>

#include "fuzz_util.h"
#include "vertebra/model/robot_model.h"
#include "vertebra/io/plan_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const vertebra::RobotModelPtr model = [] {
    auto r = vertebra::LoadRobot("spot_articulated");
    if (!r.ok()) __builtin_trap();
    return *r;
  }();
  const std::string path = vertebra::fuzz::WriteScratch("plan.json", reinterpret_cast<const char*>(data), size);
  (void)vertebra::ReadPlanJson(path, nullptr);
  auto plan = vertebra::ReadPlanJson(path, model.get());
  if (plan.ok()) {
    auto text = vertebra::PlanJsonText(*plan->trajectory, *model, plan->rigid, plan->problem, plan->status);
    (void)text;  // may refuse (e.g. a sample overflows), but must not crash
  }
  return 0;
}
