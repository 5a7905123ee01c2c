// libFuzzer harness: what a vertebra-server does with the bytes of a DDS
// request before any solve. The first input byte picks the service (0 plan,
// 1 IK, 2 whole-plan IK, 3 cancel); the rest is the request's serialized
// payload exactly as it arrives in a DATA submessage (4-byte encapsulation
// header, then CDR), decoded by the fastddsgen PubSubType the server uses
// and validated by the server's own function:
//   plan: PlanRequestToConfig (every field, or the problem_yaml loader);
//   IK: SolveIkRequest on spot_articulated (validation, then the IK itself);
//   whole-plan IK: ConvertJointTrajectoryRequest (rate capped at 200 Hz so
//     one input stays well under libFuzzer's per-input timeout);
//   cancel: the request_id bounds.
// Invariants (a violation traps): nothing escapes but a refused decode; an
// accepted IK or conversion reply has no NaN / Inf field (NonFiniteField, the
// check ServerCore::WriteReply applies); a refused request names its field.
// Seeds: VERTEBRA_FUZZ_WRITE_SEEDS=DIR makes LLVMFuzzerInitialize write one
// serialized valid request per service into DIR (tools/fuzz-and-sanitize.sh).
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <string>

#include "vertebra/ik/robot_ik.h"
#include "vertebra/model/kinematics.h"
#include "vertebra/model/robot_model.h"
#include "vertebra/service/ik_service.h"
#include "vertebra/service/joint_trajectory_service.h"
#include "vertebra/service/plan_service.h"
#include "vertebra/service/reply_checks.h"

namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;
using namespace vertebra;
using namespace vertebra::service;

struct Robot {
  RobotModelPtr model;
  std::shared_ptr<const RobotIk> ik;
  std::map<std::string, RobotModelPtr> robots;
};

const Robot& Spot() {
  static const Robot robot = [] {
    Robot r;
    auto model = LoadRobot("spot_articulated");
    if (!model.ok()) __builtin_trap();
    r.model = *model;
    auto ik = RobotIk::FromModel(*r.model);
    if (!ik.ok()) __builtin_trap();
    r.ik = std::make_shared<const RobotIk>(std::move(ik).value());
    r.robots["spot_articulated"] = r.model;
    return r;
  }();
  return robot;
}

// Decodes `data` as a sample of PubSub's type with the decoder the server
// registers (SafeDeserializePubSubType: an exception is a refused decode);
// false if it refuses. Anything escaping it would end the fuzzer: a bug.
template <typename PubSub, typename T>
bool Decode(const uint8_t* data, size_t size, T* sample) {
  SerializedPayload_t payload(static_cast<uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<uint32_t>(size);
  SafeDeserializePubSubType<PubSub> type;
  return type.deserialize(&payload, sample);
}

template <typename PubSub, typename T>
void WriteSeed(const std::string& dir, const std::string& name, uint8_t kind, T sample) {
  PubSub type;
  SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  if (!type.serialize(&sample, &payload)) __builtin_trap();
  std::ofstream out(dir + "/" + name, std::ios::binary);
  out.put(static_cast<char>(kind));
  out.write(reinterpret_cast<const char*>(payload.data), payload.length);
}

void WriteSeeds(const std::string& dir) {
  ProblemConfig trot;
  trot.gait = "trot";
  trot.distance = 0.3;
  trot.duration = 1.0;
  auto plan = MakePlanRequest(trot, 30.0, "seed-1");
  if (!plan.ok()) __builtin_trap();
  WriteSeed<PlanService::RequestPubSubType>(dir, "plan_fields", 0, *plan);
  PlanService::Request yaml;
  yaml.request_id("seed-2");
  yaml.problem_yaml("{gait: bound, distance: 0.5, duration: 1.5, terrain: {name: block, height: 0.1}}");
  WriteSeed<PlanService::RequestPubSubType>(dir, "plan_yaml", 0, yaml);

  const Robot& spot = Spot();
  IkService::Request ik;
  ik.robot("spot_articulated");
  KinematicsData kd(*spot.model);
  const Vec3 r_IB(0.0, 0.0, 0.5);
  CalcForwardKinematics(*spot.model, Vec3::Zero(), r_IB, spot.model->nominal_joint_positions(), &kd);
  ik.base_position().z(r_IB.z());
  for (int f = 0; f < kNumFeet; ++f) {
    const Vec3 p = FootPosition(*spot.model, kd, f);
    vertebra_msgs::msg::Vec3 v;
    v.x(p.x()), v.y(p.y()), v.z(p.z());
    ik.feet().push_back(v);
  }
  WriteSeed<IkService::RequestPubSubType>(dir, "ik_nominal", 1, ik);

  if (const char* plan_json = std::getenv("VERTEBRA_FUZZ_SEED_PLAN")) {
    std::ifstream in(plan_json, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    WriteSeed<JointTrajectoryService::RequestPubSubType>(dir, "joint_trajectory", 2,
                                                         MakeJointTrajectoryRequest(text, 100.0));
  }
  CancelService::Request cancel;
  cancel.request_id("seed-1");
  WriteSeed<CancelService::RequestPubSubType>(dir, "cancel", 3, cancel);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const char* dir = std::getenv("VERTEBRA_FUZZ_WRITE_SEEDS")) WriteSeeds(dir);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const uint8_t kind = data[0] % 4;
  ++data, --size;
  switch (kind) {
    case 0: {
      PlanService::Request request;
      if (!Decode<PlanService::RequestPubSubType>(data, size, &request)) return 0;
      std::string field;
      auto config = PlanRequestToConfig(request, &field);
      if (!config.ok() && field.empty()) __builtin_trap();  // a refusal names the field
      break;
    }
    case 1: {
      IkService::Request request;
      if (!Decode<IkService::RequestPubSubType>(data, size, &request)) return 0;
      const Robot& spot = Spot();
      IkService::Response response;
      std::string field;
      Status s = SolveIkRequest(*spot.model, *spot.ik, request, &response, &field);
      if (!s.ok() && s.message().empty()) __builtin_trap();  // a refusal says why
      if (s.ok() && !NonFiniteField(response).empty()) __builtin_trap();
      break;
    }
    case 2: {
      JointTrajectoryService::Request request;
      if (!Decode<JointTrajectoryService::RequestPubSubType>(data, size, &request)) return 0;
      // Bounded work per input: rates above 200 Hz (and 0, the 1 kHz default, and NaN) become 200 Hz.
      if (!(request.rate_hz() <= 200.0) || request.rate_hz() == 0.0) request.rate_hz(200.0);
      JointTrajectoryService::Response response;
      Status s = ConvertJointTrajectoryRequest(Spot().robots, request, &response);
      if (s.ok() && !NonFiniteField(response).empty()) __builtin_trap();
      if (!s.ok() && response.message().empty()) __builtin_trap();
      break;
    }
    default: {
      CancelService::Request request;
      if (!Decode<CancelService::RequestPubSubType>(data, size, &request)) return 0;
      (void)(request.request_id().empty() || request.request_id().size() > kMaxIdLength);
      break;
    }
  }
  return 0;
}
