// libFuzzer harness: the trajectory.csv reader (ReadCsv) and its conversion to
// samples for spot_articulated (SamplesFromCsv: columns, times, contact flags),
// then a resampling at 50 Hz. Seeds: trajectory.csv of short plans.
#include <string>

#include "fuzz_util.h"
#include "vertebra/ik/plan_to_joints.h"
#include "vertebra/model/robot_model.h"
#include "vertebra/io/trajectory_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const vertebra::RobotModelPtr model = [] {
    auto r = vertebra::LoadRobot("spot_articulated");
    if (!r.ok()) __builtin_trap();
    return *r;
  }();
  const std::string path =
      vertebra::fuzz::WriteScratch("trajectory.csv", reinterpret_cast<const char*>(data), size);
  auto table = vertebra::ReadCsv(path);
  if (!table.ok()) return 0;
  auto samples = vertebra::SamplesFromCsv(*table, *model);
  if (!samples.ok()) return 0;
  (void)vertebra::ResampleSamples(*samples, 50.0);
  return 0;
}
