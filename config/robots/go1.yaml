# Vertebra role file for robot id 'go1' (schema: README.md in this directory).
# Unitree Go1. Legs FL->LF, FR->RF, RL->LH, RR->RH.
# base_link is trunk (the URDF root 'base' is a near-massless link fixed to it).
# Nominal stance: thigh 0.8, calf -1.6 rad (knees point backward); thigh and calf are
# both 0.213 m, so each foot is straight below its thigh joint.
schema_version: 1
urdf: go1.urdf
base_link: trunk
torso_joints: []
legs:
  LF:
    joints: [FL_hip_joint, FL_thigh_joint, FL_calf_joint]
    nominal: [0.0, 0.8, -1.6]
    foot:
      link: FL_foot
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [0.1881, 0.1268, -0.2968]
      half_extents: [0.08, 0.05, 0.06]
  RF:
    joints: [FR_hip_joint, FR_thigh_joint, FR_calf_joint]
    nominal: [0.0, 0.8, -1.6]
    foot:
      link: FR_foot
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [0.1881, -0.1268, -0.2968]
      half_extents: [0.08, 0.05, 0.06]
  LH:
    joints: [RL_hip_joint, RL_thigh_joint, RL_calf_joint]
    nominal: [0.0, 0.8, -1.6]
    foot:
      link: RL_foot
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [-0.1881, 0.1268, -0.2968]
      half_extents: [0.08, 0.05, 0.06]
  RH:
    joints: [RR_hip_joint, RR_thigh_joint, RR_calf_joint]
    nominal: [0.0, 0.8, -1.6]
    foot:
      link: RR_foot
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [-0.1881, -0.1268, -0.2968]
      half_extents: [0.08, 0.05, 0.06]
friction_coefficient: 0.8
max_normal_force: 321.0   # [N] per foot, about 2.5 x m g (m = 13.1005 kg, m g = 128.5 N)
# URDF inertias accepted although their principal moments violate the triangle
# inequality I1 + I2 >= I3 (checked before urdfdom reads the URDF):
# the 1e-6 kg dummy inertia of the root link.
inertia_exceptions: [base]
