<?xml version="1.0"?>
<!-- Spot-like quadruped with a three-segment torso, written for Vertebra.
     See spot_articulated.md for frames, the mass split and the limits.
     The torso joints torso_hind_pitch and torso_front_pitch are revolute about y;
     spot_rigid.urdf is the same robot with both fixed. -->
<robot name="spot_articulated">

  <material name="yellow"><color rgba="0.95 0.75 0.1 1"/></material>
  <material name="black"><color rgba="0.1 0.1 0.1 1"/></material>

  <!-- Torso: middle segment (base link, URDF root). Box piece x in [-0.15, 0.15]. -->
  <link name="body">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="8.961818182"/>
      <inertia ixx="0.07363627273" ixy="0" ixz="0" iyy="0.09417377273" iyz="0" izz="0.1138897727"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.3 0.25 0.19"/></geometry>
      <material name="yellow"/>
    </visual>
  </link>

  <!-- body_hind: frame origin on the torso joint axis at x = -0.15 m from the body centre. -->
  <joint name="torso_hind_pitch" type="revolute">
    <parent link="body"/>
    <child link="body_hind"/>
    <origin xyz="-0.15 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="0.5" effort="250" velocity="8"/>
  </joint>
  <link name="body_hind">
    <inertial>
      <origin xyz="-0.2 0 0" rpy="0 0 0"/>
      <mass value="11.94909091"/>
      <inertia ixx="0.09818169697" ixy="0" ixz="0" iyy="0.1952680606" iyz="0" izz="0.2215560606"/>
    </inertial>
    <visual>
      <origin xyz="-0.2 0 0" rpy="0 0 0"/>
      <geometry><box size="0.4 0.25 0.19"/></geometry>
      <material name="yellow"/>
    </visual>
  </link>

  <!-- body_front: frame origin on the torso joint axis at x = 0.15 m from the body centre. -->
  <joint name="torso_front_pitch" type="revolute">
    <parent link="body"/>
    <child link="body_front"/>
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="0.5" effort="250" velocity="8"/>
  </joint>
  <link name="body_front">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="11.94909091"/>
      <inertia ixx="0.09818169697" ixy="0" ixz="0" iyy="0.1952680606" iyz="0" izz="0.2215560606"/>
    </inertial>
    <visual>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <geometry><box size="0.4 0.25 0.19"/></geometry>
      <material name="yellow"/>
    </visual>
  </link>

  <!-- Leg LF (on body_front) -->
  <joint name="lf_haa" type="revolute">
    <parent link="body_front"/>
    <child link="lf_hip"/>
    <origin xyz="0.14785 0.055 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.785" upper="0.785" effort="45" velocity="12"/>
  </joint>
  <link name="lf_hip">
    <inertial>
      <origin xyz="0 0.05 0" rpy="0 0 0"/>
      <mass value="1.68"/>
      <inertia ixx="0.003094" ixy="0" ixz="0" iyy="0.003416" iyz="0" izz="0.00371"/>
    </inertial>
    <visual>
      <origin xyz="0 0.05 0" rpy="0 0 0"/>
      <geometry><box size="0.12 0.11 0.1"/></geometry>
      <material name="black"/>
    </visual>
  </link>
  <joint name="lf_hfe" type="revolute">
    <parent link="lf_hip"/>
    <child link="lf_upper_leg"/>
    <origin xyz="0 0.110945 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.899" upper="2.295" effort="45" velocity="12"/>
  </joint>
  <link name="lf_upper_leg">
    <inertial>
      <origin xyz="0.0125 0 -0.16025" rpy="0 0 0"/>
      <mass value="2.34"/>
      <inertia ixx="0.02085763875" ixy="0" ixz="0" iyy="0.02085763875" iyz="0" izz="0.001404"/>
    </inertial>
    <visual>
      <origin xyz="0.0125 0 -0.16025" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.3215"/></geometry>
      <material name="yellow"/>
    </visual>
  </link>
  <joint name="lf_kfe" type="revolute">
    <parent link="lf_upper_leg"/>
    <child link="lf_lower_leg"/>
    <origin xyz="0.025 0 -0.3205" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.793" upper="-0.255" effort="113.2" velocity="12"/>
  </joint>
  <link name="lf_lower_leg">
    <inertial>
      <origin xyz="0 0 -0.175" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.003599166667" ixy="0" ixz="0" iyy="0.003599166667" iyz="0" izz="5.25e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.175" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.35"/></geometry>
      <material name="black"/>
    </visual>
  </link>
  <joint name="lf_foot_fixed" type="fixed">
    <parent link="lf_lower_leg"/>
    <child link="lf_foot"/>
    <origin xyz="0 0 -0.35" rpy="0 0 0"/>
  </joint>
  <link name="lf_foot">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="black"/>
    </visual>
  </link>

  <!-- Leg RF (on body_front) -->
  <joint name="rf_haa" type="revolute">
    <parent link="body_front"/>
    <child link="rf_hip"/>
    <origin xyz="0.14785 -0.055 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.785" upper="0.785" effort="45" velocity="12"/>
  </joint>
  <link name="rf_hip">
    <inertial>
      <origin xyz="0 -0.05 0" rpy="0 0 0"/>
      <mass value="1.68"/>
      <inertia ixx="0.003094" ixy="0" ixz="0" iyy="0.003416" iyz="0" izz="0.00371"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.05 0" rpy="0 0 0"/>
      <geometry><box size="0.12 0.11 0.1"/></geometry>
      <material name="black"/>
    </visual>
  </link>
  <joint name="rf_hfe" type="revolute">
    <parent link="rf_hip"/>
    <child link="rf_upper_leg"/>
    <origin xyz="0 -0.110945 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.899" upper="2.295" effort="45" velocity="12"/>
  </joint>
  <link name="rf_upper_leg">
    <inertial>
      <origin xyz="0.0125 0 -0.16025" rpy="0 0 0"/>
      <mass value="2.34"/>
      <inertia ixx="0.02085763875" ixy="0" ixz="0" iyy="0.02085763875" iyz="0" izz="0.001404"/>
    </inertial>
    <visual>
      <origin xyz="0.0125 0 -0.16025" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.3215"/></geometry>
      <material name="yellow"/>
    </visual>
  </link>
  <joint name="rf_kfe" type="revolute">
    <parent link="rf_upper_leg"/>
    <child link="rf_lower_leg"/>
    <origin xyz="0.025 0 -0.3205" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.793" upper="-0.255" effort="113.2" velocity="12"/>
  </joint>
  <link name="rf_lower_leg">
    <inertial>
      <origin xyz="0 0 -0.175" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.003599166667" ixy="0" ixz="0" iyy="0.003599166667" iyz="0" izz="5.25e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.175" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.35"/></geometry>
      <material name="black"/>
    </visual>
  </link>
  <joint name="rf_foot_fixed" type="fixed">
    <parent link="rf_lower_leg"/>
    <child link="rf_foot"/>
    <origin xyz="0 0 -0.35" rpy="0 0 0"/>
  </joint>
  <link name="rf_foot">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="black"/>
    </visual>
  </link>

  <!-- Leg LH (on body_hind) -->
  <joint name="lh_haa" type="revolute">
    <parent link="body_hind"/>
    <child link="lh_hip"/>
    <origin xyz="-0.14785 0.055 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.785" upper="0.785" effort="45" velocity="12"/>
  </joint>
  <link name="lh_hip">
    <inertial>
      <origin xyz="0 0.05 0" rpy="0 0 0"/>
      <mass value="1.68"/>
      <inertia ixx="0.003094" ixy="0" ixz="0" iyy="0.003416" iyz="0" izz="0.00371"/>
    </inertial>
    <visual>
      <origin xyz="0 0.05 0" rpy="0 0 0"/>
      <geometry><box size="0.12 0.11 0.1"/></geometry>
      <material name="black"/>
    </visual>
  </link>
  <joint name="lh_hfe" type="revolute">
    <parent link="lh_hip"/>
    <child link="lh_upper_leg"/>
    <origin xyz="0 0.110945 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.899" upper="2.295" effort="45" velocity="12"/>
  </joint>
  <link name="lh_upper_leg">
    <inertial>
      <origin xyz="0.0125 0 -0.16025" rpy="0 0 0"/>
      <mass value="2.34"/>
      <inertia ixx="0.02085763875" ixy="0" ixz="0" iyy="0.02085763875" iyz="0" izz="0.001404"/>
    </inertial>
    <visual>
      <origin xyz="0.0125 0 -0.16025" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.3215"/></geometry>
      <material name="yellow"/>
    </visual>
  </link>
  <joint name="lh_kfe" type="revolute">
    <parent link="lh_upper_leg"/>
    <child link="lh_lower_leg"/>
    <origin xyz="0.025 0 -0.3205" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.793" upper="-0.255" effort="113.2" velocity="12"/>
  </joint>
  <link name="lh_lower_leg">
    <inertial>
      <origin xyz="0 0 -0.175" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.003599166667" ixy="0" ixz="0" iyy="0.003599166667" iyz="0" izz="5.25e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.175" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.35"/></geometry>
      <material name="black"/>
    </visual>
  </link>
  <joint name="lh_foot_fixed" type="fixed">
    <parent link="lh_lower_leg"/>
    <child link="lh_foot"/>
    <origin xyz="0 0 -0.35" rpy="0 0 0"/>
  </joint>
  <link name="lh_foot">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="black"/>
    </visual>
  </link>

  <!-- Leg RH (on body_hind) -->
  <joint name="rh_haa" type="revolute">
    <parent link="body_hind"/>
    <child link="rh_hip"/>
    <origin xyz="-0.14785 -0.055 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.785" upper="0.785" effort="45" velocity="12"/>
  </joint>
  <link name="rh_hip">
    <inertial>
      <origin xyz="0 -0.05 0" rpy="0 0 0"/>
      <mass value="1.68"/>
      <inertia ixx="0.003094" ixy="0" ixz="0" iyy="0.003416" iyz="0" izz="0.00371"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.05 0" rpy="0 0 0"/>
      <geometry><box size="0.12 0.11 0.1"/></geometry>
      <material name="black"/>
    </visual>
  </link>
  <joint name="rh_hfe" type="revolute">
    <parent link="rh_hip"/>
    <child link="rh_upper_leg"/>
    <origin xyz="0 -0.110945 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.899" upper="2.295" effort="45" velocity="12"/>
  </joint>
  <link name="rh_upper_leg">
    <inertial>
      <origin xyz="0.0125 0 -0.16025" rpy="0 0 0"/>
      <mass value="2.34"/>
      <inertia ixx="0.02085763875" ixy="0" ixz="0" iyy="0.02085763875" iyz="0" izz="0.001404"/>
    </inertial>
    <visual>
      <origin xyz="0.0125 0 -0.16025" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.3215"/></geometry>
      <material name="yellow"/>
    </visual>
  </link>
  <joint name="rh_kfe" type="revolute">
    <parent link="rh_upper_leg"/>
    <child link="rh_lower_leg"/>
    <origin xyz="0.025 0 -0.3205" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.793" upper="-0.255" effort="113.2" velocity="12"/>
  </joint>
  <link name="rh_lower_leg">
    <inertial>
      <origin xyz="0 0 -0.175" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.003599166667" ixy="0" ixz="0" iyy="0.003599166667" iyz="0" izz="5.25e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.175" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.35"/></geometry>
      <material name="black"/>
    </visual>
  </link>
  <joint name="rh_foot_fixed" type="fixed">
    <parent link="rh_lower_leg"/>
    <child link="rh_foot"/>
    <origin xyz="0 0 -0.35" rpy="0 0 0"/>
  </joint>
  <link name="rh_foot">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="black"/>
    </visual>
  </link>

</robot>
