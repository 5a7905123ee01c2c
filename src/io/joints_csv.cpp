#include <charconv>
#include <fstream>
#include <utility>

#include "vertebra/common/finite_json.h"
#include "vertebra/io/joint_trajectory.h"

namespace vertebra {
namespace {

// The first non-finite number of `jt`, named by column and time; Ok if none.
Status CheckJointsFinite(const std::string& path, const JointTrajectory& jt) {
  const int nj = static_cast<int>(jt.joint_names.size());
  for (int k = 0; k < jt.num_samples(); ++k) {
    if (!std::isfinite(jt.t[k]))
      return InvalidArgument(path + ": refusing to write row " + std::to_string(k) + ": t = " + ShortestDecimal(jt.t[k]));
    for (const auto& [prefix, m] : {std::pair<const char*, const Eigen::MatrixXd*>{"", &jt.q},
                                    {"d_", &jt.qd}, {"dd_", &jt.qdd}, {"tau_", &jt.tau}}) {
      for (int j = 0; j < nj && j < m->rows(); ++j) {
        if (!std::isfinite((*m)(j, k)))
          return InvalidArgument(path + ": refusing to write column '" + prefix + jt.joint_names[j] + "' at t = " +
                                 ShortestDecimal(jt.t[k]) + " s: " + ShortestDecimal((*m)(j, k)) +
                                 " is not a finite number");
      }
    }
  }
  return Status::Ok();
}

}  // namespace


Status WriteJointsCsv(const std::string& path, const JointTrajectory& jt) {
  VERTEBRA_RETURN_IF_ERROR(CheckJointsFinite(path, jt));
  std::ofstream os(path, std::ios::binary | std::ios::trunc);
  if (!os) return NotFound(path + ": cannot open for writing");
  const int nj = static_cast<int>(jt.joint_names.size());
  std::string line = "t";
  for (int j = 0; j < nj; ++j) line += "," + jt.joint_names[j];
  for (int j = 0; j < nj; ++j) line += ",d_" + jt.joint_names[j];
  for (int j = 0; j < nj; ++j) line += ",dd_" + jt.joint_names[j];
  for (int j = 0; j < nj; ++j) line += ",tau_" + jt.joint_names[j];
  for (int f = 0; f < kNumFeet; ++f) line += std::string(",") + FootName(f) + "_contact";
  os << line << "\n";
  char buf[64];
  std::string row;
  auto put = [&](double v) {
    const auto res = std::to_chars(buf, buf + sizeof(buf), v);
    row.append(buf, res.ptr);
  };
  for (int k = 0; k < jt.num_samples(); ++k) {
    row.clear();
    put(jt.t[k]);
    for (const Eigen::MatrixXd* m : {&jt.q, &jt.qd, &jt.qdd})
      for (int j = 0; j < nj; ++j) row.push_back(','), put((*m)(j, k));
    for (int j = 0; j < nj; ++j) row.push_back(','), put(jt.tau(j, k));
    for (int f = 0; f < kNumFeet; ++f) row += jt.contact[k][f] ? ",1" : ",0";
    row.push_back('\n');
    os << row;
  }
  os.close();
  if (!os) return Internal(path + ": write failed");
  return Status::Ok();
}


}  // namespace vertebra
