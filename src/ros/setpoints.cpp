// The setpoint stream and the ~mavros_trajectory release (setpoints.h).
#include "uav_relay_planner/ros/setpoints.h"

#include <algorithm>
#include <cmath>

namespace uav_relay_planner {
namespace ros_bridge {

void SetpointSource::offer(Sampled plan) {
  if (!plan) return;
  // A replan (same stamp, valid from its splice) or a segment continuing the running plan (at
  // its own stamp, flight/resume.h) waits for its time; any other plan runs at once.
  const RelayPlan& p = plan->plan;
  const bool replan =
      running_ && ((p.valid_from_s > 0.0 && p.header.stamp == running_->plan.header.stamp) ||
                   (!p.continues.isZero() && p.continues == running_->plan.header.stamp));
  if (replan) {
    pending_ = std::move(plan);  // a newer replan replaces a pending one
  } else {
    running_ = std::move(plan);
    pending_.reset();
  }
}

std::optional<Setpoint> SetpointSource::at(const ros::Time& now) {
  if (pending_ && (now - pending_->plan.header.stamp).toSec() >= pending_->plan.valid_from_s) {
    running_ = std::move(pending_);
    pending_.reset();
  }
  if (!running_) return std::nullopt;
  return setpoint_at(*running_, (now - running_->plan.header.stamp).toSec(), now);
}

Setpoint setpoint_at(const SampledPlan& s, double t_s, const ros::Time& stamp) {
  Setpoint out;
  out.pose.header.frame_id = out.twist.header.frame_id = s.plan.header.frame_id;
  out.pose.header.stamp = out.twist.header.stamp = stamp;
  const double end_s = s.reference.duration_s();
  const bool holding = !(t_s > 0.0 && t_s < end_s);
  const double t = std::clamp(t_s, 0.0, end_s);
  const Vec3 p = s.reference.position(t);
  out.pose.pose.position.x = p.x();
  out.pose.pose.position.y = p.y();
  out.pose.pose.position.z = p.z();
  double yaw = 0.0, yaw_rate = 0.0;
  if (!s.samples.empty()) {
    // Between samples the yaw turns at the sample's rate (continuous, as the reference samples it).
    const std::size_t last = s.samples.size() - 1;
    const std::size_t k = std::min<std::size_t>(last, static_cast<std::size_t>(std::floor(t / s.period_s())));
    const ReferenceSample& x = s.samples[k];
    yaw_rate = holding ? 0.0 : x.yaw_rate_radps;
    yaw = x.yaw_rad + yaw_rate * (t - x.t_s);
  }
  out.pose.pose.orientation.z = std::sin(yaw / 2.0);
  out.pose.pose.orientation.w = std::cos(yaw / 2.0);
  if (!holding) {
    const Vec3 v = s.reference.velocity(t);
    out.twist.twist.linear.x = v.x();
    out.twist.twist.linear.y = v.y();
    out.twist.twist.linear.z = v.z();
  }
  out.twist.twist.angular.z = yaw_rate;
  return out;
}

namespace {
ros::NodeHandle own_queue(const ros::NodeHandle& pnh, ros::CallbackQueue* queue) {
  ros::NodeHandle nh(pnh);
  nh.setCallbackQueue(queue);
  return nh;
}
}  // namespace

SetpointPublisher::SetpointPublisher(const ros::NodeHandle& pnh)
    : nh_(own_queue(pnh, &queue_)),
      pose_pub_(nh_.advertise<geometry_msgs::PoseStamped>("setpoint/pose", 10)),
      twist_pub_(nh_.advertise<geometry_msgs::TwistStamped>("setpoint/twist", 10)),
      mavros_pub_(nh_.advertise<trajectory_msgs::MultiDOFJointTrajectory>("mavros_trajectory", 1)),
      spinner_(1, &queue_) {
  // Stopped until the first plan sets its rate.
  tick_ = nh_.createTimer(ros::Duration(0.02), &SetpointPublisher::on_tick, this, false, false);
  spinner_.start();
}

SetpointPublisher::~SetpointPublisher() {
  spinner_.stop();
  tick_.stop();
  release_.stop();
}

void SetpointPublisher::offer(SetpointSource::Sampled plan, const trajectory_msgs::MultiDOFJointTrajectory& trajectory) {
  if (!plan) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const double period_s = plan->period_s();
  source_.offer(std::move(plan));
  if (period_s != period_s_) {
    period_s_ = period_s;
    tick_.setPeriod(ros::Duration(period_s));
  }
  tick_.start();
  // The first point MAVROS can still play on time, released when it must arrive; a newer plan's
  // release replaces a pending one.
  const ros::Time now = ros::Time::now();
  mavros_ = mavros_suffix(to_mavros_trajectory_msg(trajectory), now);
  release_.stop();
  if (mavros_.points.empty()) return;
  const ros::Duration wait = mavros_release_time(mavros_) - now;
  release_ = nh_.createTimer(std::max(wait, ros::Duration(1e-6)),
                             [this](const ros::TimerEvent&) { release_mavros(ros::Time::now()); }, true);
}

void SetpointPublisher::release_mavros(const ros::Time& now) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (mavros_.points.empty()) return;
  // A timer late by more than half an interval drops what MAVROS could no longer send on time.
  const ros::Duration late = now - mavros_release_time(mavros_);
  const bool on_time = late.toSec() <= 0.5 * mavros_.points.front().time_from_start.toSec();
  const trajectory_msgs::MultiDOFJointTrajectory out = on_time ? mavros_ : mavros_suffix(mavros_, now);
  mavros_.points.clear();
  if (!out.points.empty()) mavros_pub_.publish(out);
}

void SetpointPublisher::on_tick(const ros::TimerEvent&) {
  std::optional<Setpoint> sp;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    sp = source_.at(ros::Time::now());
  }
  if (!sp) return;
  pose_pub_.publish(sp->pose);
  twist_pub_.publish(sp->twist);
}

}  // namespace ros_bridge
}  // namespace uav_relay_planner
