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
# Beyond the URDF efforts with the joint-space families on (their default,
# effort_scale 0.9): measured (threads 1) infeasible after 40 outer iterations at
# effort/velocity scales (0.9, 1), (0.9, 1.5) and (1.2, 1.2), also with 60 inner
# iterations (leg_joint_torque 2.8-15 N m left); success at (1.35, 1.35) in
# 13/291, (1.5, 1) in 13/313 and (1.5, 1.5) in 13/292 outer/inner iterations.
# So this gallop needs about 1.35-1.5 x the leg efforts (velocity 1 x suffices).
# Without the families it plans in 11/231 with 4.7 x the effort (massless legs).
joint_limits: {effort_scale: 1.5}
