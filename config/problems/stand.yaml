# Stand still for 1 s on flat ground (all four feet in stance).
# Schema: config/problems/README.md. Solve with
#   vertebra-solve --config config/problems/stand.yaml --out /tmp/stand
schema_version: 1
description: "Stand still for 1 s on flat ground (all four feet in stance)."
robot: spot_articulated
gait: stand
distance: 0.0          # [m] along the initial heading (+x)
duration: 1.0          # T [s]
terrain: flat
