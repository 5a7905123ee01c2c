#include "vertebra/terrain/terrain_factory.h"

#include <cmath>
#include <functional>
#include <sstream>

#include "vertebra/common/limits.h"
#include "vertebra/terrain/analytic_terrains.h"
#include "vertebra/terrain/height_map.h"

namespace vertebra {
namespace {

constexpr double kPi = 3.14159265358979323846;

// One user-settable field: where it goes and what it must satisfy.
struct Field {
  const char* name;
  double* target;
  std::function<bool(double)> valid;
  const char* expected;  // text for the error message
};

bool Any(double) { return true; }
bool Positive(double v) { return v > 0.0; }

std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Copies params.values into the fields, rejecting unknown names, non-finite and invalid values.
Status ApplyFields(const std::string& terrain, const TerrainParams& params, std::vector<Field> fields,
                   std::optional<double>* friction) {
  const std::string ctx = "terrain '" + terrain + "'";
  fields.push_back({"friction_coefficient", nullptr, Positive, "a number > 0"});
  for (const auto& [key, value] : params.values) {
    const Field* f = nullptr;
    for (const Field& c : fields)
      if (key == c.name) f = &c;
    if (!f) {
      std::string names;
      for (const Field& c : fields) names += std::string(names.empty() ? "" : ", ") + c.name;
      return InvalidArgument(ctx + ": unknown field '" + key + "' (accepted: " + names + ")");
    }
    if (!std::isfinite(value))
      return InvalidArgument(ctx + ": field '" + key + "' = " + Num(value) + ", expected a finite number");
    if (!f->valid(value))
      return InvalidArgument(ctx + ": field '" + key + "' = " + Num(value) + ", expected " + f->expected);
    // Every terrain length, height and count: within limits::kMaxCoordinate [m].
    if (std::abs(value) > limits::kMaxCoordinate)
      return InvalidArgument(ctx + ": field '" + key + "' = " + Num(value) + ", expected at most " +
                             Num(limits::kMaxCoordinate) + " in magnitude");
    if (!f->target && value > limits::kMaxFriction)
      return InvalidArgument(ctx + ": field '" + key + "' = " + Num(value) + ", expected at most " +
                             Num(limits::kMaxFriction));
    if (f->target) *f->target = value;
    else *friction = value;
  }
  return Status::Ok();
}

// Cross-field check (sizes relative to the smoothing width).
Status Require(bool ok, const std::string& terrain, const std::string& message) {
  return ok ? Status::Ok() : InvalidArgument("terrain '" + terrain + "': " + message);
}

template <typename T>
Result<std::unique_ptr<Terrain>> Finish(std::unique_ptr<T> t, const std::optional<double>& mu) {
  t->set_friction_coefficient(mu);
  return std::unique_ptr<Terrain>(std::move(t));
}

}  // namespace

std::vector<std::string> TerrainNames() {
  return {"flat", "block", "stairs", "gap", "slope", "chimney", "height_map"};
}

Result<std::unique_ptr<Terrain>> MakeTerrain(const std::string& name, const TerrainParams& params) {
  std::optional<double> mu;
  if (name != "height_map" && !params.file.empty())
    return InvalidArgument("terrain '" + name + "': field 'file' is only accepted by height_map");
  if (name != "height_map" && params.grid)
    return InvalidArgument("terrain '" + name + "': an inline height map is only accepted by height_map");
  if (name == "flat") {
    FlatTerrain::Params p;
    VERTEBRA_RETURN_IF_ERROR(ApplyFields(name, params, {{"height", &p.height, Any, "a number"}}, &mu));
    return Finish(std::make_unique<FlatTerrain>(p), mu);
  }
  if (name == "block") {
    BlockTerrain::Params p;
    VERTEBRA_RETURN_IF_ERROR(ApplyFields(name, params,
        {{"start", &p.start, Any, "a number"},
         {"length", &p.length, Positive, "a length > 0"},
         {"height", &p.height, Any, "a number"},
         {"smoothing", &p.smoothing, Positive, "a width > 0"}}, &mu));
    VERTEBRA_RETURN_IF_ERROR(Require(p.length > p.smoothing, name, "field 'length' = " + Num(p.length) +
                                     ", expected > smoothing = " + Num(p.smoothing)));
    return Finish(std::make_unique<BlockTerrain>(p), mu);
  }
  if (name == "stairs") {
    StairsTerrain::Params p;
    VERTEBRA_RETURN_IF_ERROR(ApplyFields(name, params,
        {{"start", &p.start, Any, "a number"},
         {"step_length", &p.step_length, Positive, "a length > 0"},
         {"step_height", &p.step_height, Any, "a number"},
         {"num_steps", &p.num_steps,
          [](double v) { return v >= 1.0 && v <= 1000.0 && v == std::round(v); },
          "an integer in [1, 1000]"},
         {"smoothing", &p.smoothing, Positive, "a width > 0"}}, &mu));
    VERTEBRA_RETURN_IF_ERROR(Require(p.step_length > p.smoothing, name, "field 'step_length' = " +
                                     Num(p.step_length) + ", expected > smoothing = " + Num(p.smoothing)));
    return Finish(std::make_unique<StairsTerrain>(p), mu);
  }
  if (name == "gap") {
    GapTerrain::Params p;
    VERTEBRA_RETURN_IF_ERROR(ApplyFields(name, params,
        {{"start", &p.start, Any, "a number"},
         {"width", &p.width, Positive, "a width > 0"},
         {"depth", &p.depth, Positive, "a depth > 0"},
         {"smoothing", &p.smoothing, Positive, "a width > 0"}}, &mu));
    VERTEBRA_RETURN_IF_ERROR(Require(p.width > p.smoothing, name, "field 'width' = " + Num(p.width) +
                                     ", expected > smoothing = " + Num(p.smoothing)));
    return Finish(std::make_unique<GapTerrain>(p), mu);
  }
  if (name == "slope") {
    SlopeTerrain::Params p;
    VERTEBRA_RETURN_IF_ERROR(ApplyFields(name, params,
        {{"start", &p.start, Any, "a number"},
         {"length", &p.length, Positive, "a length > 0"},
         {"angle", &p.angle, [](double v) { return std::abs(v) < 0.5 * kPi - 1e-3; },
          "an angle with |angle| < pi/2 [rad]"},
         {"smoothing", &p.smoothing, Positive, "a width > 0"}}, &mu));
    VERTEBRA_RETURN_IF_ERROR(Require(p.length > p.smoothing, name, "field 'length' = " + Num(p.length) +
                                     ", expected > smoothing = " + Num(p.smoothing)));
    return Finish(std::make_unique<SlopeTerrain>(p), mu);
  }
  if (name == "chimney") {
    ChimneyTerrain::Params p;
    VERTEBRA_RETURN_IF_ERROR(ApplyFields(name, params,
        {{"start", &p.start, Any, "a number"},
         {"length", &p.length, Positive, "a length > 0"},
         {"half_width", &p.half_width, Positive, "a half width > 0"},
         {"angle", &p.angle, [](double v) { return v > 0.0 && v < 0.5 * kPi - 1e-3; },
          "an angle in (0, pi/2) [rad]"},
         {"smoothing", &p.smoothing, Positive, "a width > 0"}}, &mu));
    VERTEBRA_RETURN_IF_ERROR(Require(p.length > p.smoothing, name, "field 'length' = " + Num(p.length) +
                                     ", expected > smoothing = " + Num(p.smoothing)));
    VERTEBRA_RETURN_IF_ERROR(Require(p.half_width > 0.5 * p.smoothing, name,
                                     "field 'half_width' = " + Num(p.half_width) +
                                     ", expected > smoothing / 2 = " + Num(0.5 * p.smoothing)));
    return Finish(std::make_unique<ChimneyTerrain>(p), mu);
  }
  if (name == "height_map") {
    VERTEBRA_RETURN_IF_ERROR(ApplyFields(name, params, {}, &mu));
    if (params.grid && !params.file.empty())
      return InvalidArgument("terrain 'height_map': give either field 'file' or an inline grid, not both");
    if (params.grid) {
      const HeightMapGrid& g = *params.grid;
      Result<std::unique_ptr<HeightMapTerrain>> map =
          HeightMapTerrain::Create(g.origin_x, g.origin_y, g.resolution, g.rows, g.cols, g.heights);
      if (!map.ok()) return map.status().WithContext("terrain 'height_map'");
      return Finish(std::move(map).value(), mu);
    }
    if (params.file.empty())
      return InvalidArgument("terrain 'height_map': field 'file' is missing, expected a YAML height map path");
    Result<std::unique_ptr<HeightMapTerrain>> map = HeightMapTerrain::LoadFile(params.file);
    if (!map.ok()) return map.status().WithContext("terrain 'height_map'");
    std::unique_ptr<HeightMapTerrain> t = std::move(map).value();
    if (!mu) mu = t->friction_coefficient();  // the caller's value overrides the file's
    return Finish(std::move(t), mu);
  }
  std::string names;
  for (const std::string& n : TerrainNames()) names += (names.empty() ? "" : ", ") + n;
  return NotFound("unknown terrain '" + name + "' (expected one of: " + names + ")");
}

}  // namespace vertebra
