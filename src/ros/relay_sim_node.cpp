// relay_sim_node: a simulated UAV relay that flies the planner's last plan.
//
//   subscribes plan (uav_relay_planner/RelayPlan; remap it to /uav_relay_planner/plan)
//   publishes  ~state (uav_relay_planner/RelayState) at ~rate_hz, tf world -> uav at ~rate_hz,
//              static tf world -> alice, world -> bob, world -> eve_<k> (k = 0..K-1)
//   params     ~world_frame (world), ~uav_frame (uav), ~alice_frame (alice), ~bob_frame (bob),
//              ~eve_frame_prefix (eve_), ~time_scale (10: mission seconds per wall second),
//              ~rate_hz (20), ~loop (false: hold the last position at the end)
//
// A new plan replaces the running one at once: the replay restarts at mission time 0, unless it
// has the running plan's stamp (a replan of the same mission), which keeps the mission clock.
#include <geometry_msgs/TransformStamped.h>
#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <cmath>
#include <exception>
#include <mutex>
#include <string>
#include <vector>

#include "uav_relay_planner/RelayPlan.h"
#include "uav_relay_planner/RelayState.h"
#include "uav_relay_planner/ros/replay.h"

namespace urp = uav_relay_planner;
namespace rb = uav_relay_planner::ros_bridge;

namespace {

struct SimParams {
  std::string world_frame = "world";
  std::string uav_frame = "uav";
  std::string alice_frame = "alice";
  std::string bob_frame = "bob";
  std::string eve_frame_prefix = "eve_";
  double time_scale = 10.0;
  double rate_hz = 20.0;
  bool loop = false;
};

geometry_msgs::TransformStamped transform(const std::string& parent, const std::string& child,
                                          const geometry_msgs::Point& at, const ros::Time& stamp) {
  geometry_msgs::TransformStamped t;
  t.header.frame_id = parent;
  t.header.stamp = stamp;
  t.child_frame_id = child;
  t.transform.translation.x = at.x;
  t.transform.translation.y = at.y;
  t.transform.translation.z = at.z;
  t.transform.rotation.w = 1.0;
  return t;
}

class RelaySim {
 public:
  RelaySim(ros::NodeHandle& nh, ros::NodeHandle& pnh, const SimParams& params) : p_(params) {
    state_pub_ = pnh.advertise<urp::RelayState>("state", 10);
    plan_sub_ = nh.subscribe("plan", 1, &RelaySim::on_plan, this);
    timer_ = nh.createTimer(ros::Duration(1.0 / p_.rate_hz), &RelaySim::on_timer, this);
  }

 private:
  void on_plan(const urp::RelayPlan::ConstPtr& msg) {
    try {
      const std::string problem = rb::replay_problem(*msg);
      if (!problem.empty()) {
        ROS_WARN_STREAM("relay_sim: ignoring a plan: " << problem);
        return;
      }
      const ros::Time now = ros::Time::now();
      {
        std::lock_guard<std::mutex> lock(mutex_);
        // A replan of the running mission (same stamp; its flown slots unchanged) continues the
        // mission clock: the UAV switches to it without a jump. Any other plan starts over.
        const bool same_mission = plan_ && plan_->header.stamp == msg->header.stamp;
        plan_ = msg;
        if (!same_mission) start_ = now;
        finished_logged_ = false;
      }
      // Static frames for the ground nodes (the broadcaster keeps every frame it was given).
      std::vector<geometry_msgs::TransformStamped> frames;
      frames.push_back(transform(p_.world_frame, p_.alice_frame, msg->alice, now));
      frames.push_back(transform(p_.world_frame, p_.bob_frame, msg->bob, now));
      for (std::size_t k = 0; k < msg->eves.size(); ++k) {
        frames.push_back(transform(p_.world_frame, p_.eve_frame_prefix + std::to_string(k), msg->eves[k], now));
      }
      static_broadcaster_.sendTransform(frames);
      ROS_INFO("relay_sim: replaying a plan of %zu slots of %g s (%g s of mission) at %gx%s", msg->positions.size(),
               msg->slot_s, rb::replay_duration(*msg), p_.time_scale, p_.loop ? ", looping" : "");
      tick(now);  // the new plan's first pose right away
    } catch (const std::exception& e) {
      ROS_ERROR_STREAM("relay_sim: " << e.what());
    }
  }

  void on_timer(const ros::TimerEvent&) {
    try {
      tick(ros::Time::now());
    } catch (const std::exception& e) {
      ROS_ERROR_STREAM("relay_sim: " << e.what());
    }
  }

  void tick(const ros::Time& now) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!plan_) return;
    const urp::RelayPlan& plan = *plan_;
    const double duration = rb::replay_duration(plan);
    double t = std::max(0.0, (now - start_).toSec()) * p_.time_scale;
    bool finished = false;
    if (t >= duration) {
      if (p_.loop) {
        t = std::fmod(t, duration);
      } else {
        t = duration;
        finished = true;
      }
    }
    const geometry_msgs::Point q = rb::position_at(plan, t);
    broadcaster_.sendTransform(transform(p_.world_frame, p_.uav_frame, q, now));

    urp::RelayState s;
    s.header.stamp = now;
    s.header.frame_id = p_.world_frame;
    s.plan_stamp = plan.header.stamp;
    s.slots = static_cast<int>(plan.positions.size());
    s.slot = rb::slot_at(plan, t);
    s.t_s = t;
    s.time_scale = p_.time_scale;
    s.finished = finished;
    s.position = q;
    const std::size_t n = static_cast<std::size_t>(s.slot);
    s.source_power_w = plan.source_power_w[n];
    s.relay_power_w = plan.relay_power_w[n];
    auto at = [n](const std::vector<double>& v) { return n < v.size() ? v[n] : 0.0; };
    s.rate_relay = at(plan.rate_relay);
    s.rate_bob = at(plan.rate_bob);
    s.rate_eve = at(plan.rate_eve);
    s.secrecy_rate_bps_hz = s.rate_bob - s.rate_eve;
    state_pub_.publish(s);
    if (finished && !finished_logged_) {
      finished_logged_ = true;
      ROS_INFO("relay_sim: replay finished after %g s of mission; holding the last position", duration);
    }
  }

  const SimParams p_;
  std::mutex mutex_;
  urp::RelayPlan::ConstPtr plan_;
  ros::Time start_;
  bool finished_logged_ = false;
  ros::Publisher state_pub_;
  ros::Subscriber plan_sub_;
  ros::Timer timer_;
  tf2_ros::TransformBroadcaster broadcaster_;
  tf2_ros::StaticTransformBroadcaster static_broadcaster_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "relay_sim");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  SimParams p;
  pnh.param("world_frame", p.world_frame, p.world_frame);
  pnh.param("uav_frame", p.uav_frame, p.uav_frame);
  pnh.param("alice_frame", p.alice_frame, p.alice_frame);
  pnh.param("bob_frame", p.bob_frame, p.bob_frame);
  pnh.param("eve_frame_prefix", p.eve_frame_prefix, p.eve_frame_prefix);
  pnh.param("time_scale", p.time_scale, p.time_scale);
  pnh.param("rate_hz", p.rate_hz, p.rate_hz);
  pnh.param("loop", p.loop, p.loop);
  if (!(std::isfinite(p.time_scale) && p.time_scale > 0.0) || !(std::isfinite(p.rate_hz) && p.rate_hz > 0.0 && p.rate_hz <= 1000.0)) {
    ROS_FATAL("relay_sim: ~time_scale must be > 0 and ~rate_hz in (0, 1000] (got %g, %g)", p.time_scale, p.rate_hz);
    return 1;
  }
  for (const std::string* f : {&p.world_frame, &p.uav_frame, &p.alice_frame, &p.bob_frame}) {
    if (f->empty()) {
      ROS_FATAL("relay_sim: frame names must not be empty");
      return 1;
    }
  }
  try {
    RelaySim sim(nh, pnh, p);
    ROS_INFO("relay_sim: waiting for a plan on %s (tf %s -> %s at %g Hz, time scale %g)",
             nh.resolveName("plan").c_str(), p.world_frame.c_str(), p.uav_frame.c_str(), p.rate_hz, p.time_scale);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM("relay_sim: " << e.what());
    return 1;
  }
  return 0;
}
