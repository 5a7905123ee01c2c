# Vertebra role file for robot id 'spot_rigid' (schema: README.md in this directory).
# spot_articulated with both torso joints fixed (same links, same legs).
# ROM centres are the nominal feet in the base frame (body).
schema_version: 1
urdf: spot_rigid.urdf
base_link: body
torso_joints: []
legs:
  LF:
    joints: [lf_haa, lf_hfe, lf_kfe]
    nominal: [0.0, 0.82, -1.5]
    foot:
      link: lf_foot
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [0.3007, 0.1659, -0.5091]
      half_extents: [0.2, 0.1, 0.1]
  RF:
    joints: [rf_haa, rf_hfe, rf_kfe]
    nominal: [0.0, 0.82, -1.5]
    foot:
      link: rf_foot
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [0.3007, -0.1659, -0.5091]
      half_extents: [0.2, 0.1, 0.1]
  LH:
    joints: [lh_haa, lh_hfe, lh_kfe]
    nominal: [0.0, 0.82, -1.5]
    foot:
      link: lh_foot
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [-0.295, 0.1659, -0.5091]
      half_extents: [0.2, 0.1, 0.1]
  RH:
    joints: [rh_haa, rh_hfe, rh_kfe]
    nominal: [0.0, 0.82, -1.5]
    foot:
      link: rh_foot
      offset: [0.0, 0.0, 0.0]
    range_of_motion:
      center: [-0.295, -0.1659, -0.5091]
      half_extents: [0.2, 0.1, 0.1]
friction_coefficient: 0.8
max_normal_force: 1235.0   # [N] per foot, about 2.5 x m g (m = 50.34 kg, m g = 493.8 N)
