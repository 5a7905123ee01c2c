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
# With the joint-space families on (their default) this trot needs longer inner
# solves: measured (threads 1), 30 inner iterations per outer end infeasible or at
# the time limit after 37-40 outer iterations (also at effort scales 1.2 and 1.5);
# 60 succeed in 12/591 outer/inner iterations, within the families' limits
# (massless-leg torque 0.90 x the URDF effort).
solver:
  max_inner_iterations: 60
