<?xml version="1.0"?>
<package format="2">
  <name>uav_relay_planner</name>
  <version>0.1.0</version>
  <description>
    Secure UAV relay planner: joint power and trajectory design for physical-layer secrecy in a
    UAV-aided mobile relaying system (Wang, Chen, Li), generalised to several eavesdroppers.
    A ROS-free core library (Eigen, Ipopt, OMPL, yaml-cpp), a command-line planner, ROS nodes
    (planner service and action, a simulated relay on tf2), launch files and tests.
  </description>

  <maintainer email="dev@uav-relay-planner.org">uav_relay_planner developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <buildtool_depend>pkg-config</buildtool_depend>

  <!-- System dependencies of the core library (rosdep keys). -->
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <depend>coinor-libipopt-dev</depend>
  <depend>ompl</depend>

  <!-- ROS: messages, nodes, launch files. -->
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <depend>roscpp</depend>
  <depend>log4cxx</depend>  <!-- logger_services.cpp: ~get_loggers through log4cxx (rosconsole's backend) -->
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>trajectory_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <exec_depend>roslaunch</exec_depend>
  <!-- demo.launch rviz:=true starts it (scripts/setup does not install it: the demo and tests are headless). -->
  <exec_depend>rviz</exec_depend>
  <!-- relay_sweep (scripts/relay_sweep): the spec is YAML, the figures matplotlib; parallel runs it on many hosts. -->
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>

  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>rosservice</test_depend>
  <test_depend>python3-yaml</test_depend>
</package>
