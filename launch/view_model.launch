<launch>
  <!-- The robot model alone: robot_state_publisher with the Panda + Robotiq 2F-85 URDF at
       Franka's ready pose, and RViz. -->
  <arg name="rviz" default="true" doc="open RViz with rviz/model.rviz"/>
  <arg name="gui" default="false" doc="sliders for the joints (joint_state_publisher_gui, if installed)"/>

  <param name="robot_description" textfile="$(find hri_assembly_task)/robots/panda_robotiq.urdf"/>

  <node unless="$(arg gui)" pkg="joint_state_publisher" type="joint_state_publisher" name="joint_state_publisher">
    <rosparam param="zeros">
      {panda_joint1: 0.0, panda_joint2: -0.7853981633974483, panda_joint3: 0.0, panda_joint4: -2.356194490192345,
       panda_joint5: 0.0, panda_joint6: 1.5707963267948966, panda_joint7: 0.7853981633974483,
       robotiq_left_finger_joint: 0.0425}
    </rosparam>
  </node>
  <node if="$(arg gui)" pkg="joint_state_publisher_gui" type="joint_state_publisher_gui" name="joint_state_publisher_gui"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find hri_assembly_task)/rviz/model.rviz"/>
</launch>
