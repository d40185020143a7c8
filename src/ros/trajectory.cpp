// RelayPlan -> Path, and its flight reference -> MultiDOFJointTrajectory (trajectory.h).
#include "uav_relay_planner/ros/trajectory.h"

#include <cmath>

#include "uav_relay_planner/ros/conversions.h"
#include "uav_relay_planner/ros/replay.h"

namespace uav_relay_planner {
namespace ros_bridge {
namespace {

geometry_msgs::Quaternion yaw_quaternion(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(yaw / 2.0);
  q.w = std::cos(yaw / 2.0);
  return q;
}

// Heading at waypoint i: along the next flight (the last waypoint keeps the previous heading).
std::vector<double> headings(const std::vector<Waypoint>& w) {
  std::vector<double> yaw(w.size(), 0.0);
  double last = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (i + 1 < w.size()) {
      const double dx = w[i + 1].at.x - w[i].at.x, dy = w[i + 1].at.y - w[i].at.y;
      if (std::hypot(dx, dy) > 1e-9) last = std::atan2(dy, dx);
    }
    yaw[i] = last;
  }
  return yaw;
}

ros::Duration seconds(double t) { return ros::Duration(std::isfinite(t) ? t : 0.0); }

}  // namespace

nav_msgs::Path to_path_msg(const RelayPlan& m) {
  nav_msgs::Path path;
  path.header = m.header;
  const std::vector<Waypoint> w = waypoints(m);
  const std::vector<double> yaw = headings(w);
  path.poses.reserve(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) {
    geometry_msgs::PoseStamped ps;
    ps.header.frame_id = m.header.frame_id;
    ps.header.stamp = m.header.stamp + seconds(w[i].t_s);
    ps.pose.position = w[i].at;
    ps.pose.orientation = yaw_quaternion(yaw[i]);
    path.poses.push_back(ps);
  }
  return path;
}

SampledPlan sample_plan(const RelayPlan& plan) {
  SampledPlan s;
  s.plan = plan;
  s.scenario = scenario_from_msg(plan);
  s.reference = reference_from_msg(plan, s.scenario);
  s.samples = sample_reference(s.scenario, s.reference);
  // A replan flies from its splice on; the tolerance absorbs K * slot_s vs k * period rounding.
  const double from_s = plan.valid_from_s - 1e-9;
  while (s.first + 1 < s.samples.size() && s.samples[s.first].t_s < from_s) ++s.first;
  return s;
}

trajectory_msgs::MultiDOFJointTrajectory to_trajectory_msg(const SampledPlan& s, const std::string& joint) {
  trajectory_msgs::MultiDOFJointTrajectory out;
  out.header = s.plan.header;
  out.joint_names.push_back(joint);
  if (s.samples.empty()) return out;
  const double t0_s = s.samples[s.first].t_s;
  out.header.stamp = s.plan.header.stamp + seconds(t0_s);
  out.points.reserve(s.samples.size() - s.first);
  for (std::size_t i = s.first; i < s.samples.size(); ++i) {
    const ReferenceSample& x = s.samples[i];
    trajectory_msgs::MultiDOFJointTrajectoryPoint pt;
    geometry_msgs::Transform tf;
    tf.translation.x = x.position_m.x();
    tf.translation.y = x.position_m.y();
    tf.translation.z = x.position_m.z();
    tf.rotation = yaw_quaternion(x.yaw_rad);
    pt.transforms.push_back(tf);
    geometry_msgs::Twist v;
    v.linear.x = x.velocity_mps.x();
    v.linear.y = x.velocity_mps.y();
    v.linear.z = x.velocity_mps.z();
    v.angular.z = x.yaw_rate_radps;
    pt.velocities.push_back(v);
    geometry_msgs::Twist a;
    a.linear.x = x.accel_mps2.x();
    a.linear.y = x.accel_mps2.y();
    a.linear.z = x.accel_mps2.z();
    pt.accelerations.push_back(a);
    pt.time_from_start = seconds(x.t_s - t0_s);
    out.points.push_back(pt);
  }
  return out;
}

trajectory_msgs::MultiDOFJointTrajectory to_trajectory_msg(const RelayPlan& plan, const std::string& joint) {
  return to_trajectory_msg(sample_plan(plan), joint);
}

trajectory_msgs::MultiDOFJointTrajectory to_mavros_trajectory_msg(const trajectory_msgs::MultiDOFJointTrajectory& in) {
  trajectory_msgs::MultiDOFJointTrajectory out = in;
  const std::size_t n = out.points.size();
  for (std::size_t k = 0; k + 1 < n; ++k)
    out.points[k].time_from_start = in.points[k + 1].time_from_start - in.points[k].time_from_start;
  // The last interval is never waited on; keeping the previous one avoids a zero-period timer.
  if (n >= 2) out.points[n - 1].time_from_start = out.points[n - 2].time_from_start;
  return out;
}

ros::Time mavros_release_time(const trajectory_msgs::MultiDOFJointTrajectory& m) {
  return m.points.empty() ? m.header.stamp : m.header.stamp - m.points.front().time_from_start;
}

std::vector<ros::Time> mavros_point_times(const trajectory_msgs::MultiDOFJointTrajectory& m) {
  std::vector<ros::Time> t;
  t.reserve(m.points.size());
  ros::Time at = m.header.stamp;
  for (const auto& pt : m.points) {
    t.push_back(at);
    at += pt.time_from_start;
  }
  return t;
}

trajectory_msgs::MultiDOFJointTrajectory mavros_suffix(const trajectory_msgs::MultiDOFJointTrajectory& m,
                                                       const ros::Time& now) {
  const std::vector<ros::Time> due = mavros_point_times(m);
  std::size_t j = 0;
  while (j < due.size() && due[j] - m.points[j].time_from_start < now) ++j;
  trajectory_msgs::MultiDOFJointTrajectory out;
  out.header = m.header;
  out.joint_names = m.joint_names;
  if (j < due.size()) out.header.stamp = due[j];
  out.points.assign(m.points.begin() + static_cast<std::ptrdiff_t>(j), m.points.end());
  return out;
}

}  // namespace ros_bridge
}  // namespace uav_relay_planner
