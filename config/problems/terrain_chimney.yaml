# Trot 2 m in 3 s through a chimney (floor strip 0.2 m wide, walls at 0.4 rad) from x = 1 to 2 m.
# Schema: config/problems/README.md; terrain fields: config/terrains/README.md and
# include/vertebra/terrain/terrain_factory.h. Solve with
#   vertebra-solve --config config/problems/terrain_chimney.yaml --out /tmp/terrain_chimney
schema_version: 1
description: "Trot 2 m in 3 s through a chimney (floor strip 0.2 m wide, walls at 0.4 rad) from x = 1 to 2 m."
robot: spot_articulated
gait: trot
distance: 2.0          # [m] along +x
duration: 3.0          # T [s]
terrain:
  name: chimney
  start: 1.0          # [m] x of the entry
  length: 1.0         # [m] along x
  half_width: 0.1     # [m] half width of the floor strip
  angle: 0.4          # [rad] wall inclination
