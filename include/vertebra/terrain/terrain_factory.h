// MakeTerrain: build a terrain by name from user parameters, validating every field.
//
//   name         fields (defaults in analytic_terrains.h; all lengths [m], angles [rad])
//   flat         height
//   block        start, length, height, smoothing
//   stairs       start, step_length, step_height, num_steps, smoothing
//   gap          start, width, depth, smoothing
//   slope        start, length, angle, smoothing
//   chimney      start, length, half_width, angle, smoothing
//   height_map   (file: a YAML height map, height_map.h; no numeric fields)
// Every terrain also accepts `friction_coefficient` (> 0); if absent the terrain has
// none. Errors (kInvalidArgument, kNotFound for an unreadable file) name the terrain and
// the field, e.g. "terrain 'gap': field 'width' = nan, expected a finite number > 0".
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "vertebra/common/status.h"
#include "vertebra/terrain/terrain.h"

namespace vertebra {

// A height map given inline instead of by file (layout as HeightMapTerrain::Create:
// heights[j * cols + i] is the sample at x = origin_x + i * resolution,
// y = origin_y + j * resolution). Used by the DDS service, which never reads
// files named by a request.
struct HeightMapGrid {
  double origin_x = 0.0, origin_y = 0.0, resolution = 0.0;
  int rows = 0, cols = 0;
  std::vector<double> heights;
};

struct TerrainParams {
  std::map<std::string, double> values;  // field name -> value; missing fields keep defaults
  std::string file;                      // height map path (height_map only), as given
  std::shared_ptr<const HeightMapGrid> grid;  // inline height map (height_map only; instead of file)
};

Result<std::unique_ptr<Terrain>> MakeTerrain(const std::string& name,
                                             const TerrainParams& params = {});

// The names MakeTerrain accepts.
std::vector<std::string> TerrainNames();

}  // namespace vertebra
