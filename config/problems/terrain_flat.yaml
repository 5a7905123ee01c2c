# Trot 1.5 m in 2 s on flat ground.
# Schema: config/problems/README.md; terrain fields: config/terrains/README.md and
# include/vertebra/terrain/terrain_factory.h. Solve with
#   vertebra-solve --config config/problems/terrain_flat.yaml --out /tmp/terrain_flat
schema_version: 1
description: "Trot 1.5 m in 2 s on flat ground."
robot: spot_articulated
gait: trot
distance: 1.5          # [m] along +x
duration: 2.0          # T [s]
terrain: flat        # h = 0 everywhere
