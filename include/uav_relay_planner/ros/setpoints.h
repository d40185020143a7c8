// The setpoint stream for the simplest MAVROS path (setpoint_position/local takes the PoseStamped,
// setpoint_velocity/cmd_vel the TwistStamped), and the timed release of ~mavros_trajectory. Nothing
// here depends on MAVROS.
//
// The stream samples the running plan's flight reference (trajectory.h) on the mission clock,
// flight time t = now - plan stamp: before t = 0 it holds at the start, after the reference's end
// at the end (zero velocity and yaw rate in both holds). A replan (valid_from_s > 0, the running
// plan's stamp) waits until t reaches valid_from_s and then takes over; both references agree up
// to there, so the switch does not jump. Any other plan takes over at once.
#pragma once

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>

#include <memory>
#include <mutex>
#include <optional>

#include "uav_relay_planner/ros/trajectory.h"

namespace uav_relay_planner {
namespace ros_bridge {

struct Setpoint {
  geometry_msgs::PoseStamped pose;    // position and yaw, in the plan's frame, stamped `now`
  geometry_msgs::TwistStamped twist;  // linear velocity (plan frame), angular.z = yaw rate
};

// The running plan and a pending replan; no ROS handles, so it is testable without a master.
class SetpointSource {
 public:
  using Sampled = std::shared_ptr<const SampledPlan>;
  void offer(Sampled plan);
  // The setpoint at ROS time `now` (switching to a pending replan whose splice has come); none
  // before the first plan.
  std::optional<Setpoint> at(const ros::Time& now);
  const Sampled& running() const { return running_; }
  const Sampled& pending() const { return pending_; }

 private:
  Sampled running_, pending_;
};

// The setpoint at flight time t_s of one sampled plan (held outside [0, duration]).
Setpoint setpoint_at(const SampledPlan& plan, double t_s, const ros::Time& stamp);

// ~setpoint/pose, ~setpoint/twist at the running plan's setpoint_rate_hz, and ~mavros_trajectory
// released when MAVROS must receive it (trajectory.h: mavros_release_time; not latched, since a
// late subscriber would play it late). Its own callback queue and thread: solves that hold the
// node's service threads never delay a setpoint.
class SetpointPublisher {
 public:
  explicit SetpointPublisher(const ros::NodeHandle& pnh);
  ~SetpointPublisher();
  // A published plan with its ~trajectory message (to_trajectory_msg(*plan)).
  void offer(SetpointSource::Sampled plan, const trajectory_msgs::MultiDOFJointTrajectory& trajectory);

 private:
  void on_tick(const ros::TimerEvent&);
  void release_mavros(const ros::Time& now);

  ros::CallbackQueue queue_;
  ros::NodeHandle nh_;
  ros::Publisher pose_pub_, twist_pub_, mavros_pub_;
  ros::Timer tick_, release_;
  ros::AsyncSpinner spinner_;
  std::mutex mutex_;  // guards the members below (offer runs on the node's threads)
  SetpointSource source_;
  double period_s_ = 0.0;
  trajectory_msgs::MultiDOFJointTrajectory mavros_;  // the next ~mavros_trajectory, until released
};

}  // namespace ros_bridge
}  // namespace uav_relay_planner
