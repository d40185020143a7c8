<?xml version="1.0"?>
<!-- Demo: the planner, the simulated relay (tf world -> uav, static alice / bob / eve_k) and a
     client that plans the scenario once and prints the result. Headless unless rviz:=true.
       roslaunch uav_relay_planner demo.launch [rviz:=true] [overrides:="['slot_s: 2']"]
                                               [mode:=trajectory] [time_scale:=1] [loop:=true]
                                               [scenario:=FILE.yaml] [no_fly_zones:=true]
     The scenario is config/quadrotor.yaml (the paper's scene, a quadrotor that can fly it);
     no_fly_zones:=true plans config/paper_obstacles.yaml (the paper scenario with three no-fly
     zones across its optimal path). relay_sim flies a simulated vehicle that tracks the plan in
     wind (sim_mode:=replay replays the path exactly): mean wind [wind_x_mps, wind_y_mps] plus
     gusts of gust_mps (a seeded Gauss-Markov process), and the client prints the planned and the
     realized secrecy at the end. The planner hears the vehicle's odometry (/relay_sim/odom). -->
<launch>
  <arg name="no_fly_zones" default="false"/>
  <arg name="scenario" default="$(find uav_relay_planner)/config/paper_obstacles.yaml" if="$(arg no_fly_zones)"/>
  <arg name="scenario" default="$(find uav_relay_planner)/config/quadrotor.yaml" unless="$(arg no_fly_zones)"/>
  <arg name="mode" default="best"/>
  <arg name="free_endpoints" default="false"/>
  <arg name="overrides" default="[]"/>      <!-- the demo request's `key: value` override lines -->
  <!-- mission seconds per ROS second: 1 keeps relay_sim's tf on the clock of the planner's ~path,
       ~trajectory and setpoints (real time, as a vehicle flies them); time_scale:=10 fast-forwards
       relay_sim only (its tf then runs 10x ahead of those stamps; it warns so) -->
  <arg name="time_scale" default="1"/>
  <arg name="rate_hz" default="20"/>
  <arg name="loop" default="false"/>
  <arg name="rviz" default="false"/>
  <!-- the replan demo: at mission time 30 s eve 0 moves this far toward the rest of the path
       (0 = no replan); the replan (mode ao) splices 30 mission seconds ahead -->
  <arg name="move_eve_m" default="300"/>
  <arg name="world_frame" default="map"/>
  <arg name="base_frame" default="base_link"/>
  <arg name="sim_mode" default="vehicle"/>   <!-- vehicle | replay -->
  <arg name="wind_x_mps" default="5"/>
  <arg name="wind_y_mps" default="0"/>
  <arg name="gust_mps" default="2"/>
  <arg name="seed" default="1"/>

  <include file="$(find uav_relay_planner)/launch/planner.launch">
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="free_endpoints" value="$(arg free_endpoints)"/>
    <arg name="world_frame" value="$(arg world_frame)"/>
    <arg name="base_frame" value="$(arg base_frame)"/>
    <arg name="replan_lead_time_s" value="30.0"/>
    <arg name="replan_mode" value="ao"/>
    <arg name="odom_topic" value="/relay_sim/odom" if="$(eval sim_mode == 'vehicle')"/>
  </include>
  <!-- the replanner's clock when it hears no relay state: relay_sim's -->
  <param name="/uav_relay_planner/replan_time_scale" value="$(arg time_scale)" type="double"/>

  <node name="relay_sim" pkg="uav_relay_planner" type="relay_sim_node" output="screen" required="true"
        clear_params="true">
    <remap from="plan" to="/uav_relay_planner/plan"/>
    <param name="world_frame" value="$(arg world_frame)"/>
    <param name="uav_frame" value="$(arg base_frame)"/>
    <param name="time_scale" value="$(arg time_scale)"/>
    <param name="rate_hz" value="$(arg rate_hz)"/>
    <param name="loop" value="$(arg loop)"/>
    <param name="mode" value="$(arg sim_mode)"/>
    <param name="wind_x_mps" value="$(arg wind_x_mps)" type="double"/>
    <param name="wind_y_mps" value="$(arg wind_y_mps)" type="double"/>
    <param name="gust_mps" value="$(arg gust_mps)" type="double"/>
    <param name="seed" value="$(arg seed)" type="int"/>
  </node>

  <node name="demo_client" pkg="uav_relay_planner" type="demo_client" output="screen" required="false"
        clear_params="true">
    <param name="service" value="/uav_relay_planner/plan_relay"/>
    <param name="scenario_param" value="/uav_relay_planner/scenario"/>
    <param name="move_eve_m" value="$(arg move_eve_m)" type="double"/>
    <param name="move_eve_at_s" value="30.0"/>
    <rosparam param="overrides" subst_value="true">$(arg overrides)</rosparam>
  </node>

  <node if="$(arg rviz)" name="rviz" pkg="rviz" type="rviz" args="-d $(find uav_relay_planner)/config/demo.rviz"/>
</launch>
