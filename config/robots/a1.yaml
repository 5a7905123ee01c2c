# Vertebra role file for robot id 'a1' (schema: README.md in this directory).
# Unitree A1. Legs FL->LF, FR->RF, RL->LH, RR->RH.
# base_link is trunk (the URDF root 'base' is a massless link fixed to it).
# Nominal stance: thigh 0.8, calf -1.6 rad (knees point backward); thigh and calf are
# both 0.2 m, so each foot is straight below its thigh joint.
schema_version: 1
urdf: a1.urdf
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
      center: [0.1805, 0.1308, -0.2787]
      half_extents: [0.08, 0.05, 0.06]
  RF:
    joints: [FR_hip_joint, FR_thigh_joint, FR_calf_joint]
    nominal: [0.0, 0.8, -1.6]
    foot:
      link: FR_foot
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [0.1805, -0.1308, -0.2787]
      half_extents: [0.08, 0.05, 0.06]
  LH:
    joints: [RL_hip_joint, RL_thigh_joint, RL_calf_joint]
    nominal: [0.0, 0.8, -1.6]
    foot:
      link: RL_foot
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [-0.1805, 0.1308, -0.2787]
      half_extents: [0.08, 0.05, 0.06]
  RH:
    joints: [RR_hip_joint, RR_thigh_joint, RR_calf_joint]
    nominal: [0.0, 0.8, -1.6]
    foot:
      link: RR_foot
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [-0.1805, -0.1308, -0.2787]
      half_extents: [0.08, 0.05, 0.06]
friction_coefficient: 0.8
max_normal_force: 337.0   # [N] per foot, about 2.5 x m g (m = 13.741 kg, m g = 134.8 N)
