<?xml version="1.0"?>
<package format="2">
  <name>uav_relay_planner</name>
  <version>0.1.0</version>
  <description>
    Secure UAV relay planner: joint power and trajectory design for physical-layer secrecy in a
    UAV-aided mobile relaying system (Wang, Chen, Li), generalised to several eavesdroppers.
    A ROS-free core library (Eigen, Ipopt, OMPL, yaml-cpp), a command-line planner and tests.
  </description>

  <maintainer email="dev@uav-relay-planner.org">uav_relay_planner developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <!-- System dependencies of the core library (rosdep keys). -->
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <depend>coinor-libipopt-dev</depend>
  <depend>ompl</depend>

  <!-- ROS dependencies (roscpp, message_generation, tf2, ...) are added with the ROS nodes. -->

  <test_depend>gtest</test_depend>
</package>
