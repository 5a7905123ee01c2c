// The loader on bad input (test/data/bad/): every bad URDF or role file must
// be rejected, without crashing, by a message that names the file and the
// element or field at fault. The good variants next to them must load, so the
// failures come from the one thing each file changes.
#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "vertebra/model/robot_model.h"

namespace vertebra {
namespace {

const std::string kBad = std::string(VERTEBRA_TEST_DATA_DIR) + "/bad/";

struct BadCase {
  const char* role_file;               // in test/data/bad
  const char* urdf_file;               // the URDF the message must name, or nullptr
  std::vector<std::string> must_name;  // substrings of the message: element/field, value
};

std::ostream& operator<<(std::ostream& os, const BadCase& c) { return os << c.role_file; }

class BadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInput, IsRejectedWithAMessageNamingFileAndField) {
  const BadCase& c = GetParam();
  const std::string path = kBad + c.role_file;
  const Result<RobotModelPtr> r = LoadRobot(path);
  ASSERT_FALSE(r.ok()) << path << " loaded";
  const std::string& msg = r.status().message();
  EXPECT_NE(r.status().code(), StatusCode::kInternal) << msg;  // a user error, not a bug
  EXPECT_NE(msg.find(path), std::string::npos) << "message does not name the role file:\n" << msg;
  if (c.urdf_file) {
    EXPECT_NE(msg.find(kBad + c.urdf_file), std::string::npos) << "message does not name the URDF:\n" << msg;
  }
  for (const std::string& s : c.must_name) EXPECT_NE(msg.find(s), std::string::npos) << "'" << s << "' missing in:\n" << msg;
  std::printf("[ msg ] %s\n", msg.c_str());
}

INSTANTIATE_TEST_SUITE_P(
    Files, BadInput,
    ::testing::Values(
        // Names that the URDF does not have.
        BadCase{"unknown_base_link.yaml", "good.urdf", {"field 'base_link'", "'no_such_link'", "does not exist"}},
        BadCase{"unknown_joint.yaml", "good.urdf", {"field 'legs.LF.joints[1]'", "'lf_kfe_typo'", "does not exist"}},
        BadCase{"unknown_foot_link.yaml", "good.urdf", {"field 'legs.RH.foot.link'", "'rh_toe'", "does not exist"}},
        // Structure of the legs.
        BadCase{"leg_misses_foot.yaml", nullptr, {"field 'legs.LF.joints'", "do not reach foot link 'rf_foot'", "'rf_kfe'"}},
        BadCase{"joint_twice.yaml", nullptr, {"field 'legs.RH.joints[1]'", "'lh_kfe'", "listed twice", "legs.LH.joints[1]"}},
        BadCase{"torso_joint_in_leg.yaml", nullptr, {"field 'legs.LF.joints[0]'", "'spine'", "listed twice", "torso_joints[0]"}},
        BadCase{"fixed_joint_in_leg.yaml", nullptr, {"field 'legs.LF.joints[1]'", "'lf_foot_fixed'", "fixed joint"}},
        BadCase{"missing_leg.yaml", nullptr, {"field 'legs.RH'", "missing"}},
        // URDF inertias and numbers.
        BadCase{"mass_no_inertia.yaml", "mass_no_inertia.urdf", {"link 'lf_thigh'", "no <inertia>"}},
        BadCase{"negative_inertia.yaml", "negative_inertia.urdf", {"link 'rh_shank'", "not positive semi-definite", "-0.001"}},
        BadCase{"nan_origin.yaml", "nan_origin.urdf", {"joint 'lh_kfe'", "<origin xyz>", "'nan'", "not finite"}},
        // URDFs that are not trees, or not URDFs.
        BadCase{"two_parents.yaml", "two_parents.urdf", {"not a tree", "link 'rf_shank'", "joint 'rf_kfe'", "joint 'extra'"}},
        BadCase{"cycle.yaml", "cycle.urdf", {"not a tree", "found 0", "cycle"}},
        BadCase{"detached_cycle.yaml", "detached_cycle.urdf", {"not a tree", "on a cycle", "not below the root link 'body'"}},
        BadCase{"not_xml.yaml", "not_xml.urdf", {"not well-formed XML"}},
        BadCase{"missing_urdf.yaml", "does_not_exist.urdf", {"cannot be opened"}},
        // Role-file numbers, types and sizes.
        BadCase{"inf_number.yaml", nullptr, {"field 'max_normal_force'", "finite", "'.inf'"}},
        BadCase{"nan_offset.yaml", nullptr, {"field 'legs.LH.foot.offset[1]'", "finite", "'.nan'"}},
        BadCase{"string_for_number.yaml", nullptr, {"field 'friction_coefficient'", "expected a number", "'slippery'"}},
        BadCase{"map_for_list.yaml", nullptr, {"field 'legs.LH.joints'", "expected a list"}},
        BadCase{"nominal_wrong_size.yaml", nullptr, {"field 'legs.RF.nominal'", "expected 2 values", "got 3"}},
        BadCase{"torso_nominal_wrong_size.yaml", nullptr, {"field 'torso_nominal'", "expected 1 values", "got 2"}},
        BadCase{"offset_wrong_size.yaml", nullptr, {"field 'legs.RF.foot.offset'", "expected 3 numbers", "got 2"}},
        BadCase{"unknown_key.yaml", nullptr, {"field 'friction_coeficient'", "unknown key", "friction_coefficient"}},
        BadCase{"nominal_outside_limits.yaml", nullptr, {"field 'legs.LH.nominal[1]'", "outside the limits", "'lh_kfe'"}},
        BadCase{"complex_key.yaml", nullptr, {"<top level>", "keys must be plain names"}},
        // Joint limits.
        BadCase{"limit_no_range.yaml", "limit_no_range.urdf", {"field 'joint_limits.rf_kfe'", "no lower/upper", "joint 'rf_kfe'"}},
        BadCase{"limit_no_range_half_override.yaml", "limit_no_range.urdf", {"field 'joint_limits.rf_kfe'", "set lower and upper"}},
        BadCase{"no_limit.yaml", "no_limit.urdf", {"joint 'rf_kfe'", "needs a <limit> element"}},
        // Not YAML, or not a mapping.
        BadCase{"garbage.yaml", nullptr, {"not valid YAML", "line 1"}},
        BadCase{"scalar.yaml", nullptr, {"expected a YAML mapping"}},
        BadCase{"empty.yaml", nullptr, {"expected a YAML mapping"}}),
    [](const auto& param_info) {
      std::string n = param_info.param.role_file;
      return n.substr(0, n.size() - 5);
    });

// The reference files: bad variants differ from these in one place.
TEST(GoodInput, ReferenceRobotLoads) {
  const auto r = LoadRobot(kBad + "good.yaml");
  ASSERT_TRUE(r.ok()) << r.status().message();
  const RobotModel& m = **r;
  EXPECT_EQ(m.id(), "good");
  EXPECT_EQ(m.num_torso_joints(), 1);
  EXPECT_EQ(m.num_joints(), 9);
  EXPECT_NEAR(m.total_mass(), 5.0 + 2.0 + 4 * (0.5 + 0.3), 1e-12);
  EXPECT_EQ(m.leg(kLF).segment, m.leg(kRF).segment);
  EXPECT_NE(m.leg(kLF).segment, m.leg(kLH).segment);
}

// Links without <inertial> are massless, not an error.
TEST(GoodInput, MasslessLinksWithoutInertialLoad) {
  const auto r = LoadRobot(kBad + "massless_links.yaml");
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_NEAR((*r)->total_mass(), 5.0 + 2.0 + 4 * 0.3, 1e-12);  // thighs weigh nothing
}

// A <limit> without lower/upper is fine when the role file supplies both.
TEST(GoodInput, MissingUrdfRangeWithOverrideLoads) {
  const auto r = LoadRobot(kBad + "limit_no_range_override.yaml");
  ASSERT_TRUE(r.ok()) << r.status().message();
  const RobotModel& m = **r;
  const int j = m.FindJoint("rf_kfe");
  ASSERT_GE(j, 0);
  EXPECT_EQ(m.joint(j).limits.lower, -2.5);
  EXPECT_EQ(m.joint(j).limits.upper, 0.0);
  EXPECT_EQ(m.joint(j).limits.velocity, 10.0);  // still from the URDF
  EXPECT_EQ(m.joint(j).limits.effort, 20.0);
}

// Restores an environment variable when it goes out of scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value)
      setenv(name, value, 1);
    else
      unsetenv(name);
  }
  ~ScopedEnv() {
    if (old_)
      setenv(name_, old_->c_str(), 1);
    else
      unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

TEST(RobotId, ResolvesWithoutConfigDirVariable) {
  ScopedEnv env("VERTEBRA_CONFIG_DIR", nullptr);
  const auto r = LoadRobot("spot_articulated");
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ((*r)->id(), "spot_articulated");
  EXPECT_EQ((*r)->num_torso_joints(), 2);
  const auto p = ResolveRobotRoleFile("spot_articulated");
  ASSERT_TRUE(p.ok());
  EXPECT_NE(p->find("/robots/spot_articulated.yaml"), std::string::npos) << *p;
}

TEST(RobotId, ResolvesWithConfigDirVariable) {
  {
    ScopedEnv env("VERTEBRA_CONFIG_DIR", VERTEBRA_CONFIG_DIR_FOR_TESTS);
    const auto r = LoadRobot("spot_articulated");
    ASSERT_TRUE(r.ok()) << r.status().message();
    EXPECT_EQ((*r)->role_path(), std::string(VERTEBRA_CONFIG_DIR_FOR_TESTS) + "/robots/spot_articulated.yaml");
  }
  // The variable really is used: an id that exists only in test/data/config.
  {
    ScopedEnv env("VERTEBRA_CONFIG_DIR", VERTEBRA_TEST_DATA_DIR "/config");
    const auto tiny = LoadRobot("tiny");
    ASSERT_TRUE(tiny.ok()) << tiny.status().message();
    EXPECT_EQ((*tiny)->id(), "tiny");
    const auto spot = LoadRobot("spot_articulated");
    ASSERT_FALSE(spot.ok());
    EXPECT_NE(spot.status().message().find(VERTEBRA_TEST_DATA_DIR "/config/robots/spot_articulated.yaml"),
              std::string::npos)
        << spot.status().message();
  }
  {
    ScopedEnv env("VERTEBRA_CONFIG_DIR", nullptr);
    EXPECT_FALSE(LoadRobot("tiny").ok());
  }
}

TEST(RobotId, BadIdsGiveClearErrors) {
  ScopedEnv env("VERTEBRA_CONFIG_DIR", nullptr);
  struct Case {
    std::string id;
    StatusCode code;
    std::vector<std::string> must_name;
  };
  const std::vector<Case> cases = {
      {"no_such_robot", StatusCode::kNotFound, {"unknown robot id 'no_such_robot'", "/robots/no_such_robot.yaml"}},
      {"spot articulated", StatusCode::kInvalidArgument, {"'spot articulated'", "only letters, digits"}},
      {"", StatusCode::kInvalidArgument, {"empty robot id"}},
      {kBad + "no_such_file.yaml", StatusCode::kNotFound, {kBad + "no_such_file.yaml", "does not exist"}},
      {kBad, StatusCode::kInvalidArgument, {kBad, "not a regular file (a directory)"}},
  };
  for (const Case& c : cases) {
    const auto r = LoadRobot(c.id);
    ASSERT_FALSE(r.ok()) << "'" << c.id << "' loaded";
    EXPECT_EQ(r.status().code(), c.code) << c.id << ": " << r.status().message();
    for (const auto& s : c.must_name)
      EXPECT_NE(r.status().message().find(s), std::string::npos) << "'" << s << "' missing in: " << r.status().message();
  }
}

}  // namespace
}  // namespace vertebra
