<?xml version="1.0"?>
<!-- The planner alone: service /uav_relay_planner/plan, action /uav_relay_planner/plan_action,
     latched topics /uav_relay_planner/{plan,path,markers}.
       roslaunch uav_relay_planner planner.launch [scenario:=FILE.yaml] [mode:=MODE]
                                                  [free_endpoints:=true] [world_frame:=world]
     modes: best | ao | trajectory | power | static | ferry | joint (default: the arg below)
     The scenario file holds the defaults for every request field left at 0 (the keys of
     config/paper.yaml). The parameter server cannot hold YAML null: leave a key out, or use the
     string "free" (start, end) / "none" (bandwidth_hz); free_endpoints:=true does that for start
     and end. -->
<launch>
  <arg name="scenario" default="$(find uav_relay_planner)/config/paper.yaml"/>
  <arg name="mode" default="best"/>
  <arg name="free_endpoints" default="false"/>
  <arg name="world_frame" default="world"/>
  <arg name="threads" default="4"/>
  <arg name="output" default="screen"/>

  <node name="uav_relay_planner" pkg="uav_relay_planner" type="planner_node" output="$(arg output)" required="true">
    <rosparam command="load" file="$(arg scenario)" ns="scenario"/>
    <param name="scenario/start" value="free" if="$(arg free_endpoints)"/>
    <param name="scenario/end" value="free" if="$(arg free_endpoints)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="world_frame" value="$(arg world_frame)"/>
    <param name="threads" value="$(arg threads)"/>
  </node>
</launch>
