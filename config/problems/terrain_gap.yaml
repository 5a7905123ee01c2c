# Pronk 2 m in 3 s across a 0.2 m wide, 0.5 m deep gap starting at x = 1 m.
# Schema: config/problems/README.md; terrain fields: config/terrains/README.md and
# include/vertebra/terrain/terrain_factory.h. Solve with
#   vertebra-solve --config config/problems/terrain_gap.yaml --out /tmp/terrain_gap
schema_version: 1
description: "Pronk 2 m in 3 s across a 0.2 m wide, 0.5 m deep gap starting at x = 1 m."
robot: spot_articulated
gait: pronk
distance: 2.0          # [m] along +x
duration: 3.0          # T [s]
terrain:
  name: gap
  start: 1.0          # [m] x of the near edge
  width: 0.2          # [m]
  depth: 0.5          # [m]
