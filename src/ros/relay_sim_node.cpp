// relay_sim_node: a simulated UAV relay that flies the planner's latest plan (README "relay_sim").
//
//   subscribes plan (uav_relay_planner/RelayPlan; remap it to /uav_relay_planner/plan)
//   publishes  ~state (uav_relay_planner/RelayState) at ~rate_hz; tf map -> base_link at ~rate_hz
//              with the heading of motion; tf map -> eve_<k> at ~rate_hz (so the frames of eves a
//              newer plan no longer has time out of every tf buffer); /tf_static map -> alice, bob
//              (replaced, not accumulated, with each plan)
//   params     ~world_frame (map), ~uav_frame (base_link): REP-105 names, REP-103 ENU axes;
//              ~alice_frame (alice), ~bob_frame (bob), ~eve_frame_prefix (eve_),
//              ~time_scale (10: mission seconds per ROS second), ~rate_hz (20),
//              ~loop (false: hold the last position at the end),
//              ~mode (vehicle: a simulated vehicle tracks the plan's flight reference in wind;
//              replay: the exact replay of the flown path, as a perfect vehicle would),
//              ~wind_x_mps, ~wind_y_mps (0: mean wind), ~gust_mps (0), ~gust_tau_s (2),
//              ~position_noise_m (0), ~seed (1): the vehicle mode's disturbances
//   publishes  ~odom (nav_msgs/Odometry of the vehicle, twist in the body frame) in vehicle mode,
//              so the planner's ~odom_topic closes the loop
//
// The mission clock, plan switching at a splice and the accumulated bits are replay.h's Replay;
// the vehicle, its tf and RelayState's vehicle fields are vehicle_flight.h's (from the *actual*
// position). The vehicle mode does not loop.
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/transform_broadcaster.h>

#include <cmath>
#include <exception>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "uav_relay_planner/RelayPlan.h"
#include "uav_relay_planner/RelayState.h"
#include "uav_relay_planner/ros/logger_services.h"
#include "uav_relay_planner/ros/replay.h"
#include "uav_relay_planner/ros/vehicle_flight.h"

namespace urp = uav_relay_planner;
namespace rb = uav_relay_planner::ros_bridge;

namespace {

struct SimParams {
  std::string world_frame = "map";      // REP-105 world-fixed frame
  std::string uav_frame = "base_link";  // REP-105 body frame of the UAV
  std::string alice_frame = "alice";
  std::string bob_frame = "bob";
  std::string eve_frame_prefix = "eve_";
  double time_scale = 10.0;             // mission seconds per ROS second
  double rate_hz = 20.0;                // state and tf rate
  bool loop = false;                    // start over at the end instead of holding (replay mode)
  std::string mode = "vehicle";         // vehicle | replay
  urp::WindParams wind;                 // the vehicle mode's wind, gusts and position noise
  urp::TrackingParams tracking;         // and its tracking loop (defaults)
};

geometry_msgs::TransformStamped transform(const std::string& parent, const std::string& child,
                                          const geometry_msgs::Point& at, const ros::Time& stamp, double yaw = 0.0) {
  geometry_msgs::TransformStamped t;
  t.header.frame_id = parent;
  t.header.stamp = stamp;
  t.child_frame_id = child;
  t.transform.translation.x = at.x;
  t.transform.translation.y = at.y;
  t.transform.translation.z = at.z;
  t.transform.rotation.z = std::sin(yaw / 2.0);
  t.transform.rotation.w = std::cos(yaw / 2.0);
  return t;
}

class RelaySim {
 public:
  RelaySim(ros::NodeHandle& nh, ros::NodeHandle& pnh, const SimParams& params)
      : p_(params), replay_(params.time_scale, params.loop && params.mode == "replay") {
    if (p_.mode == "vehicle") {
      vehicle_.emplace(p_.tracking, p_.wind);
      odom_pub_ = pnh.advertise<nav_msgs::Odometry>("odom", 10);
    }
    state_pub_ = pnh.advertise<urp::RelayState>("state", 10);
    static_pub_ = nh.advertise<tf2_msgs::TFMessage>("/tf_static", 1, true);
    plan_sub_ = nh.subscribe("plan", 2, &RelaySim::on_plan, this);
    timer_ = nh.createTimer(ros::Duration(1.0 / p_.rate_hz), &RelaySim::on_timer, this);
  }

 private:
  void on_plan(const urp::RelayPlan::ConstPtr& msg) {
    try {
      const ros::Time now = ros::Time::now();
      std::string problem;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        problem = replay_.offer(msg, now);
      }
      if (!problem.empty()) {
        ROS_WARN_STREAM("relay_sim: ignoring a plan: " << problem);
        return;
      }
      if (msg->valid_from_s > 0.0) {
        ROS_INFO("relay_sim: a plan of %zu slots takes over at mission time %g s", msg->positions.size(),
                 msg->valid_from_s);
      } else {
        ROS_INFO("relay_sim: replaying a plan of %zu slots of %g s (%g s of mission) at %gx%s", msg->positions.size(),
                 msg->slot_s, rb::replay_duration(*msg), p_.time_scale, p_.loop ? ", looping" : "");
      }
      tick(now);  // the new plan's pose right away (if it runs already)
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

  // The ground nodes of the running plan on /tf_static: one message holding exactly these frames
  // (the latched message is replaced, so a late subscriber never sees a node of an older plan).
  void publish_static(const urp::RelayPlan& plan, const ros::Time& now) {
    tf2_msgs::TFMessage m;
    m.transforms.push_back(transform(p_.world_frame, p_.alice_frame, plan.alice, now));
    m.transforms.push_back(transform(p_.world_frame, p_.bob_frame, plan.bob, now));
    static_pub_.publish(m);
  }

  void tick(const ros::Time& now) {
    std::lock_guard<std::mutex> lock(mutex_);
    urp::RelayState s;
    rb::Replay::Tick ev;
    if (!replay_.tick(now, s, &ev)) return;
    const urp::RelayPlan& plan = *replay_.current();
    if (ev.clock_reset) ROS_WARN("relay_sim: the clock jumped backwards; the replay restarts at mission time 0 (the same plan "
                               "sent again keeps this restarted clock)");
    s.mode = "replay";
    if (vehicle_) {
      if (ev.clock_reset) vehicle_->reset();
      // The replay's clock, not clamped at the end (the reference lasts a slot longer).
      const double t = ev.clock_reset ? s.t_s : std::max(s.t_s, (now - plan.header.stamp).toSec() * p_.time_scale);
      vehicle_->fly(replay_.current(), t, s);
      publish_odom(s, now);
    }
    if (ev.switched) ROS_INFO("relay_sim: switched to the plan taking over at mission time %g s", s.t_s);
    if (replay_.current() != static_for_) {
      publish_static(plan, now);
      static_for_ = replay_.current();
    }
    std::vector<geometry_msgs::TransformStamped> frames;
    frames.push_back(transform(p_.world_frame, p_.uav_frame, s.position, now, s.heading_rad));
    for (std::size_t k = 0; k < plan.eves.size(); ++k) {
      frames.push_back(transform(p_.world_frame, p_.eve_frame_prefix + std::to_string(k), plan.eves[k], now));
    }
    broadcaster_.sendTransform(frames);
    s.header.frame_id = p_.world_frame;
    state_pub_.publish(s);
    if (s.finished && !finished_logged_) {
      finished_logged_ = true;
      ROS_INFO("relay_sim: replay finished after %g s of mission; holding the last position", s.t_s);
    }
    if (!s.finished) finished_logged_ = false;
  }

  // REP-105: pose in the world frame, twist in the body frame.
  void publish_odom(const urp::RelayState& s, const ros::Time& now) {
    nav_msgs::Odometry o;
    o.header.stamp = now;
    o.header.frame_id = p_.world_frame;
    o.child_frame_id = p_.uav_frame;
    o.pose.pose.position = s.position;
    o.pose.pose.orientation.z = std::sin(s.heading_rad / 2.0);
    o.pose.pose.orientation.w = std::cos(s.heading_rad / 2.0);
    const double c = std::cos(s.heading_rad), sn = std::sin(s.heading_rad);
    o.twist.twist.linear.x = c * s.velocity_mps.x + sn * s.velocity_mps.y;
    o.twist.twist.linear.y = -sn * s.velocity_mps.x + c * s.velocity_mps.y;
    o.twist.twist.linear.z = s.velocity_mps.z;
    odom_pub_.publish(o);
  }

  const SimParams p_;
  std::mutex mutex_;
  rb::Replay replay_;
  std::optional<rb::VehicleFlight> vehicle_;
  urp::RelayPlan::ConstPtr static_for_;
  bool finished_logged_ = false;
  ros::Publisher state_pub_, static_pub_, odom_pub_;
  ros::Subscriber plan_sub_;
  ros::Timer timer_;
  tf2_ros::TransformBroadcaster broadcaster_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "relay_sim");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  // rqt_logger_level must not crash the node (logger_services.h).
  const auto logger_services = uav_relay_planner::ros_bridge::replace_logger_services();
  SimParams p;
  pnh.param("world_frame", p.world_frame, p.world_frame);
  pnh.param("uav_frame", p.uav_frame, p.uav_frame);
  pnh.param("alice_frame", p.alice_frame, p.alice_frame);
  pnh.param("bob_frame", p.bob_frame, p.bob_frame);
  pnh.param("eve_frame_prefix", p.eve_frame_prefix, p.eve_frame_prefix);
  pnh.param("time_scale", p.time_scale, p.time_scale);
  pnh.param("rate_hz", p.rate_hz, p.rate_hz);
  pnh.param("loop", p.loop, p.loop);
  pnh.param("mode", p.mode, p.mode);
  pnh.param("wind_x_mps", p.wind.mean_mps.x(), 0.0);
  pnh.param("wind_y_mps", p.wind.mean_mps.y(), 0.0);
  pnh.param("gust_mps", p.wind.gust_mps, p.wind.gust_mps);
  pnh.param("gust_tau_s", p.wind.gust_tau_s, p.wind.gust_tau_s);
  pnh.param("position_noise_m", p.wind.position_noise_m, p.wind.position_noise_m);
  int seed = static_cast<int>(p.wind.seed);
  pnh.param("seed", seed, seed);
  if (p.mode != "vehicle" && p.mode != "replay") {
    ROS_FATAL("relay_sim: ~mode must be vehicle or replay (got '%s')", p.mode.c_str());
    return 1;
  }
  if (seed < 0) {
    ROS_FATAL("relay_sim: ~seed must be >= 0 (got %d)", seed);
    return 1;
  }
  p.wind.seed = static_cast<std::uint32_t>(seed);
  try {
    urp::validate(p.wind);
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM("relay_sim: ~" << e.what());
    return 1;
  }
  if (!(std::isfinite(p.time_scale) && p.time_scale > 0.0) || !(std::isfinite(p.rate_hz) && p.rate_hz > 0.0 && p.rate_hz <= 1000.0)) {
    ROS_FATAL("relay_sim: ~time_scale must be > 0 and ~rate_hz in (0, 1000] (got %g, %g)", p.time_scale, p.rate_hz);
    return 1;
  }
  for (const std::string* f : {&p.world_frame, &p.uav_frame, &p.alice_frame, &p.bob_frame, &p.eve_frame_prefix}) {
    if (f->empty()) {
      ROS_FATAL("relay_sim: frame names must not be empty");
      return 1;
    }
  }
  try {
    RelaySim sim(nh, pnh, p);
    if (p.time_scale != 1.0)
      ROS_WARN("relay_sim: ~time_scale %g fast-forwards the simulation: tf and ~state run %gx ahead of the "
               "planner's ~path, ~trajectory and setpoint stamps (real time); 1 keeps them on one clock",
               p.time_scale, p.time_scale);
    ROS_INFO("relay_sim: waiting for a plan on %s (tf %s -> %s at %g Hz, time scale %g)",
             nh.resolveName("plan").c_str(), p.world_frame.c_str(), p.uav_frame.c_str(), p.rate_hz, p.time_scale);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM("relay_sim: " << e.what());
    return 1;
  }
  return 0;
}
