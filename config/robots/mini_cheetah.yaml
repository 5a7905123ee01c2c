# Vertebra role file for robot id 'mini_cheetah' (schema: README.md in this directory).
# MIT Mini Cheetah (pybullet model). Legs fl fr hl hr -> LF RF LH RH; feet are the
# toe_* links (fixed to the shanks). Hip and knee axes are -y, so the stance
# hip -0.8, knee +1.6 rad bends the knees backward like the other robots.
# All joints are continuous (no position limits); the URDF has no <limit>, so
# velocity and effort come from joint_limits: about 17 N m and 40 rad/s at the
# ab/ad and hip joints and 26 N m, 26 rad/s at the knee (1.55:1 extra knee reduction),
# from the published Mini Cheetah actuator data.
schema_version: 1
urdf: mini_cheetah.urdf
base_link: body
torso_joints: []
legs:
  LF:
    joints: [torso_to_abduct_fl_j, abduct_fl_to_thigh_fl_j, thigh_fl_to_knee_fl_j]
    nominal: [0.0, -0.8, 1.6]
    foot:
      link: toe_fl
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [0.1692, 0.111, -0.271]
      half_extents: [0.08, 0.05, 0.06]
  RF:
    joints: [torso_to_abduct_fr_j, abduct_fr_to_thigh_fr_j, thigh_fr_to_knee_fr_j]
    nominal: [0.0, -0.8, 1.6]
    foot:
      link: toe_fr
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [0.1692, -0.111, -0.271]
      half_extents: [0.08, 0.05, 0.06]
  LH:
    joints: [torso_to_abduct_hl_j, abduct_hl_to_thigh_hl_j, thigh_hl_to_knee_hl_j]
    nominal: [0.0, -0.8, 1.6]
    foot:
      link: toe_hl
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [-0.2108, 0.111, -0.271]
      half_extents: [0.08, 0.05, 0.06]
  RH:
    joints: [torso_to_abduct_hr_j, abduct_hr_to_thigh_hr_j, thigh_hr_to_knee_hr_j]
    nominal: [0.0, -0.8, 1.6]
    foot:
      link: toe_hr
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [-0.2108, -0.111, -0.271]
      half_extents: [0.08, 0.05, 0.06]
friction_coefficient: 0.8
max_normal_force: 217.0   # [N] per foot, about 2.5 x m g (m = 8.852 kg, m g = 86.8 N)
joint_limits:
  torso_to_abduct_fl_j: {velocity: 40.0, effort: 17.0}
  abduct_fl_to_thigh_fl_j: {velocity: 40.0, effort: 17.0}
  thigh_fl_to_knee_fl_j: {velocity: 26.0, effort: 26.0}
  torso_to_abduct_fr_j: {velocity: 40.0, effort: 17.0}
  abduct_fr_to_thigh_fr_j: {velocity: 40.0, effort: 17.0}
  thigh_fr_to_knee_fr_j: {velocity: 26.0, effort: 26.0}
  torso_to_abduct_hl_j: {velocity: 40.0, effort: 17.0}
  abduct_hl_to_thigh_hl_j: {velocity: 40.0, effort: 17.0}
  thigh_hl_to_knee_hl_j: {velocity: 26.0, effort: 26.0}
  torso_to_abduct_hr_j: {velocity: 40.0, effort: 17.0}
  abduct_hr_to_thigh_hr_j: {velocity: 40.0, effort: 17.0}
  thigh_hr_to_knee_hr_j: {velocity: 26.0, effort: 26.0}
# URDF inertias accepted although their principal moments violate the triangle
# inequality I1 + I2 >= I3 (checked before urdfdom reads the URDF):
# the published thighs (0.634 kg; I1 + I2 is 4 % short of I3).
inertia_exceptions: [thigh_fr, thigh_fl, thigh_hr, thigh_hl]
