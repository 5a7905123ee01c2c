# A robot id that exists only in test/data/config, for VERTEBRA_CONFIG_DIR tests.
schema_version: 1
urdf: ../../bad/good.urdf
base_link: body
torso_joints: [spine]
legs:
  LF: {joints: [lf_hfe, lf_kfe], nominal: [0.5, -1.0], foot: {link: lf_foot},
       range_of_motion: {center: [0.1, 0.15, -0.35], half_extents: [0.1, 0.05, 0.05]}}
  RF: {joints: [rf_hfe, rf_kfe], nominal: [0.5, -1.0], foot: {link: rf_foot},
       range_of_motion: {center: [0.1, -0.15, -0.35], half_extents: [0.1, 0.05, 0.05]}}
  LH: {joints: [lh_hfe, lh_kfe], nominal: [0.5, -1.0], foot: {link: lh_foot},
       range_of_motion: {center: [-0.2, 0.15, -0.35], half_extents: [0.1, 0.05, 0.05]}}
  RH: {joints: [rh_hfe, rh_kfe], nominal: [0.5, -1.0], foot: {link: rh_foot},
       range_of_motion: {center: [-0.2, -0.15, -0.35], half_extents: [0.1, 0.05, 0.05]}}
max_normal_force: 200.0
