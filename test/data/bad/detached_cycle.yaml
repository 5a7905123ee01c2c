# good.yaml on detached_cycle.urdf (two links in a loop, away from the root)
schema_version: 1
urdf: detached_cycle.urdf
base_link: body
torso_joints: [spine]
torso_nominal: [0.0]
legs:
  LF:
    joints: [lf_hfe, lf_kfe]
    nominal: [0.5, -1.0]
    foot: {link: lf_foot, offset: [0.0, 0.0, -0.01]}
    range_of_motion: {center: [0.1, 0.15, -0.35], half_extents: [0.1, 0.05, 0.05]}
  RF:
    joints: [rf_hfe, rf_kfe]
    nominal: [0.5, -1.0]
    foot: {link: rf_foot, offset: [0.0, 0.0, -0.01]}
    range_of_motion: {center: [0.1, -0.15, -0.35], half_extents: [0.1, 0.05, 0.05]}
  LH:
    joints: [lh_hfe, lh_kfe]
    nominal: [0.5, -1.0]
    foot: {link: lh_foot, offset: [0.0, 0.0, -0.01]}
    range_of_motion: {center: [-0.2, 0.15, -0.35], half_extents: [0.1, 0.05, 0.05]}
  RH:
    joints: [rh_hfe, rh_kfe]
    nominal: [0.5, -1.0]
    foot: {link: rh_foot, offset: [0.0, 0.0, -0.01]}
    range_of_motion: {center: [-0.2, -0.15, -0.35], half_extents: [0.1, 0.05, 0.05]}
friction_coefficient: 0.8
max_normal_force: 200.0
