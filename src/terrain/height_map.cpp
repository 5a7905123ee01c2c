#include "vertebra/terrain/height_map.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "vertebra/common/read_file.h"
#include "../common/yaml_reader.h"
#include "vertebra/common/limits.h"

#include "vertebra/splines/hermite.h"

namespace vertebra {
namespace {

std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Slope along one grid direction in grid units: central inside, one-sided on the border.
double Slope(const std::vector<double>& a, int n, int k, int stride, int base) {
  if (n < 2) return 0.0;
  if (k == 0) return a[base + stride] - a[base];
  if (k == n - 1) return a[base + k * stride] - a[base + (k - 1) * stride];
  return 0.5 * (a[base + (k + 1) * stride] - a[base + (k - 1) * stride]);
}

}  // namespace

Result<std::unique_ptr<HeightMapTerrain>> HeightMapTerrain::Create(double origin_x,
                                                                   double origin_y,
                                                                   double resolution, int rows,
                                                                   int cols,
                                                                   std::vector<double> heights) {
  if (!std::isfinite(origin_x) || !std::isfinite(origin_y))
    return InvalidArgument("origin = [" + Num(origin_x) + ", " + Num(origin_y) +
                           "], expected two finite coordinates [m]");
  if (!std::isfinite(resolution) || !(resolution > 0.0))
    return InvalidArgument("resolution = " + Num(resolution) + ", expected finite and > 0 [m]");
  if (rows < 2 || cols < 2)
    return InvalidArgument("heights: " + std::to_string(rows) + " x " + std::to_string(cols) +
                           " samples, expected at least 2 rows and 2 columns");
  // limits.h: coordinates and heights within kMaxCoordinate [m], at most
  // kMaxHeightMapSamples samples.
  if (std::abs(origin_x) > limits::kMaxCoordinate || std::abs(origin_y) > limits::kMaxCoordinate ||
      resolution > limits::kMaxCoordinate)
    return InvalidArgument("origin and resolution must lie within " + Num(limits::kMaxCoordinate) + " m");
  if (static_cast<double>(rows) * cols > static_cast<double>(limits::kMaxHeightMapSamples))
    return InvalidArgument("heights: " + std::to_string(rows) + " x " + std::to_string(cols) +
                           " samples, at most " + std::to_string(limits::kMaxHeightMapSamples) + " allowed");
  if (heights.size() != static_cast<size_t>(rows) * cols)
    return InvalidArgument("heights: " + std::to_string(heights.size()) + " values, expected rows * cols = " +
                           std::to_string(rows * cols));
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i)
      if (!std::isfinite(heights[j * cols + i]) || std::abs(heights[j * cols + i]) > limits::kMaxCoordinate)
        return InvalidArgument("heights[" + std::to_string(j) + "][" + std::to_string(i) + "] = " +
                               Num(heights[j * cols + i]) + ", expected a finite height within 1000 m");
  std::unique_ptr<HeightMapTerrain> t(new HeightMapTerrain());
  t->x0_ = origin_x;
  t->y0_ = origin_y;
  t->res_ = resolution;
  t->rows_ = rows;
  t->cols_ = cols;
  t->f_ = std::move(heights);
  const int n = rows * cols;
  t->fu_.resize(n);
  t->fv_.resize(n);
  t->fuv_.resize(n);
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      t->fu_[j * cols + i] = Slope(t->f_, cols, i, 1, j * cols);
      t->fv_[j * cols + i] = Slope(t->f_, rows, j, cols, i);
    }
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) t->fuv_[j * cols + i] = Slope(t->fu_, rows, j, cols, i);
  return t;
}

HeightDerivatives HeightMapTerrain::CalcHeightDerivatives(double x, double y) const {
  // Grid coordinates, clamped to the grid.
  const double gx_raw = (x - x0_) / res_, gy_raw = (y - y0_) / res_;
  const double gx = std::min(std::max(gx_raw, 0.0), static_cast<double>(cols_ - 1));
  const double gy = std::min(std::max(gy_raw, 0.0), static_cast<double>(rows_ - 1));
  const bool clamped_x = gx != gx_raw, clamped_y = gy != gy_raw;
  const int i = std::min(static_cast<int>(std::floor(gx)), cols_ - 2);
  const int j = std::min(static_cast<int>(std::floor(gy)), rows_ - 2);
  const HermiteBasis bu = CalcHermiteBasis(1.0, gx - i);
  const HermiteBasis bv = CalcHermiteBasis(1.0, gy - j);

  // M[a][b], a, b Hermite slots (x0, xd0, x1, xd1) along u and v.
  double M[4][4];
  for (int a = 0; a < 4; ++a) {
    const int ia = i + (a >= 2 ? 1 : 0);
    const bool du = (a % 2) == 1;
    for (int b = 0; b < 4; ++b) {
      const int k = Index(ia, j + (b >= 2 ? 1 : 0));
      const bool dv = (b % 2) == 1;
      M[a][b] = du ? (dv ? fuv_[k] : fu_[k]) : (dv ? fv_[k] : f_[k]);
    }
  }
  auto form = [&M](const std::array<double, 4>& wu, const std::array<double, 4>& wv) {
    double s = 0.0;
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) s += wu[a] * M[a][b] * wv[b];
    return s;
  };
  const double inv = 1.0 / res_;
  HeightDerivatives d;
  d.h = form(bu.value, bv.value);
  d.grad.x() = clamped_x ? 0.0 : form(bu.first, bv.value) * inv;
  d.grad.y() = clamped_y ? 0.0 : form(bu.value, bv.first) * inv;
  const double hxx = clamped_x ? 0.0 : form(bu.second, bv.value) * inv * inv;
  const double hyy = clamped_y ? 0.0 : form(bu.value, bv.second) * inv * inv;
  const double hxy = (clamped_x || clamped_y) ? 0.0 : form(bu.first, bv.first) * inv * inv;
  d.hess << hxx, hxy, hxy, hyy;
  return d;
}

Result<std::unique_ptr<HeightMapTerrain>> HeightMapTerrain::ParseYaml(const std::string& text,
                                                                      const std::string& source) {
  auto err = [&source](const std::string& m) { return InvalidArgument(source + ": " + m); };
  try {
    YAML::Node root;
    VERTEBRA_RETURN_IF_ERROR(internal::LoadYaml(text, source, &root));
    if (!root.IsMap()) return err("expected a YAML map with origin, resolution, heights");
    for (const auto& kv : root) {
      const std::string key = kv.first.as<std::string>();
      if (key != "schema_version" && key != "origin" && key != "resolution" && key != "heights" &&
          key != "friction_coefficient")
        return err("unknown field '" + key +
                   "' (expected schema_version, origin, resolution, heights, friction_coefficient)");
    }
    if (root["schema_version"] && root["schema_version"].as<std::string>() != "1")
      return err("schema_version = " + root["schema_version"].as<std::string>() + ", expected 1");
    const YAML::Node origin = root["origin"];
    if (!origin || !origin.IsSequence() || origin.size() != 2)
      return err("origin: expected a list [x0, y0] of two numbers [m]");
    const YAML::Node res = root["resolution"];
    if (!res || !res.IsScalar()) return err("resolution: missing, expected a number > 0 [m]");
    const YAML::Node heights = root["heights"];
    if (!heights || !heights.IsSequence() || heights.size() == 0)
      return err("heights: missing, expected a list of rows of heights [m]");
    const int rows = static_cast<int>(heights.size());
    int cols = -1;
    std::vector<double> values;
    for (int j = 0; j < rows; ++j) {
      const YAML::Node row = heights[j];
      if (!row.IsSequence())
        return err("heights[" + std::to_string(j) + "]: expected a list of heights [m]");
      if (cols < 0) cols = static_cast<int>(row.size());
      if (static_cast<int>(row.size()) != cols)
        return err("heights[" + std::to_string(j) + "]: " + std::to_string(row.size()) +
                   " values, expected " + std::to_string(cols) + " like heights[0]");
      for (int i = 0; i < cols; ++i) {
        double v;
        if (!YAML::convert<double>::decode(row[i], v))
          return err("heights[" + std::to_string(j) + "][" + std::to_string(i) + "] = '" +
                     row[i].as<std::string>("?") + "', expected a number [m]");
        values.push_back(v);
      }
    }
    double ox, oy, r;
    if (!YAML::convert<double>::decode(origin[0], ox) || !YAML::convert<double>::decode(origin[1], oy))
      return err("origin: expected two numbers [m]");
    if (!YAML::convert<double>::decode(res, r))
      return err("resolution = '" + res.as<std::string>("?") + "', expected a number > 0 [m]");
    Result<std::unique_ptr<HeightMapTerrain>> t = Create(ox, oy, r, rows, cols, std::move(values));
    if (!t.ok()) return t.status().WithContext(source);
    if (const YAML::Node mu = root["friction_coefficient"]) {
      double m;
      if (!YAML::convert<double>::decode(mu, m) || !std::isfinite(m) || !(m > 0.0))
        return err("friction_coefficient = '" + mu.as<std::string>("?") + "', expected a number > 0");
      (*t)->set_friction_coefficient(m);
    }
    return t;
  } catch (const YAML::Exception& e) {
    return err(std::string("invalid YAML: ") + e.what());
  }
}

Result<std::unique_ptr<HeightMapTerrain>> HeightMapTerrain::LoadFile(const std::string& path) {
  std::string text;
  VERTEBRA_RETURN_IF_ERROR(ReadRegularFile(path, limits::kMaxHeightMapBytes, "height map", &text));
  return ParseYaml(text, path);
}

}  // namespace vertebra
