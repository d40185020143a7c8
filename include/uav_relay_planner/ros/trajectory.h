// A RelayPlan as a flight stack takes it: nav_msgs/Path on replay.h's mission clock, and the flight
// reference (flight/reference.h) sampled at the profile's setpoint_rate_hz as
// trajectory_msgs/MultiDOFJointTrajectory, in the message's own convention and in MAVROS's.
//
// The clocks. A plan's header.stamp is its mission start (PlanRequest.mission_start), and the
// flight clock of its reference is the mission clock: flight time t is ROS time header.stamp + t
// (t = 0 at the reference's first knot, the fixed start, where the replay starts too). A replan keeps
// the running plan's stamp and publishes the whole mission; its reference equals the running one's
// on [0, valid_from_s] (valid_from_s is the last kept slot's waypoint time, K slot_s; the B-spline's
// segments up to there only use the kept waypoints), so switching at valid_from_s is continuous in
// position and velocity.
#pragma once

#include <nav_msgs/Path.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>

#include <cstddef>
#include <string>
#include <vector>

#include "uav_relay_planner/RelayPlan.h"
#include "uav_relay_planner/flight/reference.h"
#include "uav_relay_planner/model/scenario.h"

namespace uav_relay_planner {
namespace ros_bridge {

// One pose per waypoint, stamped plan stamp + its mission time, oriented along the motion.
nav_msgs::Path to_path_msg(const RelayPlan& plan);

// A plan's reference and its samples, built once per published plan.
struct SampledPlan {
  RelayPlan plan;
  Scenario scenario;                     // scenario_from_msg(plan): the vehicle profile with it
  FlightReference reference;
  std::vector<ReferenceSample> samples;  // t = 0 .. duration at setpoint_rate_hz (the end included)
  std::size_t first = 0;                 // the first sample at or after valid_from_s (0 for a fresh plan)
  double period_s() const { return 1.0 / scenario.vehicle.setpoint_rate_hz; }
};
// Throws InputError (reference_from_msg's) for a plan that has no reference.
SampledPlan sample_plan(const RelayPlan& plan);

// ~trajectory: the samples from `first` on (a replan starts at its splice, never at the old point
// 0), joint "uav": a transform (position, yaw quaternion), a velocity (linear, angular.z = yaw
// rate), an acceleration per point. header.stamp = plan stamp + the first point's flight time (the
// plan's mission start for a fresh plan, the splice for a replan), time_from_start counted from it
// (the message's definition, as RotorS / mav_msgs samplers read it), so point k is due at
// header.stamp + time_from_start: ROS time plan stamp + its flight time. The first sample at or
// after the splice is the splice itself when slot_s is a multiple of the sample period (every
// shipped config).
trajectory_msgs::MultiDOFJointTrajectory to_trajectory_msg(const SampledPlan& sampled, const std::string& joint = "uav");
trajectory_msgs::MultiDOFJointTrajectory to_trajectory_msg(const RelayPlan& plan, const std::string& joint = "uav");

// ~mavros_trajectory: the same points and stamp in MAVROS's setpoint_trajectory convention, where
// time_from_start is the wait before the NEXT point: mavros 1.9.0
// mavros/src/plugins/setpoint_trajectory.cpp, local_cb sends nothing but arms a one-shot timer for
// points[0].time_from_start (l. 135-136), and reference_cb sends point k and re-arms it for
// points[k].time_from_start before moving to k + 1 (l. 196-199). So point k gets
// time_from_start = t(k+1) - t(k); the last one (never waited on) keeps the previous interval. MAVROS
// sends point k at receipt + time_from_start[0] + sum_{i<k} time_from_start[i]: on time when the
// message arrives at header.stamp - time_from_start[0] (mavros_release_time).
trajectory_msgs::MultiDOFJointTrajectory to_mavros_trajectory_msg(const trajectory_msgs::MultiDOFJointTrajectory& trajectory);

// When MAVROS must receive a MAVROS-convention trajectory for its points to go out on time.
ros::Time mavros_release_time(const trajectory_msgs::MultiDOFJointTrajectory& mavros);

// The mission time of each point as MAVROS plays it: header.stamp + the running sum of the
// intervals before it (what MAVROS's timer chain gives from a release at mavros_release_time) [ROS s].
std::vector<ros::Time> mavros_point_times(const trajectory_msgs::MultiDOFJointTrajectory& mavros);

// The points of a MAVROS-convention trajectory from the first one MAVROS can still send on time
// when it receives the message at `now` (due at or after now + its own wait), restamped at that
// point. Empty points when every point is too late.
trajectory_msgs::MultiDOFJointTrajectory mavros_suffix(const trajectory_msgs::MultiDOFJointTrajectory& mavros,
                                                       const ros::Time& now);

}  // namespace ros_bridge
}  // namespace uav_relay_planner
