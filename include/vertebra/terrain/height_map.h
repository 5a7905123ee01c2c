// HeightMapTerrain: a terrain sampled on a regular grid, interpolated by bicubic Hermite
// patches whose node slopes are finite differences of the samples (central inside,
// one-sided on the border). h and its gradient are continuous everywhere (C1); the
// Hessian is continuous inside each cell and may jump across grid lines.
//
// Grid: sample (i, j) lies at x = origin_x + i * resolution, y = origin_y + j * resolution,
// i = 0 .. cols-1 (along x), j = 0 .. rows-1 (along y). Outside the grid the query point
// is clamped to the grid's border, so the height extends constantly outwards and the
// derivative along a clamped direction is zero.
//
// File format (YAML, schema_version 1; see config/terrains/README.md):
//   schema_version: 1            # optional, must be 1
//   origin: [x0, y0]             # [m], position in I of heights[0][0]
//   resolution: 0.05             # [m] grid spacing in x and y, > 0
//   heights:                     # [m]; row j is y = y0 + j * resolution,
//     - [0.0, 0.0, 0.1]          #      column i is x = x0 + i * resolution
//     - [0.0, 0.1, 0.2]          # at least 2 rows of equal length >= 2
//   friction_coefficient: 0.7    # optional, > 0
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "vertebra/common/status.h"
#include "vertebra/terrain/terrain.h"

namespace vertebra {

class HeightMapTerrain final : public Terrain {
 public:
  // heights is row-major, heights[j * cols + i]. Errors name the field.
  static Result<std::unique_ptr<HeightMapTerrain>> Create(double origin_x, double origin_y,
                                                          double resolution, int rows, int cols,
                                                          std::vector<double> heights);
  // Reads the YAML file above; errors start with the path and name the field.
  static Result<std::unique_ptr<HeightMapTerrain>> LoadFile(const std::string& path);
  // The same from YAML text; `source` names it in error messages.
  static Result<std::unique_ptr<HeightMapTerrain>> ParseYaml(const std::string& text,
                                                             const std::string& source);

  HeightDerivatives CalcHeightDerivatives(double x, double y) const override;
  std::string name() const override { return "height_map"; }

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  double resolution() const { return res_; }
  double origin_x() const { return x0_; }
  double origin_y() const { return y0_; }
  double sample(int i, int j) const { return f_[Index(i, j)]; }  // heights[j][i] [m]

 private:
  HeightMapTerrain() = default;
  int Index(int i, int j) const { return j * cols_ + i; }

  double x0_ = 0.0, y0_ = 0.0, res_ = 1.0;
  int rows_ = 0, cols_ = 0;
  // Node data in grid units (per cell width): f, df/du, df/dv, d2f/dudv.
  std::vector<double> f_, fu_, fv_, fuv_;
};

}  // namespace vertebra
