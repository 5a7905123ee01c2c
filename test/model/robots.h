// The robots shipped in config/robots, for tests that run on every one.
#pragma once

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "vertebra/model/robot_model.h"

namespace vertebra::testing {

inline const std::vector<std::string>& AllRobots() {
  static const std::vector<std::string> ids = {
      "spot_articulated", "spot_rigid", "a1", "anymal_b", "anymal_c", "go1",
      "hyq", "mini_cheetah", "solo12", "sparc_spined_dog", "tsid_quadruped"};
  return ids;
}

// Robots whose legs are HAA-HFE-KFE (three joints).
inline std::vector<std::string> ThreeJointLegRobots() {
  return {"spot_articulated", "spot_rigid", "a1", "anymal_b", "anymal_c",
          "go1", "hyq", "mini_cheetah", "solo12"};
}

inline RobotModelPtr Load(const std::string& id) {
  auto r = LoadRobot(std::string(VERTEBRA_CONFIG_DIR_FOR_TESTS) + "/robots/" + id + ".yaml");
  EXPECT_TRUE(r.ok()) << r.status().message();
  return r.ok() ? *r : nullptr;
}

}  // namespace vertebra::testing
