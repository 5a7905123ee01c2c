# Vertebra role file for robot id 'tsid_quadruped' (schema: README.md in this directory).
# TSID toy quadruped with two-joint legs (HFE, KFE; both about x).
# NOTE: this robot faces +y in its base frame (FL at x=-0.1, y=+0.2; the legs swing
# in the y-z plane), so its sagittal plane is y-z, not x-z. Legs FL->LF, FR->RF,
# BL->LH, BR->RH (BL/BR are the hind legs). Feet are the *_contact links.
# Nominal stance: HFE -0.8, KFE 1.6 rad (knees toward -y, i.e. backward; both
# segments 0.16 m, so the foot is straight below the hip). The URDF KFE limits have
# no values (read as [0, 0]); joint_limits gives [0, 2.8] rad, one knee direction.
# The legs cannot move in x, so the ROM x half extent is kept small (0.02 m).
schema_version: 1
urdf: tsid_quadruped.urdf
base_link: base_link
torso_joints: []
legs:
  LF:
    joints: [FL_HFE, FL_KFE]
    nominal: [-0.8, 1.6]
    foot:
      link: FL_contact
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [-0.1, 0.2, -0.2229]
      half_extents: [0.02, 0.08, 0.06]
  RF:
    joints: [FR_HFE, FR_KFE]
    nominal: [-0.8, 1.6]
    foot:
      link: FR_contact
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [0.1, 0.2, -0.2229]
      half_extents: [0.02, 0.08, 0.06]
  LH:
    joints: [BL_HFE, BL_KFE]
    nominal: [-0.8, 1.6]
    foot:
      link: BL_contact
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [-0.1, -0.2, -0.2229]
      half_extents: [0.02, 0.08, 0.06]
  RH:
    joints: [BR_HFE, BR_KFE]
    nominal: [-0.8, 1.6]
    foot:
      link: BR_contact
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [0.1, -0.2, -0.2229]
      half_extents: [0.02, 0.08, 0.06]
friction_coefficient: 0.8
max_normal_force: 68.0   # [N] per foot, about 2.5 x m g (m = 2.772 kg, m g = 27.2 N)
joint_limits:
  FL_KFE: {lower: 0.0, upper: 2.8}
  FR_KFE: {lower: 0.0, upper: 2.8}
  BL_KFE: {lower: 0.0, upper: 2.8}
  BR_KFE: {lower: 0.0, upper: 2.8}
