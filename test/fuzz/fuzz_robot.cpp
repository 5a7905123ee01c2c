// libFuzzer harness: the URDF checks + urdfdom + role-file loader
// (LoadRobotFromRoleFile). An input is "<URDF>\n%%ROLE%%\n<role file>"; the role
// file's `urdf:` is forced to the fuzzed URDF. Without the separator the input
// is the URDF and the role file is test/data/bad/good.yaml's legs on it.
// Seeds: config/robots/*.urdf + *.yaml (tools/fuzz-and-sanitize.sh).
#include <string>

#include "fuzz_util.h"
#include "vertebra/model/robot_model.h"

namespace {

const char kSeparator[] = "\n%%ROLE%%\n";

const char kDefaultRole[] =
    "base_link: body\n"
    "torso_joints: [spine]\n"
    "legs:\n"
    "  LF: {joints: [lf_hfe, lf_kfe], nominal: [0.5, -1.0], foot: {link: lf_foot},\n"
    "       range_of_motion: {center: [0.1, 0.15, -0.35], half_extents: [0.1, 0.05, 0.05]}}\n"
    "  RF: {joints: [rf_hfe, rf_kfe], nominal: [0.5, -1.0], foot: {link: rf_foot},\n"
    "       range_of_motion: {center: [0.1, -0.15, -0.35], half_extents: [0.1, 0.05, 0.05]}}\n"
    "  LH: {joints: [lh_hfe, lh_kfe], nominal: [0.5, -1.0], foot: {link: lh_foot},\n"
    "       range_of_motion: {center: [-0.2, 0.15, -0.35], half_extents: [0.1, 0.05, 0.05]}}\n"
    "  RH: {joints: [rh_hfe, rh_kfe], nominal: [0.5, -1.0], foot: {link: rh_foot},\n"
    "       range_of_motion: {center: [-0.2, -0.15, -0.35], half_extents: [0.1, 0.05, 0.05]}}\n"
    "max_normal_force: 200.0\n";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string in(reinterpret_cast<const char*>(data), size);
  const size_t sep = in.find(kSeparator);
  const std::string urdf = sep == std::string::npos ? in : in.substr(0, sep);
  std::string role = sep == std::string::npos ? std::string(kDefaultRole) : in.substr(sep + sizeof(kSeparator) - 1);
  // Point the role file at the fuzzed URDF: drop its own urdf line, add ours.
  std::string kept;
  size_t start = 0;
  while (start < role.size()) {
    size_t end = role.find('\n', start);
    if (end == std::string::npos) end = role.size();
    const std::string line = role.substr(start, end - start);
    if (line.rfind("urdf:", 0) != 0) kept += line + "\n";
    start = end + 1;
  }
  kept = "urdf: robot.urdf\n" + kept;
  vertebra::fuzz::WriteScratch("robot.urdf", urdf.data(), urdf.size());
  const std::string role_path = vertebra::fuzz::WriteScratch("robot.yaml", kept.data(), kept.size());
  auto r = vertebra::LoadRobotFromRoleFile(role_path);
  if (r.ok() && (*r)->num_joints() < 0) __builtin_trap();
  return 0;
}
