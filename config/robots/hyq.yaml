# Vertebra role file for robot id 'hyq' (schema: README.md in this directory).
# HyQ. Legs lf rf lh rh -> LF RF LH RH. base_link is trunk (the URDF root
# 'base_link' is a near-massless link fixed to it).
# Nominal stance: front HFE 0.75, KFE -1.5; hind HFE -0.75, KFE +1.5 rad. The hind
# knees bend the other way from the front knees (hind KFE limits are positive):
# knees point inward. HAA 0 (the SRDF 'straight_standing' pose).
schema_version: 1
urdf: hyq.urdf
base_link: trunk
torso_joints: []
legs:
  LF:
    joints: [lf_haa_joint, lf_hfe_joint, lf_kfe_joint]
    nominal: [0.0, 0.75, -1.5]
    foot:
      link: lf_foot
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [0.3708, 0.207, -0.5893]
      half_extents: [0.15, 0.1, 0.1]
  RF:
    joints: [rf_haa_joint, rf_hfe_joint, rf_kfe_joint]
    nominal: [0.0, 0.75, -1.5]
    foot:
      link: rf_foot
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [0.3708, -0.207, -0.5893]
      half_extents: [0.15, 0.1, 0.1]
  LH:
    joints: [lh_haa_joint, lh_hfe_joint, lh_kfe_joint]
    nominal: [0.0, -0.75, 1.5]
    foot:
      link: lh_foot
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [-0.3708, 0.207, -0.5893]
      half_extents: [0.15, 0.1, 0.1]
  RH:
    joints: [rh_haa_joint, rh_hfe_joint, rh_kfe_joint]
    nominal: [0.0, -0.75, 1.5]
    foot:
      link: rh_foot
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [-0.3708, -0.207, -0.5893]
      half_extents: [0.15, 0.1, 0.1]
friction_coefficient: 0.8
max_normal_force: 2128.0   # [N] per foot, about 2.5 x m g (m = 86.774 kg, m g = 851.3 N)
# URDF inertias accepted although their principal moments violate the triangle
# inequality I1 + I2 >= I3 (checked before urdfdom reads the URDF):
# the 1e-6 kg dummy inertias of the root link and the feet.
inertia_exceptions: [base_link, lf_foot, rf_foot, lh_foot, rh_foot]
