# Trot 2 m in 3 s over the example height map config/terrains/mound.yaml (0.12 m mound at x = 1.2 m).
# Schema: config/problems/README.md; terrain fields: config/terrains/README.md and
# include/vertebra/terrain/terrain_factory.h. Solve with
#   vertebra-solve --config config/problems/terrain_height_map.yaml --out /tmp/terrain_height_map
schema_version: 1
description: "Trot 2 m in 3 s over the example height map config/terrains/mound.yaml (0.12 m mound at x = 1.2 m)."
robot: spot_articulated
gait: trot
distance: 2.0          # [m] along +x
duration: 3.0          # T [s]
terrain:
  name: height_map
  file: ../terrains/mound.yaml   # relative to this file; 0.12 m mound at (1.2, 0) m, mu = 0.7
