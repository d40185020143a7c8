// RelayPlan -> Path and MultiDOFJointTrajectory (trajectory.h).
#include "uav_relay_planner/ros/trajectory.h"

#include <cmath>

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

trajectory_msgs::MultiDOFJointTrajectory to_trajectory_msg(const RelayPlan& m, const std::string& joint) {
  trajectory_msgs::MultiDOFJointTrajectory out;
  out.header = m.header;
  out.joint_names.push_back(joint);
  const std::vector<Waypoint> w = waypoints(m);
  const std::vector<double> yaw = headings(w);
  out.points.reserve(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) {
    trajectory_msgs::MultiDOFJointTrajectoryPoint pt;
    geometry_msgs::Transform tf;
    tf.translation.x = w[i].at.x;
    tf.translation.y = w[i].at.y;
    tf.translation.z = w[i].at.z;
    tf.rotation = yaw_quaternion(yaw[i]);
    pt.transforms.push_back(tf);
    geometry_msgs::Twist v;
    if (w.size() >= 2) {
      const std::size_t a = i == 0 ? 0 : i - 1;
      const std::size_t b = i + 1 < w.size() ? i + 1 : i;
      const double dt = w[b].t_s - w[a].t_s;
      if (dt > 0.0) {
        v.linear.x = (w[b].at.x - w[a].at.x) / dt;
        v.linear.y = (w[b].at.y - w[a].at.y) / dt;
        v.linear.z = (w[b].at.z - w[a].at.z) / dt;
      }
    }
    pt.velocities.push_back(v);
    pt.time_from_start = seconds(w[i].t_s);
    out.points.push_back(pt);
  }
  return out;
}

}  // namespace ros_bridge
}  // namespace uav_relay_planner
