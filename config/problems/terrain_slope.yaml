# Trot 2.5 m in 3 s up a 0.15 rad ramp (1 m long, starting at x = 1 m) onto its top.
# Schema: config/problems/README.md; terrain fields: config/terrains/README.md and
# include/vertebra/terrain/terrain_factory.h. Solve with
#   vertebra-solve --config config/problems/terrain_slope.yaml --out /tmp/terrain_slope
schema_version: 1
description: "Trot 2.5 m in 3 s up a 0.15 rad ramp (1 m long, starting at x = 1 m) onto its top."
robot: spot_articulated
gait: trot
distance: 2.5          # [m] along +x
duration: 3.0          # T [s]
terrain:
  name: slope
  start: 1.0          # [m] x where the ramp starts
  length: 1.0         # [m] along x
  angle: 0.15         # [rad] inclination
