// trajectory.csv: the plan sampled at a fixed rate, one row per sample, with a
// header naming every column (schema: schemas.md next to this header). Written
// by the solver binary; read by the IK tool, which finds columns by name.
//
// Numbers are written as the shortest decimal that parses back to the same
// double (locale-independent), so a reader recovers Trajectory::Sample exactly.
#pragma once

#include <string>
#include <vector>

#include "vertebra/common/status.h"
#include "vertebra/model/motion_sample.h"
#include "vertebra/model/robot_model.h"
#include "vertebra/problem/trajectory.h"

namespace vertebra {

// Column names of trajectory.csv for the given torso joints, in file order.
std::vector<std::string> TrajectoryCsvHeader(const std::vector<std::string>& torso_joint_names);

// Samples `trajectory` at t_k = k / rate_hz for every t_k < T (to within 1e-6 of a
// period), then once at exactly T = trajectory.duration(), and writes the rows.
// torso_joint_names must have one distinct, non-empty name per torso joint with no
// comma, quote or whitespace (LoadedPlan::torso_joint_names fits). rate_hz must be
// finite, > 0, and give at most 10^7 rows. Errors name the argument or the path.
Status WriteTrajectoryCsv(const std::string& path, const Trajectory& trajectory,
                          const std::vector<std::string>& torso_joint_names, double rate_hz);

// The text of that file (WriteTrajectoryCsv writes exactly this string, so a
// file and, e.g., a service reply built from the same arguments are equal by
// construction). Same arguments and errors, which start with "trajectory.csv: ".
Result<std::string> TrajectoryCsvText(const Trajectory& trajectory,
                                      const std::vector<std::string>& torso_joint_names, double rate_hz);

// A numeric CSV file: a header line of distinct names, then rows of finite numbers.
struct CsvTable {
  std::string source;                     // path it was read from, for messages
  std::vector<std::string> header;        // column names
  std::vector<std::vector<double>> rows;  // each of header.size()

  int num_columns() const { return static_cast<int>(header.size()); }
  int num_rows() const { return static_cast<int>(rows.size()); }
  // Index of the column called `name`, or -1.
  int FindColumn(const std::string& name) const;
  // The column called `name`; an error naming the file and the missing column otherwise.
  Result<std::vector<double>> Column(const std::string& name) const;
};

// Reads a CSV written by WriteTrajectoryCsv (or any comma-separated numeric table
// with a header). Fields may be surrounded by spaces; CRLF line ends and a final
// newline are accepted; blank lines are skipped. Errors name the path, the line
// and the column: "trajectory.csv:5: column 'x': expected a finite number, got 'abc'".
Result<CsvTable> ReadCsv(const std::string& path);

// Rows of a trajectory.csv as samples. Torso columns (<joint>, d_<joint>,
// dd_<joint>) must be present for all or none of the model's torso joints.
// Errors name the file and the column.
Result<std::vector<TrajectorySample>> SamplesFromCsv(const CsvTable& table,
                                                     const RobotModel& model);

}  // namespace vertebra
