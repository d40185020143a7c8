<?xml version="1.0"?>
<!-- The planner alone: service /uav_relay_planner/plan_relay, action /uav_relay_planner/plan_action,
     latched topics /uav_relay_planner/{plan,path,trajectory,markers}, the setpoint stream
     /uav_relay_planner/setpoint/{pose,twist} and /uav_relay_planner/mavros_trajectory.
       roslaunch uav_relay_planner planner.launch [scenario:=FILE.yaml] [mode:=MODE]
                                                  [free_endpoints:=true] [world_frame:=map]
                                                  [base_frame:=base_link]
     modes: best | ao | trajectory | power | static | ferry | joint (default: the arg below)
     The scenario file holds the defaults every request builds on (the keys of config/paper.yaml;
     default config/quadrotor.yaml, whose vehicle block the reference and setpoints follow).
     clear_params: a later launch never inherits the zones or settings of an earlier one. The
     parameter server cannot hold YAML null: leave a key out, or use the string "free" (start, end) /
     "none" (bandwidth_hz); free_endpoints:=true does that for start and end. -->
<launch>
  <!-- a flyable quadrotor on the paper's scene (15 m/s, 4 m/s^2, 1 rad/s); scenario:=.../paper.yaml
       is the paper's own plan (50 m/s, no acceleration limit: about 9.6 g) -->
  <arg name="scenario" default="$(find uav_relay_planner)/config/quadrotor.yaml"/>
  <arg name="mode" default="best"/>
  <arg name="free_endpoints" default="false"/>
  <arg name="world_frame" default="map"/>
  <arg name="base_frame" default="base_link"/>
  <arg name="threads" default="4"/>
  <arg name="max_waiting_requests" default="2"/>
  <!-- plan_relay() calls run at once (solver_slots.h): 2 = two solves on two cores -->
  <arg name="max_concurrent_solves" default="2"/>
  <arg name="output" default="screen"/>
  <!-- the relay's RelayState: the mission time a replan starts from -->
  <arg name="relay_state" default="/relay_sim/state"/>
  <!-- replanning: mission seconds from now to the splice, the mode of a replan ("" = the running
       plan's), and a nav_msgs/Odometry topic for the UAV velocity ("" = from the replayed plan) -->
  <arg name="replan_lead_time_s" default="10.0"/>
  <arg name="replan_mode" default=""/>
  <arg name="odom_topic" default=""/>
  <!-- wall seconds between the starts of replans triggered by ~eves or the closed loop (0 = no limit) -->
  <arg name="replan_min_interval_s" default="0.5"/>

  <node name="uav_relay_planner" pkg="uav_relay_planner" type="planner_node" output="$(arg output)" required="true"
        clear_params="true">
    <remap from="~relay_state" to="$(arg relay_state)"/>
    <param name="replan_lead_time_s" value="$(arg replan_lead_time_s)" type="double"/>
    <param name="replan_mode" value="$(arg replan_mode)" type="str"/>
    <param name="odom_topic" value="$(arg odom_topic)" type="str"/>
    <param name="replan_min_interval_s" value="$(arg replan_min_interval_s)" type="double"/>
    <rosparam command="load" file="$(arg scenario)" ns="scenario"/>
    <param name="scenario/start" value="free" if="$(arg free_endpoints)"/>
    <param name="scenario/end" value="free" if="$(arg free_endpoints)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="world_frame" value="$(arg world_frame)"/>
    <param name="base_frame" value="$(arg base_frame)"/>
    <param name="threads" value="$(arg threads)"/>
    <param name="max_waiting_requests" value="$(arg max_waiting_requests)"/>
    <param name="max_concurrent_solves" value="$(arg max_concurrent_solves)"/>
  </node>
</launch>
