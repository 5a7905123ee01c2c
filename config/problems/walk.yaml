# Walk (lateral sequence) 0.5 m in 3 s on flat ground.
# Schema: config/problems/README.md. Solve with
#   vertebra-solve --config config/problems/walk.yaml --out /tmp/walk
schema_version: 1
description: "Walk (lateral sequence) 0.5 m in 3 s on flat ground."
robot: spot_articulated
gait: walk
distance: 0.5          # [m] along the initial heading (+x)
duration: 3.0          # T [s]
terrain: flat
