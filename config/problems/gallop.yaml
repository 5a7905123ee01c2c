# Transverse gallop 2 m in 3 s on flat ground.
# Schema: config/problems/README.md. Solve with
#   vertebra-solve --config config/problems/gallop.yaml --out /tmp/gallop
schema_version: 1
description: "Transverse gallop 2 m in 3 s on flat ground."
robot: spot_articulated
gait: gallop
distance: 2.0          # [m] along the initial heading (+x)
duration: 3.0          # T [s]
terrain: flat
