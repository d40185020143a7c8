// A RelayPlan as a flight stack takes it: nav_msgs/Path and trajectory_msgs/MultiDOFJointTrajectory,
// both on replay.h's mission clock (waypoint k at header.stamp + k * slot_s, the fixed start and end
// included).
#pragma once

#include <nav_msgs/Path.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>

#include <string>

#include "uav_relay_planner/RelayPlan.h"

namespace uav_relay_planner {
namespace ros_bridge {

// One pose per waypoint, stamped plan stamp + its mission time, oriented along the motion.
nav_msgs::Path to_path_msg(const RelayPlan& plan);

// One point per waypoint (joint "uav", the MAVROS setpoint_trajectory convention): the position and
// heading as transforms, velocities by central differences of the waypoints (one-sided at the ends;
// the flight between waypoints is straight at constant speed), time_from_start its mission time.
// Accelerations are left empty: the plan model has none.
trajectory_msgs::MultiDOFJointTrajectory to_trajectory_msg(const RelayPlan& plan, const std::string& joint = "uav");

}  // namespace ros_bridge
}  // namespace uav_relay_planner
