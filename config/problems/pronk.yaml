# Pronk 1 m in 2 s on flat ground.
# Schema: config/problems/README.md. Solve with
#   vertebra-solve --config config/problems/pronk.yaml --out /tmp/pronk
schema_version: 1
description: "Pronk 1 m in 2 s on flat ground."
robot: spot_articulated
gait: pronk
distance: 1.0          # [m] along the initial heading (+x)
duration: 2.0          # T [s]
terrain: flat
