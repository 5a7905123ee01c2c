# Test robot: spot_articulated with its front torso joint made prismatic (a telescoping
# spine, +-6 cm along x), for the tests of prismatic torso joints. Not a shipped robot.
# Spot-like quadruped with a three-segment torso (see spot_articulated.md).
# Segments: body_hind (carries LH, RH), body (base), body_front (carries LF, RF).
# Positive torso angles rotate a segment about +y: the front segment nose-down,
# the hind segment tail-up. A symmetric flexion (back arched) is front > 0, hind < 0.
# Nominal stance: HFE 0.82, KFE -1.5 rad, foot 3 mm ahead of and 0.509 m below the HFE axis.
# ROM centres are the nominal feet in the segment frame (body_front / body_hind).
schema_version: 1
urdf: spot_prismatic.urdf
base_link: body
torso_joints: [torso_hind_pitch, torso_front_slide]
torso_nominal: [0.0, 0.0]   # [rad]
legs:
  LF:
    joints: [lf_haa, lf_hfe, lf_kfe]
    nominal: [0.0, 0.82, -1.5]
    foot:
      link: lf_foot
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [0.1507, 0.1659, -0.5091]
      half_extents: [0.2, 0.1, 0.1]
  RF:
    joints: [rf_haa, rf_hfe, rf_kfe]
    nominal: [0.0, 0.82, -1.5]
    foot:
      link: rf_foot
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [0.1507, -0.1659, -0.5091]
      half_extents: [0.2, 0.1, 0.1]
  LH:
    joints: [lh_haa, lh_hfe, lh_kfe]
    nominal: [0.0, 0.82, -1.5]
    foot:
      link: lh_foot
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [-0.145, 0.1659, -0.5091]
      half_extents: [0.2, 0.1, 0.1]
  RH:
    joints: [rh_haa, rh_hfe, rh_kfe]
    nominal: [0.0, 0.82, -1.5]
    foot:
      link: rh_foot
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [-0.145, -0.1659, -0.5091]
      half_extents: [0.2, 0.1, 0.1]
friction_coefficient: 0.8
max_normal_force: 1235.0   # [N] per foot, about 2.5 x m g (m = 50.34 kg, m g = 493.8 N)
# URDF has no acceleration; 100 rad/s^2 reaches 8 rad/s in 0.08 s.
joint_limits:
  torso_hind_pitch: {acceleration: 100.0}   # URDF gives +-0.5 rad, 8 rad/s, 250 N m
  torso_front_slide: {acceleration: 20.0}   # [m/s^2]
