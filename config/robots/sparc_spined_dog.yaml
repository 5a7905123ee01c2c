# Vertebra role file for robot id 'sparc_spined_dog' (schema: README.md in this directory).
# SPARC spined dog: four torso bodies hind_body - hind_spine - front_spine - front_body
# joined by three pitch joints (all axis y), listed hind to front. The URDF root is
# hind_body; base_link is hind_spine, one of the two middle bodies (the commented-out
# 'base_fixed' joint in the URDF also attaches the world to hind_spine). The tree is
# re-rooted there, so joint_hind_spine is traversed against its URDF direction.
# Legs are two-joint (upper, lower; axis y) with no foot frame: the foot point is 0.151 m
# below the lower-leg joint, where the upstream MuJoCo model puts its foot body.
# Nominal stance from the upstream controller: hind (-0.785, 1.571), front
# (0.785, -1.571) rad, knees pointing inward; LF/RF hang from front_body, LH/RH from
# hind_body. Two-joint legs move only in their x-z plane, so the ROM y half extent is
# kept small (0.02 m).
schema_version: 1
urdf: sparc_spined_dog.urdf
base_link: hind_spine
torso_joints: [joint_hind_spine, joint_front_spine, joint_front_body]
torso_nominal: [0.0, 0.0, 0.0]   # [rad]
legs:
  LF:
    joints: [joint_front_left_leg_upper, joint_front_left_leg_lower]
    nominal: [0.7854, -1.5708]
    foot:
      link: front_left_leg_lower
      offset: [0.0, 0.0, -0.151]
    range_of_motion:
      center: [0.1397, 0.1293, -0.216]
      half_extents: [0.08, 0.02, 0.06]
  RF:
    joints: [joint_front_right_leg_upper, joint_front_right_leg_lower]
    nominal: [0.7854, -1.5708]
    foot:
      link: front_right_leg_lower
      offset: [0.0, 0.0, -0.151]
    range_of_motion:
      center: [0.1397, -0.1688, -0.216]
      half_extents: [0.08, 0.02, 0.06]
  LH:
    joints: [joint_hind_left_leg_upper, joint_hind_left_leg_lower]
    nominal: [-0.7854, 1.5708]
    foot:
      link: hind_left_leg_lower
      offset: [0.0, 0.0, -0.151]
    range_of_motion:
      center: [-0.0325, 0.1494, -0.2138]
      half_extents: [0.08, 0.02, 0.06]
  RH:
    joints: [joint_hind_right_leg_upper, joint_hind_right_leg_lower]
    nominal: [-0.7854, 1.5708]
    foot:
      link: hind_right_leg_lower
      offset: [0.0, 0.0, -0.151]
    range_of_motion:
      center: [-0.0325, -0.1486, -0.2138]
      half_extents: [0.08, 0.02, 0.06]
friction_coefficient: 0.8
max_normal_force: 141.0   # [N] per foot, about 2.5 x m g (m = 5.75204 kg, m g = 56.4 N)
# The URDF spine limits (+-10 rad, 100 rad/s) are placeholders; Vertebra uses +-0.5 rad,
# 10 rad/s and 200 rad/s^2 (effort 12 N m stays from the URDF).
joint_limits:
  joint_hind_spine: {lower: -0.5, upper: 0.5, velocity: 10.0, acceleration: 200.0}
  joint_front_spine: {lower: -0.5, upper: 0.5, velocity: 10.0, acceleration: 200.0}
  joint_front_body: {lower: -0.5, upper: 0.5, velocity: 10.0, acceleration: 200.0}
