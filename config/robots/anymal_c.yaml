# Vertebra role file for robot id 'anymal_c' (schema: README.md in this directory).
# ANYmal C. Legs keep their names (LF RF LH RH). Several links share a name with a
# joint (LF_HAA, LF_HFE, LF_KFE are both); the joints are meant here and the feet are
# the LF_FOOT.. links (there are no joints of that name).
# Nominal stance: HFE +-0.7, KFE -+1.0 rad, knees pointing inward, HAA 0 (the SRDF
# 'standing' pose of example-robot-data with HAA set to 0).
schema_version: 1
urdf: anymal_c.urdf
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
      center: [0.3601, 0.3012, -0.5149]
      half_extents: [0.15, 0.1, 0.1]
  RF:
    joints: [RF_HAA, RF_HFE, RF_KFE]
    nominal: [0.0, 0.7, -1.0]
    foot:
      link: RF_FOOT
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [0.3601, -0.3012, -0.5149]
      half_extents: [0.15, 0.1, 0.1]
  LH:
    joints: [LH_HAA, LH_HFE, LH_KFE]
    nominal: [0.0, -0.7, 1.0]
    foot:
      link: LH_FOOT
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [-0.3601, 0.3012, -0.5149]
      half_extents: [0.15, 0.1, 0.1]
  RH:
    joints: [RH_HAA, RH_HFE, RH_KFE]
    nominal: [0.0, -0.7, 1.0]
    foot:
      link: RH_FOOT
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [-0.3601, -0.3012, -0.5149]
      half_extents: [0.15, 0.1, 0.1]
friction_coefficient: 0.8
max_normal_force: 1279.0   # [N] per foot, about 2.5 x m g (m = 52.1348 kg, m g = 511.4 N)
# URDF inertias accepted although their principal moments violate the triangle
# inequality I1 + I2 >= I3 (checked before urdfdom reads the URDF):
# the published depth cameras and the hatch (0.14-0.16 kg each).
inertia_exceptions: [depth_camera_front_camera, depth_camera_rear_camera, depth_camera_left_camera, depth_camera_right_camera, hatch]
