<?xml version="1.0" encoding="utf-8"?>
<!-- =================================================================================== -->
<!-- |    Test data for wrenchwalk-kinematics, written in the style of a xacro-expanded  | -->
<!-- |    ROS description: package:// meshes, materials, transmissions, gazebo plugins,  | -->
<!-- |    ros2_control, fixed sensor frames. The right ankle roll axis is 2 cm below the  | -->
<!-- |    pitch axis, so only the left leg has the closed-form structure.                | -->
<!-- =================================================================================== -->
<robot name="ros_biped" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <material name="dark_grey">
    <color rgba="0.2 0.2 0.2 1.0"/>
  </material>
  <material name="orange">
    <color rgba="1.0 0.4 0.0 1.0"/>
  </material>
  <link name="base_link">
    <inertial>
      <origin xyz="0.0 0.0 0.05" rpy="0 0 0"/>
      <mass value="6.5"/>
      <inertia ixx="0.05" ixy="0.0" ixz="0.0" iyy="0.04" iyz="0.0" izz="0.05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://ros_biped_description/meshes/visual/pelvis.dae" scale="0.001 0.001 0.001"/>
      </geometry>
      <material name="dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://ros_biped_description/meshes/collision/pelvis.stl"/>
      </geometry>
    </collision>
  </link>
  <gazebo reference="base_link">
    <material>Gazebo/DarkGrey</material>
    <mu1>0.9</mu1>
    <mu2>0.9</mu2>
  </gazebo>
  <link name="imu_link"/>
  <link name="camera_link">
    <visual>
      <geometry><box size="0.02 0.08 0.02"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
  <link name="camera_optical_frame"/>
  <joint name="imu_joint" type="fixed">
    <origin xyz="0.0 0.0 0.1" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="imu_link"/>
  </joint>
  <joint name="camera_joint" type="fixed">
    <origin xyz="0.08 0.0 0.3" rpy="0 0.3 0"/>
    <parent link="base_link"/>
    <child link="camera_link"/>
  </joint>
  <joint name="camera_optical_joint" type="fixed">
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
    <parent link="camera_link"/>
    <child link="camera_optical_frame"/>
  </joint>
  <link name="left_hip_yaw_link">
    <inertial>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.001" ixy="0.0" ixz="0.0" iyy="0.001" iyz="0.0" izz="0.001"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://ros_biped_description/meshes/visual/left_hip_yaw_link.dae" scale="0.001 0.001 0.001"/>
      </geometry>
      <material name="dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://ros_biped_description/meshes/collision/left_hip_yaw_link.stl"/>
      </geometry>
    </collision>
  </link>
  <gazebo reference="left_hip_yaw_link">
    <material>Gazebo/DarkGrey</material>
    <mu1>0.9</mu1>
    <mu2>0.9</mu2>
  </gazebo>
  <link name="left_hip_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.9"/>
      <inertia ixx="0.002" ixy="0.0" ixz="0.0" iyy="0.002" iyz="0.0" izz="0.002"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://ros_biped_description/meshes/visual/left_hip_roll_link.dae" scale="0.001 0.001 0.001"/>
      </geometry>
      <material name="dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://ros_biped_description/meshes/collision/left_hip_roll_link.stl"/>
      </geometry>
    </collision>
  </link>
  <gazebo reference="left_hip_roll_link">
    <material>Gazebo/DarkGrey</material>
    <mu1>0.9</mu1>
    <mu2>0.9</mu2>
  </gazebo>
  <link name="left_thigh_link">
    <inertial>
      <origin xyz="0.01 0 -0.15" rpy="0 0 0"/>
      <mass value="3.2"/>
      <inertia ixx="0.03" ixy="0.0" ixz="0.0" iyy="0.03" iyz="0.0" izz="0.004"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://ros_biped_description/meshes/visual/left_thigh_link.dae" scale="0.001 0.001 0.001"/>
      </geometry>
      <material name="dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://ros_biped_description/meshes/collision/left_thigh_link.stl"/>
      </geometry>
    </collision>
  </link>
  <gazebo reference="left_thigh_link">
    <material>Gazebo/DarkGrey</material>
    <mu1>0.9</mu1>
    <mu2>0.9</mu2>
  </gazebo>
  <link name="left_shin_link">
    <inertial>
      <origin xyz="0 0 -0.14" rpy="0 0 0"/>
      <mass value="2.1"/>
      <inertia ixx="0.02" ixy="0.0" ixz="0.0" iyy="0.02" iyz="0.0" izz="0.003"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://ros_biped_description/meshes/visual/left_shin_link.dae" scale="0.001 0.001 0.001"/>
      </geometry>
      <material name="dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://ros_biped_description/meshes/collision/left_shin_link.stl"/>
      </geometry>
    </collision>
  </link>
  <gazebo reference="left_shin_link">
    <material>Gazebo/DarkGrey</material>
    <mu1>0.9</mu1>
    <mu2>0.9</mu2>
  </gazebo>
  <link name="left_ankle_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0005" ixy="0.0" ixz="0.0" iyy="0.0005" iyz="0.0" izz="0.0005"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://ros_biped_description/meshes/visual/left_ankle_link.dae" scale="0.001 0.001 0.001"/>
      </geometry>
      <material name="dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://ros_biped_description/meshes/collision/left_ankle_link.stl"/>
      </geometry>
    </collision>
  </link>
  <gazebo reference="left_ankle_link">
    <material>Gazebo/DarkGrey</material>
    <mu1>0.9</mu1>
    <mu2>0.9</mu2>
  </gazebo>
  <link name="left_foot_link">
    <inertial>
      <origin xyz="0.02 0 -0.04" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.001" ixy="0.0" ixz="0.0" iyy="0.004" iyz="0.0" izz="0.004"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://ros_biped_description/meshes/visual/left_foot_link.dae" scale="0.001 0.001 0.001"/>
      </geometry>
      <material name="dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://ros_biped_description/meshes/collision/left_foot_link.stl"/>
      </geometry>
    </collision>
  </link>
  <gazebo reference="left_foot_link">
    <material>Gazebo/DarkGrey</material>
    <mu1>0.9</mu1>
    <mu2>0.9</mu2>
  </gazebo>
  <link name="left_toe_link">
    <inertial>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.0001" ixy="0.0" ixz="0.0" iyy="0.0001" iyz="0.0" izz="0.0001"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://ros_biped_description/meshes/visual/left_toe_link.dae" scale="0.001 0.001 0.001"/>
      </geometry>
      <material name="dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://ros_biped_description/meshes/collision/left_toe_link.stl"/>
      </geometry>
    </collision>
  </link>
  <gazebo reference="left_toe_link">
    <material>Gazebo/DarkGrey</material>
    <mu1>0.9</mu1>
    <mu2>0.9</mu2>
  </gazebo>
  <link name="left_sole"/>
  <link name="left_toe_tip"/>
  <link name="left_foot_contact_sensor"/>
  <joint name="left_hip_yaw_joint" type="revolute">
    <origin xyz="0 0.08 -0.05" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="left_hip_yaw_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" effort="120" velocity="6.0"/>
    <dynamics damping="0.1" friction="0.02"/>
    <safety_controller soft_lower_limit="-0.79" soft_upper_limit="0.79" k_position="100" k_velocity="10"/>
  </joint>
  <transmission name="left_hip_yaw_joint_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="left_hip_yaw_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="left_hip_yaw_joint_motor">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      <mechanicalReduction>100</mechanicalReduction>
    </actuator>
  </transmission>
  <joint name="left_hip_roll_joint" type="revolute">
    <origin xyz="0 0 -0.04" rpy="0 0 1.5707963267948966"/>
    <parent link="left_hip_yaw_link"/>
    <child link="left_hip_roll_link"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.6" upper="0.6" effort="120" velocity="6.0"/>
    <dynamics damping="0.1" friction="0.02"/>
    <safety_controller soft_lower_limit="-0.59" soft_upper_limit="0.59" k_position="100" k_velocity="10"/>
  </joint>
  <transmission name="left_hip_roll_joint_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="left_hip_roll_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="left_hip_roll_joint_motor">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      <mechanicalReduction>100</mechanicalReduction>
    </actuator>
  </transmission>
  <joint name="left_hip_pitch_joint" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 -1.5707963267948966"/>
    <parent link="left_hip_roll_link"/>
    <child link="left_thigh_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="0.8" effort="120" velocity="6.0"/>
    <dynamics damping="0.1" friction="0.02"/>
    <safety_controller soft_lower_limit="-1.99" soft_upper_limit="0.79" k_position="100" k_velocity="10"/>
  </joint>
  <transmission name="left_hip_pitch_joint_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="left_hip_pitch_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="left_hip_pitch_joint_motor">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      <mechanicalReduction>100</mechanicalReduction>
    </actuator>
  </transmission>
  <joint name="left_knee_joint" type="revolute">
    <origin xyz="0.015 0 -0.3" rpy="0 0 0"/>
    <parent link="left_thigh_link"/>
    <child link="left_shin_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.4" effort="120" velocity="6.0"/>
    <dynamics damping="0.1" friction="0.02"/>
    <safety_controller soft_lower_limit="0.01" soft_upper_limit="2.39" k_position="100" k_velocity="10"/>
  </joint>
  <transmission name="left_knee_joint_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="left_knee_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="left_knee_joint_motor">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      <mechanicalReduction>100</mechanicalReduction>
    </actuator>
  </transmission>
  <joint name="left_ankle_pitch_joint" type="revolute">
    <origin xyz="-0.015 0 -0.29" rpy="0 0 0"/>
    <parent link="left_shin_link"/>
    <child link="left_ankle_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.3" upper="1.0" effort="120" velocity="6.0"/>
    <dynamics damping="0.1" friction="0.02"/>
    <safety_controller soft_lower_limit="-1.29" soft_upper_limit="0.99" k_position="100" k_velocity="10"/>
  </joint>
  <transmission name="left_ankle_pitch_joint_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="left_ankle_pitch_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="left_ankle_pitch_joint_motor">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      <mechanicalReduction>100</mechanicalReduction>
    </actuator>
  </transmission>
  <joint name="left_ankle_roll_joint" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="left_ankle_link"/>
    <child link="left_foot_link"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="120" velocity="6.0"/>
    <dynamics damping="0.1" friction="0.02"/>
    <safety_controller soft_lower_limit="-0.59" soft_upper_limit="0.59" k_position="100" k_velocity="10"/>
  </joint>
  <transmission name="left_ankle_roll_joint_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="left_ankle_roll_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="left_ankle_roll_joint_motor">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      <mechanicalReduction>100</mechanicalReduction>
    </actuator>
  </transmission>
  <joint name="left_sole_joint" type="fixed">
    <origin xyz="0.02 0 -0.07" rpy="0 0 0"/>
    <parent link="left_foot_link"/>
    <child link="left_sole"/>
  </joint>
  <joint name="left_toe_joint" type="revolute">
    <origin xyz="0.1 0 -0.06" rpy="0 0 0"/>
    <parent link="left_foot_link"/>
    <child link="left_toe_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="0.5" effort="120" velocity="6.0"/>
    <dynamics damping="0.1" friction="0.02"/>
    <safety_controller soft_lower_limit="-0.49" soft_upper_limit="0.49" k_position="100" k_velocity="10"/>
  </joint>
  <transmission name="left_toe_joint_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="left_toe_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="left_toe_joint_motor">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      <mechanicalReduction>100</mechanicalReduction>
    </actuator>
  </transmission>
  <joint name="left_toe_tip_joint" type="fixed">
    <origin xyz="0.03 0 -0.01" rpy="0 0 0"/>
    <parent link="left_toe_link"/>
    <child link="left_toe_tip"/>
  </joint>
  <joint name="left_foot_contact_sensor_joint" type="fixed">
    <origin xyz="0.02 0 -0.07" rpy="0 0 0"/>
    <parent link="left_foot_link"/>
    <child link="left_foot_contact_sensor"/>
  </joint>
  <link name="right_hip_yaw_link">
    <inertial>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.001" ixy="0.0" ixz="0.0" iyy="0.001" iyz="0.0" izz="0.001"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://ros_biped_description/meshes/visual/right_hip_yaw_link.dae" scale="0.001 0.001 0.001"/>
      </geometry>
      <material name="dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://ros_biped_description/meshes/collision/right_hip_yaw_link.stl"/>
      </geometry>
    </collision>
  </link>
  <gazebo reference="right_hip_yaw_link">
    <material>Gazebo/DarkGrey</material>
    <mu1>0.9</mu1>
    <mu2>0.9</mu2>
  </gazebo>
  <link name="right_hip_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.9"/>
      <inertia ixx="0.002" ixy="0.0" ixz="0.0" iyy="0.002" iyz="0.0" izz="0.002"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://ros_biped_description/meshes/visual/right_hip_roll_link.dae" scale="0.001 0.001 0.001"/>
      </geometry>
      <material name="dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://ros_biped_description/meshes/collision/right_hip_roll_link.stl"/>
      </geometry>
    </collision>
  </link>
  <gazebo reference="right_hip_roll_link">
    <material>Gazebo/DarkGrey</material>
    <mu1>0.9</mu1>
    <mu2>0.9</mu2>
  </gazebo>
  <link name="right_thigh_link">
    <inertial>
      <origin xyz="0.01 0 -0.15" rpy="0 0 0"/>
      <mass value="3.2"/>
      <inertia ixx="0.03" ixy="0.0" ixz="0.0" iyy="0.03" iyz="0.0" izz="0.004"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://ros_biped_description/meshes/visual/right_thigh_link.dae" scale="0.001 0.001 0.001"/>
      </geometry>
      <material name="dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://ros_biped_description/meshes/collision/right_thigh_link.stl"/>
      </geometry>
    </collision>
  </link>
  <gazebo reference="right_thigh_link">
    <material>Gazebo/DarkGrey</material>
    <mu1>0.9</mu1>
    <mu2>0.9</mu2>
  </gazebo>
  <link name="right_shin_link">
    <inertial>
      <origin xyz="0 0 -0.14" rpy="0 0 0"/>
      <mass value="2.1"/>
      <inertia ixx="0.02" ixy="0.0" ixz="0.0" iyy="0.02" iyz="0.0" izz="0.003"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://ros_biped_description/meshes/visual/right_shin_link.dae" scale="0.001 0.001 0.001"/>
      </geometry>
      <material name="dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://ros_biped_description/meshes/collision/right_shin_link.stl"/>
      </geometry>
    </collision>
  </link>
  <gazebo reference="right_shin_link">
    <material>Gazebo/DarkGrey</material>
    <mu1>0.9</mu1>
    <mu2>0.9</mu2>
  </gazebo>
  <link name="right_ankle_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0005" ixy="0.0" ixz="0.0" iyy="0.0005" iyz="0.0" izz="0.0005"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://ros_biped_description/meshes/visual/right_ankle_link.dae" scale="0.001 0.001 0.001"/>
      </geometry>
      <material name="dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://ros_biped_description/meshes/collision/right_ankle_link.stl"/>
      </geometry>
    </collision>
  </link>
  <gazebo reference="right_ankle_link">
    <material>Gazebo/DarkGrey</material>
    <mu1>0.9</mu1>
    <mu2>0.9</mu2>
  </gazebo>
  <link name="right_foot_link">
    <inertial>
      <origin xyz="0.02 0 -0.04" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.001" ixy="0.0" ixz="0.0" iyy="0.004" iyz="0.0" izz="0.004"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://ros_biped_description/meshes/visual/right_foot_link.dae" scale="0.001 0.001 0.001"/>
      </geometry>
      <material name="dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://ros_biped_description/meshes/collision/right_foot_link.stl"/>
      </geometry>
    </collision>
  </link>
  <gazebo reference="right_foot_link">
    <material>Gazebo/DarkGrey</material>
    <mu1>0.9</mu1>
    <mu2>0.9</mu2>
  </gazebo>
  <link name="right_toe_link">
    <inertial>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.0001" ixy="0.0" ixz="0.0" iyy="0.0001" iyz="0.0" izz="0.0001"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://ros_biped_description/meshes/visual/right_toe_link.dae" scale="0.001 0.001 0.001"/>
      </geometry>
      <material name="dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://ros_biped_description/meshes/collision/right_toe_link.stl"/>
      </geometry>
    </collision>
  </link>
  <gazebo reference="right_toe_link">
    <material>Gazebo/DarkGrey</material>
    <mu1>0.9</mu1>
    <mu2>0.9</mu2>
  </gazebo>
  <link name="right_sole"/>
  <link name="right_toe_tip"/>
  <link name="right_foot_contact_sensor"/>
  <joint name="right_hip_yaw_joint" type="revolute">
    <origin xyz="0 -0.08 -0.05" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="right_hip_yaw_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" effort="120" velocity="6.0"/>
    <dynamics damping="0.1" friction="0.02"/>
    <safety_controller soft_lower_limit="-0.79" soft_upper_limit="0.79" k_position="100" k_velocity="10"/>
  </joint>
  <transmission name="right_hip_yaw_joint_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="right_hip_yaw_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="right_hip_yaw_joint_motor">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      <mechanicalReduction>100</mechanicalReduction>
    </actuator>
  </transmission>
  <joint name="right_hip_roll_joint" type="revolute">
    <origin xyz="0 0 -0.04" rpy="0 0 1.5707963267948966"/>
    <parent link="right_hip_yaw_link"/>
    <child link="right_hip_roll_link"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.6" upper="0.6" effort="120" velocity="6.0"/>
    <dynamics damping="0.1" friction="0.02"/>
    <safety_controller soft_lower_limit="-0.59" soft_upper_limit="0.59" k_position="100" k_velocity="10"/>
  </joint>
  <transmission name="right_hip_roll_joint_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="right_hip_roll_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="right_hip_roll_joint_motor">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      <mechanicalReduction>100</mechanicalReduction>
    </actuator>
  </transmission>
  <joint name="right_hip_pitch_joint" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 -1.5707963267948966"/>
    <parent link="right_hip_roll_link"/>
    <child link="right_thigh_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="0.8" effort="120" velocity="6.0"/>
    <dynamics damping="0.1" friction="0.02"/>
    <safety_controller soft_lower_limit="-1.99" soft_upper_limit="0.79" k_position="100" k_velocity="10"/>
  </joint>
  <transmission name="right_hip_pitch_joint_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="right_hip_pitch_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="right_hip_pitch_joint_motor">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      <mechanicalReduction>100</mechanicalReduction>
    </actuator>
  </transmission>
  <joint name="right_knee_joint" type="revolute">
    <origin xyz="0.015 0 -0.3" rpy="0 0 0"/>
    <parent link="right_thigh_link"/>
    <child link="right_shin_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.4" effort="120" velocity="6.0"/>
    <dynamics damping="0.1" friction="0.02"/>
    <safety_controller soft_lower_limit="0.01" soft_upper_limit="2.39" k_position="100" k_velocity="10"/>
  </joint>
  <transmission name="right_knee_joint_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="right_knee_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="right_knee_joint_motor">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      <mechanicalReduction>100</mechanicalReduction>
    </actuator>
  </transmission>
  <joint name="right_ankle_pitch_joint" type="revolute">
    <origin xyz="-0.015 0 -0.29" rpy="0 0 0"/>
    <parent link="right_shin_link"/>
    <child link="right_ankle_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.3" upper="1.0" effort="120" velocity="6.0"/>
    <dynamics damping="0.1" friction="0.02"/>
    <safety_controller soft_lower_limit="-1.29" soft_upper_limit="0.99" k_position="100" k_velocity="10"/>
  </joint>
  <transmission name="right_ankle_pitch_joint_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="right_ankle_pitch_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="right_ankle_pitch_joint_motor">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      <mechanicalReduction>100</mechanicalReduction>
    </actuator>
  </transmission>
  <joint name="right_ankle_roll_joint" type="revolute">
    <origin xyz="0 0 -0.02" rpy="0 0 0"/>
    <parent link="right_ankle_link"/>
    <child link="right_foot_link"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="120" velocity="6.0"/>
    <dynamics damping="0.1" friction="0.02"/>
    <safety_controller soft_lower_limit="-0.59" soft_upper_limit="0.59" k_position="100" k_velocity="10"/>
  </joint>
  <transmission name="right_ankle_roll_joint_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="right_ankle_roll_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="right_ankle_roll_joint_motor">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      <mechanicalReduction>100</mechanicalReduction>
    </actuator>
  </transmission>
  <joint name="right_sole_joint" type="fixed">
    <origin xyz="0.02 0 -0.05" rpy="0 0 0"/>
    <parent link="right_foot_link"/>
    <child link="right_sole"/>
  </joint>
  <joint name="right_toe_joint" type="revolute">
    <origin xyz="0.1 0 -0.06" rpy="0 0 0"/>
    <parent link="right_foot_link"/>
    <child link="right_toe_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="0.5" effort="120" velocity="6.0"/>
    <dynamics damping="0.1" friction="0.02"/>
    <safety_controller soft_lower_limit="-0.49" soft_upper_limit="0.49" k_position="100" k_velocity="10"/>
  </joint>
  <transmission name="right_toe_joint_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="right_toe_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="right_toe_joint_motor">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      <mechanicalReduction>100</mechanicalReduction>
    </actuator>
  </transmission>
  <joint name="right_toe_tip_joint" type="fixed">
    <origin xyz="0.03 0 -0.01" rpy="0 0 0"/>
    <parent link="right_toe_link"/>
    <child link="right_toe_tip"/>
  </joint>
  <joint name="right_foot_contact_sensor_joint" type="fixed">
    <origin xyz="0.02 0 -0.07" rpy="0 0 0"/>
    <parent link="right_foot_link"/>
    <child link="right_foot_contact_sensor"/>
  </joint>
  <gazebo>
    <plugin name="gazebo_ros_control" filename="libgazebo_ros_control.so">
      <robotNamespace>/ros_biped</robotNamespace>
      <robotSimType>gazebo_ros_control/DefaultRobotHWSim</robotSimType>
    </plugin>
  </gazebo>
  <gazebo reference="imu_link">
    <sensor name="imu_sensor" type="imu">
      <always_on>true</always_on>
      <update_rate>200</update_rate>
      <plugin name="imu_plugin" filename="libgazebo_ros_imu_sensor.so">
        <topicName>imu</topicName>
        <frameName>imu_link</frameName>
      </plugin>
    </sensor>
  </gazebo>
  <ros2_control name="RosBipedSystem" type="system">
    <hardware>
      <plugin>ros_biped_hardware/RosBipedSystem</plugin>
      <param name="port">/dev/ttyUSB0</param>
    </hardware>
    <joint name="left_knee_joint">
      <command_interface name="effort">
        <param name="min">-120</param>
        <param name="max">120</param>
      </command_interface>
      <state_interface name="position"/>
      <state_interface name="velocity"/>
    </joint>
  </ros2_control>
</robot>
