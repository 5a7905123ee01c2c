#include "vertebra/io/trajectory_csv.h"

#include "../common/atomic_file.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "vertebra/common/read_file.h"
#include "vertebra/common/euler.h"
#include "vertebra/common/finite_json.h"
#include "vertebra/common/limits.h"

namespace vertebra {
namespace {

constexpr double kMaxRows = 1e7;

void AppendNumber(double v, std::string* line) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  line->append(buf, r.ptr);
}

// d/dt E_I(theta(t)) for ZYX Euler angles (columns: roll, pitch, yaw axes in I).
Mat3 EulerRateToOmegaWorldDot(const Vec3& theta, const Vec3& theta_d) {
  const double cp = std::cos(theta.y()), sp = std::sin(theta.y());
  const double cy = std::cos(theta.z()), sy = std::sin(theta.z());
  const double pd = theta_d.y(), yd = theta_d.z();
  Mat3 Ed;
  Ed << -sy * yd * cp - cy * sp * pd, -cy * yd, 0.0,
         cy * yd * cp - sy * sp * pd, -sy * yd, 0.0,
        -cp * pd, 0.0, 0.0;
  return Ed;
}

Status CheckTorsoNames(const std::vector<std::string>& names, int num_torso_joints) {
  if (static_cast<int>(names.size()) != num_torso_joints)
    return InvalidArgument("trajectory.csv: torso_joint_names has " + std::to_string(names.size()) +
                           " names, expected one per torso joint (" + std::to_string(num_torso_joints) +
                           ")");
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string& n = names[i];
    if (n.empty() || n.find_first_of(",\"' \t\r\n") != std::string::npos)
      return InvalidArgument("trajectory.csv: torso_joint_names[" + std::to_string(i) + "] = '" + n +
                             "', expected a non-empty name without commas, quotes or whitespace");
  }
  const std::vector<std::string> header = TrajectoryCsvHeader(names);
  std::set<std::string> seen;
  for (const std::string& h : header) {
    if (!seen.insert(h).second)
      return InvalidArgument("trajectory.csv: torso_joint_names give the column '" + h +
                             "' twice; expected distinct names that differ from the base and foot columns");
  }
  return Status::Ok();
}

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    out.push_back(Trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

std::vector<std::string> TrajectoryCsvHeader(const std::vector<std::string>& torso_joint_names) {
  std::vector<std::string> h = {"t"};
  const char* base[] = {"x", "y", "z", "roll", "pitch", "yaw"};
  for (const char* prefix : {"", "d", "dd"})
    for (const char* b : base) h.push_back(std::string(prefix) + b);
  for (const char* prefix : {"v", "a", "w", "dw"})
    for (const char* axis : {"x", "y", "z"}) h.push_back(std::string(prefix) + axis + "_I");
  for (const std::string& n : torso_joint_names) {
    h.push_back(n);
    h.push_back("d_" + n);
    h.push_back("dd_" + n);
  }
  for (int i = 0; i < kNumFeet; ++i) {
    const std::string f = std::string(FootName(i)) + "_";
    for (const char* q : {"", "d", "dd", "f"})
      for (const char* axis : {"x", "y", "z"}) h.push_back(f + q + axis);
    h.push_back(f + "contact");
  }
  return h;
}

Status WriteTrajectoryCsv(const std::string& path, const Trajectory& trajectory,
                          const std::vector<std::string>& torso_joint_names, double rate_hz) {
  Result<std::string> text = TrajectoryCsvText(trajectory, torso_joint_names, rate_hz);
  if (!text.ok()) return text.status();
  return internal::WriteFileAtomically(path, *text);
}

Result<std::string> TrajectoryCsvText(const Trajectory& trajectory,
                                      const std::vector<std::string>& torso_joint_names, double rate_hz) {
  try {
    VERTEBRA_RETURN_IF_ERROR(CheckTorsoNames(torso_joint_names, trajectory.num_torso_joints()));
    const double T = trajectory.duration();
    if (!std::isfinite(rate_hz) || !(rate_hz > 0.0) || !(T * rate_hz < kMaxRows))
      return InvalidArgument("trajectory.csv: rate_hz = " + std::to_string(rate_hz) +
                             ", expected finite, > 0 and at most " + std::to_string(kMaxRows / T) +
                             " Hz for T = " + std::to_string(T) + " s");
    // Rows k = 0 .. n-1 at k / rate, all < T by more than 1e-6 of a period, then T.
    const long n = std::max(1L, static_cast<long>(std::ceil(T * rate_hz - 1e-6)));

    std::string out;
    std::string line;
    const std::vector<std::string> header = TrajectoryCsvHeader(torso_joint_names);
    for (size_t c = 0; c < header.size(); ++c) {
      if (c) line += ',';
      line += header[c];
    }
    line += '\n';
    out += line;

    TrajectorySample s;
    for (long k = 0; k <= n; ++k) {
      const double t = (k == n) ? T : CanonicalTime(static_cast<double>(k) / rate_hz);
      trajectory.Sample(t, &s);
      const Vec3 omega_I = EulerRateToOmegaWorld(s.theta) * s.theta_d;
      const Vec3 omega_d_I = EulerRateToOmegaWorld(s.theta) * s.theta_dd +
                             EulerRateToOmegaWorldDot(s.theta, s.theta_d) * s.theta_d;
      // Nothing non-finite is written: name the first bad quantity instead.
      {
        const std::pair<const char*, const Vec3*> vecs[] = {
            {"position", &s.r},           {"euler", &s.theta},          {"velocity", &s.r_d},
            {"euler rate", &s.theta_d},   {"acceleration", &s.r_dd},    {"euler acceleration", &s.theta_dd},
            {"angular velocity", &omega_I}, {"angular acceleration", &omega_d_I}};
        std::string bad;
        for (const auto& [what, v] : vecs)
          if (bad.empty() && !v->allFinite()) bad = std::string("base ") + what;
        if (bad.empty() && (!s.q.allFinite() || !s.q_d.allFinite() || !s.q_dd.allFinite())) bad = "torso joints";
        for (int i = 0; i < kNumFeet && bad.empty(); ++i)
          if (!s.p[i].allFinite() || !s.p_d[i].allFinite() || !s.p_dd[i].allFinite() || !s.f[i].allFinite())
            bad = std::string("foot ") + FootName(i) + " position or force";
        if (!bad.empty())
          return InvalidArgument("trajectory.csv: refusing to write: " + bad + " at t = " + std::to_string(t) +
                                 " s is not finite");
      }
      line.clear();
      AppendNumber(t, &line);
      auto put3 = [&line](const Vec3& v) {
        for (int a = 0; a < 3; ++a) {
          line += ',';
          AppendNumber(v[a], &line);
        }
      };
      put3(s.r), put3(s.theta), put3(s.r_d), put3(s.theta_d), put3(s.r_dd), put3(s.theta_dd);
      put3(s.r_d), put3(s.r_dd), put3(omega_I), put3(omega_d_I);
      for (int j = 0; j < trajectory.num_torso_joints(); ++j) {
        for (double v : {s.q[j], s.q_d[j], s.q_dd[j]}) {
          line += ',';
          AppendNumber(v, &line);
        }
      }
      for (int i = 0; i < kNumFeet; ++i) {
        put3(s.p[i]), put3(s.p_d[i]), put3(s.p_dd[i]), put3(s.f[i]);
        line += s.contact[i] ? ",1" : ",0";
      }
      line += '\n';
      out += line;
    }
    return out;
  } catch (const std::exception& e) {
    return Internal(std::string("trajectory.csv: unexpected error while sampling the trajectory: ") + e.what());
  } catch (...) {
    return Internal("trajectory.csv: unexpected error while sampling the trajectory");
  }
}

int CsvTable::FindColumn(const std::string& name) const {
  for (size_t c = 0; c < header.size(); ++c)
    if (header[c] == name) return static_cast<int>(c);
  return -1;
}

Result<std::vector<double>> CsvTable::Column(const std::string& name) const {
  const int c = FindColumn(name);
  if (c < 0) {
    std::string all;
    for (size_t i = 0; i < header.size() && i < 12; ++i) all += (i ? ", " : "") + header[i];
    if (header.size() > 12) all += ", ... (" + std::to_string(header.size()) + " columns)";
    return NotFound(source + ": no column '" + name + "'; the header has " + all);
  }
  std::vector<double> out(rows.size());
  for (size_t r = 0; r < rows.size(); ++r) out[r] = rows[r][c];
  return out;
}

Result<CsvTable> ReadCsv(const std::string& path) {
  try {
    std::string text;
    VERTEBRA_RETURN_IF_ERROR(
        ReadRegularFile(path, limits::kMaxTrajectoryCsvBytes, "trajectory CSV", &text));
    std::istringstream in(text);
    CsvTable table;
    table.source = path;
    std::string line;
    long line_no = 0;
    bool have_header = false;
    while (std::getline(in, line)) {
      ++line_no;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (Trim(line).empty()) continue;
      std::vector<std::string> fields = SplitFields(line);
      const std::string where = path + ":" + std::to_string(line_no) + ": ";
      if (!have_header) {
        std::set<std::string> seen;
        for (size_t c = 0; c < fields.size(); ++c) {
          if (fields[c].empty())
            return InvalidArgument(where + "header column " + std::to_string(c + 1) + " has no name");
          if (!seen.insert(fields[c]).second)
            return InvalidArgument(where + "header names column '" + fields[c] + "' twice");
        }
        table.header = std::move(fields);
        have_header = true;
        continue;
      }
      if (fields.size() != table.header.size())
        return InvalidArgument(where + "expected " + std::to_string(table.header.size()) +
                               " fields (one per header column), got " + std::to_string(fields.size()));
      std::vector<double> row(fields.size());
      for (size_t c = 0; c < fields.size(); ++c) {
        const std::string& f = fields[c];
        const char* end = f.data() + f.size();
        const auto r = std::from_chars(f.data(), end, row[c]);
        if (f.empty() || r.ec != std::errc() || r.ptr != end || !std::isfinite(row[c]))
          return InvalidArgument(where + "column '" + table.header[c] + "': expected a finite number, got '" +
                                 (f.size() > 40 ? f.substr(0, 37) + "..." : f) + "'");
        if (std::abs(row[c]) > limits::kMaxPlanValue)
          return InvalidArgument(where + "column '" + table.header[c] + "': " + f.substr(0, 40) +
                                 " is outside [-1e9, 1e9]");
      }
      if (static_cast<double>(table.rows.size()) >= limits::kMaxTrajectoryRows)
        return InvalidArgument(where + "more than " + std::to_string(static_cast<long>(limits::kMaxTrajectoryRows)) +
                               " rows");
      table.rows.push_back(std::move(row));
    }
    if (in.bad()) return Internal(path + ": read failed");
    if (!have_header) return InvalidArgument(path + ": empty file, expected a header line");
    return table;
  } catch (const std::exception& e) {
    return Internal(path + ": unexpected error while reading the CSV: " + e.what());
  } catch (...) {
    return Internal(path + ": unexpected error while reading the CSV");
  }
}

// ------------------------------------------------------- rows as samples

Result<std::vector<TrajectorySample>> SamplesFromCsv(const CsvTable& table,
                                                     const RobotModel& model) {
  auto col = [&](const std::string& name, int* idx) -> Status {
    *idx = table.FindColumn(name);
    if (*idx < 0) return InvalidArgument(table.source + ": missing column '" + name + "'");
    return Status::Ok();
  };
  auto col3 = [&](const char* a, const char* b, const char* c, std::array<int, 3>* idx) {
    VERTEBRA_RETURN_IF_ERROR(col(a, &(*idx)[0]));
    VERTEBRA_RETURN_IF_ERROR(col(b, &(*idx)[1]));
    return col(c, &(*idx)[2]);
  };
  int it;
  VERTEBRA_RETURN_IF_ERROR(col("t", &it));
  std::array<int, 3> r, rd, rdd, th, thd, thdd;
  VERTEBRA_RETURN_IF_ERROR(col3("x", "y", "z", &r));
  VERTEBRA_RETURN_IF_ERROR(col3("dx", "dy", "dz", &rd));
  VERTEBRA_RETURN_IF_ERROR(col3("ddx", "ddy", "ddz", &rdd));
  VERTEBRA_RETURN_IF_ERROR(col3("roll", "pitch", "yaw", &th));
  VERTEBRA_RETURN_IF_ERROR(col3("droll", "dpitch", "dyaw", &thd));
  VERTEBRA_RETURN_IF_ERROR(col3("ddroll", "ddpitch", "ddyaw", &thdd));
  const int nt = model.num_torso_joints();
  std::vector<std::array<int, 3>> torso(nt);
  int present = 0;
  for (int j = 0; j < nt; ++j) {
    const std::string& n = model.joint(j).name;
    torso[j] = {table.FindColumn(n), table.FindColumn("d_" + n), table.FindColumn("dd_" + n)};
    present += (torso[j][0] >= 0) + (torso[j][1] >= 0) + (torso[j][2] >= 0);
  }
  if (present != 0 && present != 3 * nt) {
    for (int j = 0; j < nt; ++j) {
      const std::string& n = model.joint(j).name;
      const std::string names[3] = {n, "d_" + n, "dd_" + n};
      for (int c = 0; c < 3; ++c)
        if (torso[j][c] < 0)
          return InvalidArgument(table.source + ": missing column '" + names[c] +
                                 "' (torso joint columns must be all present or all absent)");
    }
  }
  const bool has_torso = present > 0;
  std::array<std::array<int, 3>, kNumFeet> p, pd, pdd, fc;
  std::array<int, kNumFeet> contact;
  for (int f = 0; f < kNumFeet; ++f) {
    const std::string F = FootName(f);
    auto c3 = [&](const std::string& suffix, std::array<int, 3>* idx) {
      return col3((F + "_" + suffix + "x").c_str(), (F + "_" + suffix + "y").c_str(),
                  (F + "_" + suffix + "z").c_str(), idx);
    };
    VERTEBRA_RETURN_IF_ERROR(c3("", &p[f]));
    VERTEBRA_RETURN_IF_ERROR(c3("d", &pd[f]));
    VERTEBRA_RETURN_IF_ERROR(c3("dd", &pdd[f]));
    VERTEBRA_RETURN_IF_ERROR(c3("f", &fc[f]));
    VERTEBRA_RETURN_IF_ERROR(col(F + "_contact", &contact[f]));
  }
  std::vector<TrajectorySample> out(table.num_rows());
  double t_prev = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < table.num_rows(); ++k) {
    const std::vector<double>& row = table.rows[k];
    TrajectorySample& s = out[k];
    auto v3 = [&](const std::array<int, 3>& i) { return Vec3(row[i[0]], row[i[1]], row[i[2]]); };
    s.t = row[it];
    if (!(s.t > t_prev)) {
      return InvalidArgument(table.source + ":" + std::to_string(k + 2) +
                             ": column 't': times must increase");
    }
    t_prev = s.t;
    s.r = v3(r), s.r_d = v3(rd), s.r_dd = v3(rdd);
    s.theta = v3(th), s.theta_d = v3(thd), s.theta_dd = v3(thdd);
    const int n = has_torso ? nt : 0;
    s.q.resize(n), s.q_d.resize(n), s.q_dd.resize(n);
    for (int j = 0; j < n; ++j) {
      s.q[j] = row[torso[j][0]];
      s.q_d[j] = row[torso[j][1]];
      s.q_dd[j] = row[torso[j][2]];
    }
    for (int f = 0; f < kNumFeet; ++f) {
      s.p[f] = v3(p[f]), s.p_d[f] = v3(pd[f]), s.p_dd[f] = v3(pdd[f]), s.f[f] = v3(fc[f]);
      const double c = row[contact[f]];
      if (c != 0.0 && c != 1.0)
        return InvalidArgument(table.source + ":" + std::to_string(k + 2) + ": column '" + FootName(f) +
                               "_contact': expected 0 or 1, got " + ShortestDecimal(c));
      s.contact[f] = c == 1.0;
    }
  }
  if (out.empty()) return InvalidArgument(table.source + ": no rows");
  return out;
}


}  // namespace vertebra
