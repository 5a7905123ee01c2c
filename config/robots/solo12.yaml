# Vertebra role file for robot id 'solo12' (schema: README.md in this directory).
# Solo-12. Legs FL->LF, FR->RF, HL->LH, HR->RH (HL/HR are the hind legs).
# Nominal stance: the SRDF 'straight_standing' pose of example-robot-data:
# front HFE 0.8, KFE -1.6; hind HFE -0.8, KFE 1.6 rad (knees pointing inward).
schema_version: 1
urdf: solo12.urdf
base_link: base_link
torso_joints: []
legs:
  LF:
    joints: [FL_HAA, FL_HFE, FL_KFE]
    nominal: [0.0, 0.8, -1.6]
    foot:
      link: FL_FOOT
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [0.1946, 0.1469, -0.2229]
      half_extents: [0.08, 0.05, 0.06]
  RF:
    joints: [FR_HAA, FR_HFE, FR_KFE]
    nominal: [0.0, 0.8, -1.6]
    foot:
      link: FR_FOOT
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [0.1946, -0.1469, -0.2229]
      half_extents: [0.08, 0.05, 0.06]
  LH:
    joints: [HL_HAA, HL_HFE, HL_KFE]
    nominal: [0.0, -0.8, 1.6]
    foot:
      link: HL_FOOT
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [-0.1946, 0.1469, -0.2229]
      half_extents: [0.08, 0.05, 0.06]
  RH:
    joints: [HR_HAA, HR_HFE, HR_KFE]
    nominal: [0.0, -0.8, 1.6]
    foot:
      link: HR_FOOT
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [-0.1946, -0.1469, -0.2229]
      half_extents: [0.08, 0.05, 0.06]
friction_coefficient: 0.8
max_normal_force: 61.0   # [N] per foot, about 2.5 x m g (m = 2.5 kg, m g = 24.5 N)
