<?xml version="1.0"?>
<!--
  Minitaur quadruped (Ghost Robotics), written for hrlq from the facts of the
  public Bullet model (bulletphysics/bullet3, data/quadruped/minitaur.urdf,
  zlib-style licence by Erwin Coumans, Google Inc.): link dimensions, masses,
  joint origins, axes and collision geometry are those of that model.

  Differences from the public file:
  - inertia tensors are real values, computed from the collision shapes by the
    rule pybullet applies by default (box inertia of the axis-aligned bounding
    box of the link's shapes, each side grown by two 1 mm collision margins
    (cylinders: the margin of their 32-sided hull as well); a link without
    collision shape gets that of an empty 2 mm box);
    the public file carries placeholders (1.0). hrlq recomputes them at load
    time by default and a test checks that both agree.
  - no visual meshes: the analysis renderer draws the collision shapes.

  Frames: x forward, y left, z up. Each leg is a five-bar loop
  (motor L, motor R, two upper legs, two lower legs); the loop is closed at the
  toe by a point-to-point constraint that hrlq adds (not part of URDF).
  Motor order used by hrlq (the public environment's): front_left L/R,
  back_left L/R, front_right L/R, back_right L/R.
-->
<robot name="minitaur">

  <!-- Body: centre box and two side boxes (3 kg), two side plates (0.1 kg each). -->
  <link name="base_chassis_link">
    <inertial>
      <mass value="3"/>
      <inertia ixx="2.409700e-02" ixy="0" ixz="0" iyy="2.885200e-02" iyz="0" izz="5.035700e-02"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.33 0.1 0.07"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0.1 0" rpy="0 0 0"/>
      <geometry><box size="0.17 0.1 0.05"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.1 0" rpy="0 0 0"/>
      <geometry><box size="0.17 0.1 0.05"/></geometry>
    </collision>
  </link>
  <link name="chassis_left">
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="7.073333e-05" ixy="0" ixz="0" iyy="9.894000e-04" iyz="0" izz="1.030733e-03"/>
    </inertial>
    <collision>
      <origin xyz="0 0.035 0" rpy="0 0 0"/>
      <geometry><box size="0.34 0.01 0.04"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.035 0" rpy="0 0 0"/>
      <geometry><box size="0.34 0.01 0.04"/></geometry>
    </collision>
  </link>
  <joint name="chassis_left_center" type="fixed">
    <parent link="base_chassis_link"/>
    <child link="chassis_left"/>
    <origin xyz="0 0.1 0" rpy="0.0872665 0 0"/>
  </joint>
  <link name="chassis_right">
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="7.073333e-05" ixy="0" ixz="0" iyy="9.894000e-04" iyz="0" izz="1.030733e-03"/>
    </inertial>
    <collision>
      <origin xyz="0 0.035 0" rpy="0 0 0"/>
      <geometry><box size="0.34 0.01 0.04"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.035 0" rpy="0 0 0"/>
      <geometry><box size="0.34 0.01 0.04"/></geometry>
    </collision>
  </link>
  <joint name="chassis_right_center" type="fixed">
    <parent link="base_chassis_link"/>
    <child link="chassis_right"/>
    <origin xyz="0 -0.1 0" rpy="-0.0872665 0 0"/>
  </joint>

  <!-- Leg front_left: motors L and R on the left side plate, upper legs 0.11 m, lower legs to the toe. -->
  <link name="motor_front_leftL_link">
    <inertial>
      <mass value="0.25"/>
      <inertia ixx="1.905133e-04" ixy="0" ixz="0" iyy="1.905133e-04" iyz="0" izz="3.435267e-04"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0434" length="0.026"/></geometry>
    </collision>
  </link>
  <joint name="motor_front_leftL_joint" type="continuous">
    <parent link="chassis_left"/>
    <child link="motor_front_leftL_link"/>
    <origin xyz="0.21 0.025 0" rpy="1.57075 0 3.141592"/>
    <axis xyz="0 0 1"/>
    <limit effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="upper_leg_front_leftL_link">
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="5.286667e-05" ixy="0" ixz="0" iyy="5.286667e-05" iyz="0" izz="1.200000e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.01 0.01 0.11"/></geometry>
    </collision>
  </link>
  <joint name="motor_front_leftL_link" type="fixed">
    <parent link="motor_front_leftL_link"/>
    <child link="upper_leg_front_leftL_link"/>
    <origin xyz="0 0.06 -0.015" rpy="-1.57075 0 0"/>
  </joint>
  <link name="lower_leg_front_leftL_link">
    <contact>
      <lateral_friction value="1"/>
      <stiffness value="10000"/>
      <damping value="10"/>
    </contact>
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="1.672667e-04" ixy="0" ixz="0" iyy="1.672667e-04" iyz="0" izz="1.200000e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><box size="0.01 0.01 0.198"/></geometry>
    </collision>
  </link>
  <joint name="knee_front_leftL_link" type="revolute">
    <parent link="upper_leg_front_leftL_link"/>
    <child link="lower_leg_front_leftL_link"/>
    <origin xyz="0 0.01 0.055" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="motor_front_leftR_link">
    <inertial>
      <mass value="0.25"/>
      <inertia ixx="1.666667e-07" ixy="0" ixz="0" iyy="1.666667e-07" iyz="0" izz="1.666667e-07"/>
    </inertial>
  </link>
  <joint name="motor_front_leftR_joint" type="continuous">
    <parent link="chassis_left"/>
    <child link="motor_front_leftR_link"/>
    <origin xyz="0.21 -0.04 0" rpy="1.57075 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="upper_leg_front_leftR_link">
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="5.286667e-05" ixy="0" ixz="0" iyy="5.286667e-05" iyz="0" izz="1.200000e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.01 0.01 0.11"/></geometry>
    </collision>
  </link>
  <joint name="hip_front_leftR_link" type="fixed">
    <parent link="motor_front_leftR_link"/>
    <child link="upper_leg_front_leftR_link"/>
    <origin xyz="0 0.06 -0.015" rpy="-1.57075 0 0"/>
  </joint>
  <link name="lower_leg_front_leftR_link">
    <contact>
      <lateral_friction value="1"/>
      <stiffness value="10000"/>
      <damping value="10"/>
    </contact>
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="1.706167e-04" ixy="0" ixz="0" iyy="1.706167e-04" iyz="0" izz="1.200000e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><box size="0.01 0.01 0.2"/></geometry>
    </collision>
  </link>
  <joint name="knee_front_leftR_link" type="revolute">
    <parent link="upper_leg_front_leftR_link"/>
    <child link="lower_leg_front_leftR_link"/>
    <origin xyz="0 0.01 0.055" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>

  <!-- Leg back_left: motors L and R on the left side plate, upper legs 0.11 m, lower legs to the toe. -->
  <link name="motor_back_leftL_link">
    <inertial>
      <mass value="0.25"/>
      <inertia ixx="1.905133e-04" ixy="0" ixz="0" iyy="1.905133e-04" iyz="0" izz="3.435267e-04"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0434" length="0.026"/></geometry>
    </collision>
  </link>
  <joint name="motor_back_leftL_joint" type="continuous">
    <parent link="chassis_left"/>
    <child link="motor_back_leftL_link"/>
    <origin xyz="-0.21 0.025 0" rpy="1.57075 0 3.141592"/>
    <axis xyz="0 0 1"/>
    <limit effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="upper_leg_back_leftL_link">
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="5.286667e-05" ixy="0" ixz="0" iyy="5.286667e-05" iyz="0" izz="1.200000e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.01 0.01 0.11"/></geometry>
    </collision>
  </link>
  <joint name="motor_back_leftL_link" type="fixed">
    <parent link="motor_back_leftL_link"/>
    <child link="upper_leg_back_leftL_link"/>
    <origin xyz="0 0.06 -0.015" rpy="-1.57075 0 0"/>
  </joint>
  <link name="lower_leg_back_leftL_link">
    <contact>
      <lateral_friction value="1"/>
      <stiffness value="10000"/>
      <damping value="10"/>
    </contact>
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="1.706167e-04" ixy="0" ixz="0" iyy="1.706167e-04" iyz="0" izz="1.200000e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><box size="0.01 0.01 0.2"/></geometry>
    </collision>
  </link>
  <joint name="knee_back_leftL_link" type="revolute">
    <parent link="upper_leg_back_leftL_link"/>
    <child link="lower_leg_back_leftL_link"/>
    <origin xyz="0 0.01 0.055" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="motor_back_leftR_link">
    <inertial>
      <mass value="0.25"/>
      <inertia ixx="1.905133e-04" ixy="0" ixz="0" iyy="1.905133e-04" iyz="0" izz="3.435267e-04"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0434" length="0.026"/></geometry>
    </collision>
  </link>
  <joint name="motor_back_leftR_joint" type="continuous">
    <parent link="chassis_left"/>
    <child link="motor_back_leftR_link"/>
    <origin xyz="-0.21 -0.04 0" rpy="1.57075 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="upper_leg_back_leftR_link">
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="5.286667e-05" ixy="0" ixz="0" iyy="5.286667e-05" iyz="0" izz="1.200000e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.01 0.01 0.11"/></geometry>
    </collision>
  </link>
  <joint name="hip_leftR_link" type="fixed">
    <parent link="motor_back_leftR_link"/>
    <child link="upper_leg_back_leftR_link"/>
    <origin xyz="0 0.06 -0.015" rpy="-1.57075 0 0"/>
  </joint>
  <link name="lower_leg_back_leftR_link">
    <contact>
      <lateral_friction value="1"/>
      <stiffness value="10000"/>
      <damping value="10"/>
    </contact>
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="1.760460e-04" ixy="0" ixz="0" iyy="1.760460e-04" iyz="0" izz="1.200000e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><box size="0.01 0.01 0.2032"/></geometry>
    </collision>
  </link>
  <joint name="knee_back_leftR_link" type="revolute">
    <parent link="upper_leg_back_leftR_link"/>
    <child link="lower_leg_back_leftR_link"/>
    <origin xyz="0 0.01 0.055" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>

  <!-- Leg front_right: motors L and R on the right side plate, upper legs 0.11 m, lower legs to the toe. -->
  <link name="motor_front_rightL_link">
    <inertial>
      <mass value="0.25"/>
      <inertia ixx="1.905133e-04" ixy="0" ixz="0" iyy="1.905133e-04" iyz="0" izz="3.435267e-04"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0434" length="0.026"/></geometry>
    </collision>
  </link>
  <joint name="motor_front_rightL_joint" type="continuous">
    <parent link="chassis_right"/>
    <child link="motor_front_rightL_link"/>
    <origin xyz="0.21 0.04 0" rpy="1.57075 0 3.141592"/>
    <axis xyz="0 0 1"/>
    <limit effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="upper_leg_front_rightL_link">
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="5.286667e-05" ixy="0" ixz="0" iyy="5.286667e-05" iyz="0" izz="1.200000e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.01 0.01 0.11"/></geometry>
    </collision>
  </link>
  <joint name="motor_front_rightL_link" type="fixed">
    <parent link="motor_front_rightL_link"/>
    <child link="upper_leg_front_rightL_link"/>
    <origin xyz="0 0.06 -0.015" rpy="-1.57075 0 0"/>
  </joint>
  <link name="lower_leg_front_rightL_link">
    <contact>
      <lateral_friction value="1"/>
      <stiffness value="10000"/>
      <damping value="10"/>
    </contact>
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="1.672667e-04" ixy="0" ixz="0" iyy="1.672667e-04" iyz="0" izz="1.200000e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><box size="0.01 0.01 0.198"/></geometry>
    </collision>
  </link>
  <joint name="knee_front_rightL_link" type="revolute">
    <parent link="upper_leg_front_rightL_link"/>
    <child link="lower_leg_front_rightL_link"/>
    <origin xyz="0 0.01 0.055" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="motor_front_rightR_link">
    <inertial>
      <mass value="0.25"/>
      <inertia ixx="1.905133e-04" ixy="0" ixz="0" iyy="1.905133e-04" iyz="0" izz="3.435267e-04"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0434" length="0.026"/></geometry>
    </collision>
  </link>
  <joint name="motor_front_rightR_joint" type="continuous">
    <parent link="chassis_right"/>
    <child link="motor_front_rightR_link"/>
    <origin xyz="0.21 -0.025 0" rpy="1.57075 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="upper_leg_front_rightR_link">
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="5.286667e-05" ixy="0" ixz="0" iyy="5.286667e-05" iyz="0" izz="1.200000e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.01 0.01 0.11"/></geometry>
    </collision>
  </link>
  <joint name="hip_front_rightR_link" type="fixed">
    <parent link="motor_front_rightR_link"/>
    <child link="upper_leg_front_rightR_link"/>
    <origin xyz="0 0.06 -0.015" rpy="-1.57075 0 0"/>
  </joint>
  <link name="lower_leg_front_rightR_link">
    <contact>
      <lateral_friction value="1"/>
      <stiffness value="10000"/>
      <damping value="10"/>
    </contact>
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="1.706167e-04" ixy="0" ixz="0" iyy="1.706167e-04" iyz="0" izz="1.200000e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><box size="0.01 0.01 0.2"/></geometry>
    </collision>
  </link>
  <joint name="knee_front_rightR_link" type="revolute">
    <parent link="upper_leg_front_rightR_link"/>
    <child link="lower_leg_front_rightR_link"/>
    <origin xyz="0 0.01 0.055" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>

  <!-- Leg back_right: motors L and R on the right side plate, upper legs 0.11 m, lower legs to the toe. -->
  <link name="motor_back_rightL_link">
    <inertial>
      <mass value="0.25"/>
      <inertia ixx="1.905133e-04" ixy="0" ixz="0" iyy="1.905133e-04" iyz="0" izz="3.435267e-04"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0434" length="0.026"/></geometry>
    </collision>
  </link>
  <joint name="motor_back_rightL_joint" type="continuous">
    <parent link="chassis_right"/>
    <child link="motor_back_rightL_link"/>
    <origin xyz="-0.21 0.04 0" rpy="1.57075 0 3.141592"/>
    <axis xyz="0 0 1"/>
    <limit effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="upper_leg_back_rightL_link">
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="5.286667e-05" ixy="0" ixz="0" iyy="5.286667e-05" iyz="0" izz="1.200000e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.01 0.01 0.11"/></geometry>
    </collision>
  </link>
  <joint name="motor_back_rightL_link" type="fixed">
    <parent link="motor_back_rightL_link"/>
    <child link="upper_leg_back_rightL_link"/>
    <origin xyz="0 0.06 -0.015" rpy="-1.57075 0 0"/>
  </joint>
  <link name="lower_leg_back_rightL_link">
    <contact>
      <lateral_friction value="1"/>
      <stiffness value="10000"/>
      <damping value="10"/>
    </contact>
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="1.706167e-04" ixy="0" ixz="0" iyy="1.706167e-04" iyz="0" izz="1.200000e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><box size="0.01 0.01 0.2"/></geometry>
    </collision>
  </link>
  <joint name="knee_back_rightL_link" type="revolute">
    <parent link="upper_leg_back_rightL_link"/>
    <child link="lower_leg_back_rightL_link"/>
    <origin xyz="0 0.01 0.055" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="motor_back_rightR_link">
    <inertial>
      <mass value="0.25"/>
      <inertia ixx="1.905133e-04" ixy="0" ixz="0" iyy="1.905133e-04" iyz="0" izz="3.435267e-04"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0434" length="0.026"/></geometry>
    </collision>
  </link>
  <joint name="motor_back_rightR_joint" type="continuous">
    <parent link="chassis_right"/>
    <child link="motor_back_rightR_link"/>
    <origin xyz="-0.21 -0.025 0" rpy="1.57075 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="upper_leg_back_rightR_link">
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="5.286667e-05" ixy="0" ixz="0" iyy="5.286667e-05" iyz="0" izz="1.200000e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.01 0.01 0.11"/></geometry>
    </collision>
  </link>
  <joint name="hip_rightR_link" type="fixed">
    <parent link="motor_back_rightR_link"/>
    <child link="upper_leg_back_rightR_link"/>
    <origin xyz="0 0.06 -0.015" rpy="-1.57075 0 0"/>
  </joint>
  <link name="lower_leg_back_rightR_link">
    <contact>
      <lateral_friction value="1"/>
      <stiffness value="10000"/>
      <damping value="10"/>
    </contact>
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="1.760460e-04" ixy="0" ixz="0" iyy="1.760460e-04" iyz="0" izz="1.200000e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><box size="0.01 0.01 0.2032"/></geometry>
    </collision>
  </link>
  <joint name="knee_back_rightR_link" type="revolute">
    <parent link="upper_leg_back_rightR_link"/>
    <child link="lower_leg_back_rightR_link"/>
    <origin xyz="0 0.01 0.055" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
</robot>
