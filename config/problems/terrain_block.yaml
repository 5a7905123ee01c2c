# Trot 2.5 m in 4 s onto and across a 0.1 m high, 1 m long block starting at x = 1 m.
# Schema: config/problems/README.md; terrain fields: config/terrains/README.md and
# include/vertebra/terrain/terrain_factory.h. Solve with
#   vertebra-solve --config config/problems/terrain_block.yaml --out /tmp/terrain_block
schema_version: 1
description: "Trot 2.5 m in 4 s onto and across a 0.1 m high, 1 m long block starting at x = 1 m."
robot: spot_articulated
gait: trot
distance: 2.5          # [m] along +x
duration: 4.0          # T [s]
terrain:
  name: block
  start: 1.0          # [m] x of the rising edge
  length: 1.0         # [m] extent along x
  height: 0.1         # [m]
