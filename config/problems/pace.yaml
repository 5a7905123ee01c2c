# Pace 1 m in 2 s on flat ground.
# Schema: config/problems/README.md. Solve with
#   vertebra-solve --config config/problems/pace.yaml --out /tmp/pace
schema_version: 1
description: "Pace 1 m in 2 s on flat ground."
robot: spot_articulated
gait: pace
distance: 1.0          # [m] along the initial heading (+x)
duration: 2.0          # T [s]
terrain: flat
