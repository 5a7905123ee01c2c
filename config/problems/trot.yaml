# Trot 1.5 m in 2 s on flat ground.
# Schema: config/problems/README.md. Solve with
#   vertebra-solve --config config/problems/trot.yaml --out /tmp/trot
schema_version: 1
description: "Trot 1.5 m in 2 s on flat ground."
robot: spot_articulated
gait: trot
distance: 1.5          # [m] along the initial heading (+x)
duration: 2.0          # T [s]
terrain: flat
