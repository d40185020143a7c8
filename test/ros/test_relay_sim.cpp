// rostest client for relay_sim_node (relay_sim.test): tf world -> uav in replay time, the static
// frames of the ground nodes, RelayState, a new plan replacing the running one (also mid-replay),
// and a planner restart.
#include <geometry_msgs/TransformStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <roscpp/GetLoggers.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "uav_relay_planner/PlanRelay.h"
#include "uav_relay_planner/RelayState.h"
#include "uav_relay_planner/flight/reference.h"
#include "uav_relay_planner/ros/conversions.h"

namespace urp = uav_relay_planner;
namespace rb = uav_relay_planner::ros_bridge;

namespace {

struct States {
  std::mutex mutex;
  std::vector<urp::RelayState> all;
  void add(const urp::RelayState::ConstPtr& s) {
    std::lock_guard<std::mutex> lock(mutex);
    all.push_back(*s);
  }
  // States of the plan stamped `stamp`, received so far.
  std::vector<urp::RelayState> of(const ros::Time& stamp) {
    std::lock_guard<std::mutex> lock(mutex);
    std::vector<urp::RelayState> out;
    for (const auto& s : all) {
      if (s.plan_stamp == stamp) out.push_back(s);
    }
    return out;
  }
};

// Independent of the node's code: the flown path (fixed start, the slots, fixed end), point k at
// k * slot_s, linear between.
std::vector<geometry_msgs::Point> flown(const urp::RelayPlan& p) {
  std::vector<geometry_msgs::Point> w;
  if (p.fixed_start) w.push_back(p.start);
  for (const auto& q : p.positions) w.push_back(q);
  if (p.fixed_end) w.push_back(p.end);
  for (auto& q : w) q.z = p.altitude_m;
  return w;
}

geometry_msgs::Point expected_position(const urp::RelayPlan& p, double t) {
  const std::vector<geometry_msgs::Point> w = flown(p);
  const int n = static_cast<int>(w.size());
  const double u = t / p.slot_s;
  if (u <= 0) return w.front();
  if (u >= n - 1) return w.back();
  const int i = static_cast<int>(u);
  const double f = u - i;
  geometry_msgs::Point q;
  q.x = (1 - f) * w[i].x + f * w[i + 1].x;
  q.y = (1 - f) * w[i].y + f * w[i + 1].y;
  q.z = (1 - f) * w[i].z + f * w[i + 1].z;
  return q;
}

// The direction of the straight flight at t (between waypoints floor(t / slot_s) and the next).
double expected_heading(const urp::RelayPlan& p, double t) {
  const std::vector<geometry_msgs::Point> w = flown(p);
  const int i = std::min(static_cast<int>(w.size()) - 2, std::max(0, static_cast<int>(t / p.slot_s)));
  return std::atan2(w[i + 1].y - w[i].y, w[i + 1].x - w[i].x);
}

double yaw_of(const geometry_msgs::Quaternion& q) { return 2.0 * std::atan2(q.z, q.w); }

double angle_diff(double a, double b) { return std::remainder(a - b, 2.0 * M_PI); }

urp::PlanRelay::Response plan(const std::vector<geometry_msgs::Point>& eves,
                              const std::vector<std::string>& overrides = {"slot_s: 4"}) {
  ros::NodeHandle nh;
  ros::ServiceClient client = nh.serviceClient<urp::PlanRelay>("/uav_relay_planner/plan_relay");
  EXPECT_TRUE(client.waitForExistence(ros::Duration(60.0)));
  urp::PlanRelay srv;
  srv.request.request.alice = rb::to_point(0, 0, 0);
  srv.request.request.bob = rb::to_point(2000, 0, 0);
  srv.request.request.eves = eves;
  srv.request.request.overrides = overrides;  // slot_s 4: N = 25, 104 s of flight: 5.2 s of replay at 20x
  srv.request.request.mode = urp::PlanRequest::MODE_TRAJECTORY;
  EXPECT_TRUE(client.call(srv));
  return srv.response;
}

std::vector<urp::RelayState> wait_for_states(States& states, const ros::Time& stamp, std::size_t count,
                                             double timeout_s) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
  std::vector<urp::RelayState> got;
  while ((got = states.of(stamp)).size() < count && ros::WallTime::now() < deadline) ros::WallDuration(0.01).sleep();
  return got;
}

void expect_static_frame(tf2_ros::Buffer& buffer, const std::string& frame, const geometry_msgs::Point& at) {
  std::string error;
  ASSERT_TRUE(buffer.canTransform("map", frame, ros::Time(0), ros::Duration(5.0), &error)) << frame << ": " << error;
  const geometry_msgs::TransformStamped t = buffer.lookupTransform("map", frame, ros::Time(0));
  EXPECT_DOUBLE_EQ(t.transform.translation.x, at.x) << frame;
  EXPECT_DOUBLE_EQ(t.transform.translation.y, at.y) << frame;
  EXPECT_DOUBLE_EQ(t.transform.translation.z, at.z) << frame;
}

}  // namespace

TEST(RelaySim, TfFollowsThePlanInReplayTime) {
  ros::NodeHandle nh;
  tf2_ros::Buffer buffer(ros::Duration(60.0));
  tf2_ros::TransformListener listener(buffer);
  States states;
  ros::Subscriber sub = nh.subscribe<urp::RelayState>("/relay_sim/state", 100, [&](const urp::RelayState::ConstPtr& s) {
    states.add(s);
  });

  const urp::PlanRelay::Response res = plan({rb::to_point(1000, 100, 0)});
  ASSERT_TRUE(res.success) << res.message;
  const urp::RelayPlan& p = res.plan;
  ASSERT_EQ(p.positions.size(), 25u);

  // 1.5 s of replay at 20x: 30 s of the mission, passing several slot midpoints.
  ros::WallDuration(1.5).sleep();
  const std::vector<urp::RelayState> got = wait_for_states(states, p.header.stamp, 20, 10.0);
  ASSERT_GE(got.size(), 20u) << "too few RelayState messages for the plan";

  int checked = 0;
  double last_t = -1.0;
  for (const auto& s : got) {
    EXPECT_GE(s.t_s, last_t) << "replay time went backwards";
    last_t = s.t_s;
    EXPECT_EQ(s.slots, 25);
    EXPECT_EQ(s.slot, std::min(24, static_cast<int>(std::floor(s.t_s / p.slot_s))));
    EXPECT_EQ(s.mission_time, p.header.stamp + ros::Duration(s.t_s)) << "states carry mission time";
    const geometry_msgs::Point want = expected_position(p, s.t_s);
    EXPECT_NEAR(s.position.x, want.x, 1e-6);
    EXPECT_NEAR(s.position.y, want.y, 1e-6);
    EXPECT_DOUBLE_EQ(s.relay_power_w, p.relay_power_w[s.slot]);
    EXPECT_DOUBLE_EQ(s.rate_bob, p.rate_bob[s.slot]);
    // The transform stamped with the state's stamp is the plan's position at the state's t.
    std::string error;
    if (!buffer.canTransform("map", "base_link", s.header.stamp, ros::Duration(1.0), &error)) {
      ADD_FAILURE() << "no map -> base_link at " << s.header.stamp << ": " << error;
      continue;
    }
    const geometry_msgs::TransformStamped t = buffer.lookupTransform("map", "base_link", s.header.stamp);
    // REP-103: the body frame's x axis points along the motion (ENU yaw), as in the state.
    const double fraction = std::fmod(s.t_s / p.slot_s, 1.0);
    if (fraction > 0.05 && fraction < 0.95) {  // not at a corner, where the heading turns
      EXPECT_NEAR(angle_diff(yaw_of(t.transform.rotation), expected_heading(p, s.t_s)), 0.0, 1e-6) << "t = " << s.t_s;
      EXPECT_NEAR(angle_diff(s.heading_rad, expected_heading(p, s.t_s)), 0.0, 1e-6) << "t = " << s.t_s;
    }
    EXPECT_NEAR(t.transform.translation.x, want.x, 1e-6) << "t = " << s.t_s;
    EXPECT_NEAR(t.transform.translation.y, want.y, 1e-6) << "t = " << s.t_s;
    EXPECT_NEAR(t.transform.translation.z, 100.0, 1e-9);
    ++checked;
  }
  EXPECT_GE(checked, 20);
  EXPECT_GT(last_t, 2 * p.slot_s) << "the replay does not advance";

  expect_static_frame(buffer, "alice", p.alice);
  expect_static_frame(buffer, "bob", p.bob);
  expect_static_frame(buffer, "eve_0", p.eves[0]);

  // The replay ends: at 20x the 104 s flight takes 5.2 s; the last state holds the fixed end.
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(15.0);
  bool finished = false;
  while (!finished && ros::WallTime::now() < deadline) {
    for (const auto& s : states.of(p.header.stamp)) finished = finished || s.finished;
    ros::WallDuration(0.05).sleep();
  }
  ASSERT_TRUE(finished) << "the replay did not finish";
  const auto last = states.of(p.header.stamp).back();
  EXPECT_DOUBLE_EQ(last.t_s, 26 * p.slot_s) << "the fixed start, 25 slots, the fixed end";
  EXPECT_EQ(last.slot, 24);
  EXPECT_DOUBLE_EQ(last.position.x, p.end.x);
  EXPECT_DOUBLE_EQ(last.position.y, p.end.y);
  // The totals are the plan's: everything received was forwarded, and the secrecy is the plan's sum.
  EXPECT_NEAR(last.secrecy_bits_per_hz, p.secrecy_rate_bits_per_hz * p.slot_s, 1e-6 * std::max(1.0, p.secrecy_rate_bits_per_hz));
  EXPECT_GE(last.buffer_bits_per_hz, -1e-6);

  // A new plan (two eves) replaces the running one: replay restarts, eve_1 appears.
  const urp::PlanRelay::Response res2 = plan({rb::to_point(700, 150, 0), rb::to_point(1300, -150, 0)});
  ASSERT_TRUE(res2.success) << res2.message;
  const std::vector<urp::RelayState> got2 = wait_for_states(states, res2.plan.header.stamp, 5, 10.0);
  ASSERT_GE(got2.size(), 5u);
  EXPECT_LT(got2.front().t_s, 5.0 * 20.0 * 0.5) << "the new plan did not restart the replay";
  EXPECT_FALSE(got2.front().finished);
  expect_static_frame(buffer, "eve_0", res2.plan.eves[0]);
  expect_static_frame(buffer, "eve_1", res2.plan.eves[1]);
  for (const auto& s : got2) {
    const geometry_msgs::Point want = expected_position(res2.plan, s.t_s);
    EXPECT_NEAR(s.position.x, want.x, 1e-6);
  }

  // Issue 14 item 7: back to one eve. eve_1 is gone: not on /tf_static (a fresh subscriber gets the
  // latched set) and no longer sent on /tf, so it times out of every buffer.
  const urp::PlanRelay::Response res3 = plan({rb::to_point(900, 120, 0)});
  ASSERT_TRUE(res3.success) << res3.message;
  ASSERT_GE(wait_for_states(states, res3.plan.header.stamp, 3, 10.0).size(), 3u);
  auto latched = ros::topic::waitForMessage<tf2_msgs::TFMessage>("/tf_static", nh, ros::Duration(5.0));
  ASSERT_TRUE(latched);
  for (const auto& t : latched->transforms) {
    EXPECT_EQ(t.child_frame_id.rfind("eve_", 0), std::string::npos) << "stale frame on /tf_static: " << t.child_frame_id;
  }
  std::mutex seen_mutex;
  std::set<std::string> seen;
  ros::Subscriber tf_sub = nh.subscribe<tf2_msgs::TFMessage>("/tf", 100, [&](const tf2_msgs::TFMessage::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(seen_mutex);
    for (const auto& t : m->transforms) seen.insert(t.child_frame_id);
  });
  ros::WallDuration(1.0).sleep();
  std::lock_guard<std::mutex> lock(seen_mutex);
  EXPECT_TRUE(seen.count("eve_0")) << "the remaining eve is published";
  EXPECT_FALSE(seen.count("eve_1")) << "the removed eve is still published";
  EXPECT_TRUE(seen.count("base_link"));
}

// A plan arriving mid-replay replaces the running one at once, and the simulator survives its
// planner going away and a new one (another publisher, as after a planner restart) sending a plan.
TEST(RelaySim, SurvivesAPlanMidReplayAndAPlannerRestart) {
  ros::NodeHandle nh;
  States states;
  ros::Subscriber sub = nh.subscribe<urp::RelayState>("/relay_sim/state", 200, [&](const urp::RelayState::ConstPtr& s) {
    states.add(s);
  });
  const urp::PlanRelay::Response first = plan({rb::to_point(1000, 100, 0)});
  ASSERT_TRUE(first.success) << first.message;
  const std::vector<urp::RelayState> early = wait_for_states(states, first.plan.header.stamp, 5, 10.0);
  ASSERT_GE(early.size(), 5u);
  ASSERT_FALSE(early.back().finished) << "the replay should still be running";

  // A second planner publishes mid-replay.
  urp::RelayPlan second = first.plan;
  second.header.stamp = ros::Time::now();  // a new mission, starting now
  for (auto& q : second.positions) q.y += 50.0;
  {
    ros::Publisher restarted = nh.advertise<urp::RelayPlan>("/uav_relay_planner/plan", 1, true);
    restarted.publish(second);
    const std::vector<urp::RelayState> got = wait_for_states(states, second.header.stamp, 5, 10.0);
    ASSERT_GE(got.size(), 5u) << "the mid-replay plan was not taken";
    EXPECT_LT(got.front().t_s, 0.5 * second.horizon_s) << "the new plan did not restart the replay";
    for (const auto& st : got) EXPECT_NEAR(st.position.y, expected_position(second, st.t_s).y, 1e-6);
  }  // that publisher is gone now, like a planner that died

  // The simulator keeps replaying without it, then takes the restarted planner's plan.
  const size_t before = states.of(second.header.stamp).size();
  ros::WallDuration(0.5).sleep();
  EXPECT_GT(states.of(second.header.stamp).size(), before) << "the replay stopped when its publisher left";
  urp::RelayPlan third = first.plan;
  third.header.stamp = ros::Time::now();
  for (auto& q : third.positions) q.y -= 50.0;
  ros::Publisher again = nh.advertise<urp::RelayPlan>("/uav_relay_planner/plan", 1, true);
  again.publish(third);
  const std::vector<urp::RelayState> got3 = wait_for_states(states, third.header.stamp, 5, 10.0);
  ASSERT_GE(got3.size(), 5u) << "the plan from the restarted planner was not taken";
  for (const auto& st : got3) EXPECT_NEAR(st.position.y, expected_position(third, st.t_s).y, 1e-6);
}

TEST(RelayVehicle, TracksTheFlightReferenceInStillAirAndPublishesOdometry) {
  // relay_sim used to replay the plan exactly, so nothing showed a vehicle that tracks it. Here a
  // quadrotor plan (15 m/s, 4 m/s^2) is flown by the vehicle mode (relay_vehicle) in still air.
  ros::NodeHandle nh;
  States states;
  std::mutex odom_mutex;
  std::vector<nav_msgs::Odometry> odoms;
  ros::Subscriber sub = nh.subscribe<urp::RelayState>("/relay_vehicle/state", 500, [&](const urp::RelayState::ConstPtr& s) {
    states.add(s);
  });
  ros::Subscriber odom_sub = nh.subscribe<nav_msgs::Odometry>("/relay_vehicle/odom", 500, [&](const nav_msgs::Odometry::ConstPtr& o) {
    std::lock_guard<std::mutex> lock(odom_mutex);
    odoms.push_back(*o);
  });
  const urp::PlanRelay::Response res =
      plan({rb::to_point(1000, 100, 0)}, {"slot_s: 4", "max_speed_mps: 15", "max_accel_mps2: 4", "horizon_s: 120"});
  ASSERT_TRUE(res.success) << res.message;
  const urp::FlightReference reference = rb::reference_from_msg(res.plan);
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(30.0);
  std::vector<urp::RelayState> got;
  while (ros::WallTime::now() < deadline) {
    got = states.of(res.plan.header.stamp);
    if (!got.empty() && got.back().finished && got.back().t_s >= reference.duration_s()) break;
    ros::WallDuration(0.02).sleep();
  }
  ASSERT_GE(got.size(), 50u);
  ASSERT_TRUE(got.back().finished) << "the flight did not end in 30 s";
  const double ref_snr = rb::scenario_from_msg(res.plan).ref_snr();
  for (const auto& s : got) {
    ASSERT_EQ(s.mode, "vehicle");
    const urp::Vec3 ref = reference.position(s.t_s);
    EXPECT_NEAR(s.reference_position.x, ref.x(), 1e-6) << "t = " << s.t_s << ": the vehicle tracks the flight reference";
    EXPECT_NEAR(s.reference_position.y, ref.y(), 1e-6) << "t = " << s.t_s;
    const double off = std::hypot(s.position.x - ref.x(), s.position.y - ref.y());
    EXPECT_NEAR(s.tracking_error_m, off, 1e-6) << "t = " << s.t_s;
    EXPECT_LE(s.tracking_error_m, 0.5) << "t = " << s.t_s << ": still air, on the reference from the start";
    EXPECT_LE(std::hypot(s.velocity_mps.x, s.velocity_mps.y), 15.0 + 1e-9);
    // On the reference, the rates from the actual position are the slot's powers at the curve.
    const double d2_bob = std::pow(s.position.x - res.plan.bob.x, 2) + std::pow(s.position.y - res.plan.bob.y, 2) +
                          std::pow(s.position.z - res.plan.bob.z, 2);
    EXPECT_NEAR(s.realized_rate_bob, std::log2(1.0 + s.relay_power_w * ref_snr / d2_bob),
                1e-9) << "t = " << s.t_s;
  }
  const urp::RelayState& last = got.back();
  EXPECT_GE(last.realized_ratio, 0.995) << "realized " << last.realized_secrecy_bits_per_hz << " of planned "
                                        << last.planned_secrecy_bits_per_hz << " bits/Hz";
  EXPECT_NEAR(last.planned_secrecy_bits_per_hz, res.plan.secrecy_rate_bits_per_hz * res.plan.slot_s,
              1e-6 * std::abs(res.plan.secrecy_rate_bits_per_hz * res.plan.slot_s))
      << "every window flown, the planned secrecy is the plan's";
  // The propulsion energy of the flight: the reference's speeds are the plan's moves blended, so
  // in still air it is close to the plan's move-by-move energy.
  EXPECT_GT(last.planned_energy_j, 0.0);
  EXPECT_NEAR(last.energy_used_j, last.planned_energy_j, 0.05 * last.planned_energy_j)
      << "flown " << last.energy_used_j << " J, planned " << last.planned_energy_j << " J";
  std::lock_guard<std::mutex> lock(odom_mutex);
  ASSERT_FALSE(odoms.empty()) << "no odometry on /relay_vehicle/odom";
  EXPECT_EQ(odoms.back().header.frame_id, "map");
  EXPECT_EQ(odoms.back().child_frame_id, "vehicle_base_link");
  EXPECT_NEAR(odoms.back().pose.pose.position.x, res.plan.end.x, 0.5) << "at rest at the end";
}

// Issue 20 (1): after a client calls ~get_loggers (rqt_logger_level), relay_sim's next new log
// message (a plan it ignores, with a ROS_WARN) crashed it (signal 11 in log4cxx on Debian 12's
// rosconsole with liblog4cxx 1.0). It lives on, answering ~get_loggers again.
TEST(RelaySim, SurvivesGetLoggersAndTheNextLogMessage) {
  ros::NodeHandle nh;
  roscpp::GetLoggers loggers;
  ASSERT_TRUE(ros::service::waitForService("/relay_sim/get_loggers", ros::Duration(30.0)));
  ASSERT_TRUE(ros::service::call("/relay_sim/get_loggers", loggers));
  EXPECT_FALSE(loggers.response.loggers.empty());
  ros::Publisher bad_pub = nh.advertise<urp::RelayPlan>("/uav_relay_planner/plan", 1, false);
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(10.0);
  while (bad_pub.getNumSubscribers() == 0 && ros::WallTime::now() < deadline) ros::WallDuration(0.01).sleep();
  urp::RelayPlan bad;
  bad.alice.x = std::nan("");  // refused: "relay_sim: ignoring a plan: ..." (a ROS_WARN)
  bad_pub.publish(bad);
  ros::WallDuration(1.0).sleep();
  roscpp::GetLoggers again;
  EXPECT_TRUE(ros::service::call("/relay_sim/get_loggers", again)) << "relay_sim died after get_loggers";
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "relay_sim_test");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
