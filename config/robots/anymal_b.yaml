# Vertebra role file for robot id 'anymal_b' (schema: README.md in this directory).
# ANYmal B. Legs keep their names (LF RF LH RH); feet are the LF_FOOT.. links.
# Nominal stance: HFE +-0.7, KFE -+1.0 rad, knees pointing inward (front knees
# backward, hind knees forward), HAA 0; this is the SRDF 'standing' pose of
# example-robot-data with HAA set to 0.
schema_version: 1
urdf: anymal_b.urdf
base_link: base
torso_joints: []
legs:
  LF:
    joints: [LF_HAA, LF_HFE, LF_KFE]
    nominal: [0.0, 0.7, -1.0]
    foot:
      link: LF_FOOT
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [0.3699, 0.246, -0.4686]
      half_extents: [0.15, 0.1, 0.1]
  RF:
    joints: [RF_HAA, RF_HFE, RF_KFE]
    nominal: [0.0, 0.7, -1.0]
    foot:
      link: RF_FOOT
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [0.3699, -0.246, -0.4686]
      half_extents: [0.15, 0.1, 0.1]
  LH:
    joints: [LH_HAA, LH_HFE, LH_KFE]
    nominal: [0.0, -0.7, 1.0]
    foot:
      link: LH_FOOT
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [-0.3699, 0.246, -0.4686]
      half_extents: [0.15, 0.1, 0.1]
  RH:
    joints: [RH_HAA, RH_HFE, RH_KFE]
    nominal: [0.0, -0.7, 1.0]
    foot:
      link: RH_FOOT
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [-0.3699, -0.246, -0.4686]
      half_extents: [0.15, 0.1, 0.1]
friction_coefficient: 0.8
max_normal_force: 747.0   # [N] per foot, about 2.5 x m g (m = 30.4754 kg, m g = 299.0 N)
# URDF inertias accepted although their principal moments violate the triangle
# inequality I1 + I2 >= I3 (checked before urdfdom reads the URDF):
# the 1e-6 kg dummy inertia of the root link.
inertia_exceptions: [base]
