# Trot 2.5 m in 3 s up three 0.08 m steps (run 0.3 m) starting at x = 1 m.
# Schema: config/problems/README.md; terrain fields: config/terrains/README.md and
# include/vertebra/terrain/terrain_factory.h. Solve with
#   vertebra-solve --config config/problems/terrain_stairs.yaml --out /tmp/terrain_stairs
schema_version: 1
description: "Trot 2.5 m in 3 s up three 0.08 m steps (run 0.3 m) starting at x = 1 m."
robot: spot_articulated
gait: trot
distance: 2.5          # [m] along +x
duration: 3.0          # T [s]
terrain:
  name: stairs
  start: 1.0          # [m] x of the first edge
  step_length: 0.3    # [m] run
  step_height: 0.08   # [m] rise
  num_steps: 3
