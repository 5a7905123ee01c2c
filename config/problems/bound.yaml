# Bound 2.5 m in 3 s on flat ground (the thesis's example plan, section 5-2).
# Schema: config/problems/README.md. Solve with
#   vertebra-solve --config config/problems/bound.yaml --out /tmp/bound
schema_version: 1
description: "Bound 2.5 m in 3 s on flat ground (the thesis's example plan, section 5-2)."
robot: spot_articulated
gait: bound
distance: 2.5          # [m] along the initial heading (+x)
duration: 3.0          # T [s]
terrain: flat
