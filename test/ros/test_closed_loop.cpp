// rostest client (closed_loop.test): the closed loop. A 60 s quadrotor mission (N = 60 slots of 1 s)
// is flown by relay_sim's vehicle in an 8 m/s wind from the north; its tracking error passes the
// (low) threshold and planner_node publishes a segment planned from the vehicle's actual state.
// Claims: the segment continues the running plan (RelayPlan.continues) at its own stamp, carries
// the flown state (elapsed time, information), is feasible, and relay_sim switches to it at its
// stamp with the mission's totals carried on and the vehicle near the segment's reference (its
// error right after the switch under half its error from the old one); the setpoint stream
// re-anchors once, by at most the way from the old reference through the vehicle to the new one,
// and is smooth otherwise. A from_vehicle request with eves is refused
// naming the field.
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <optional>
#include <vector>

#include "uav_relay_planner/PlanRelay.h"
#include "uav_relay_planner/RelayPlan.h"
#include "uav_relay_planner/RelayState.h"
#include "uav_relay_planner/Replan.h"
#include "uav_relay_planner/ros/conversions.h"

namespace urp = uav_relay_planner;
namespace rb = uav_relay_planner::ros_bridge;

namespace {

template <typename Msg>
struct Log {
  std::mutex mutex;
  std::vector<Msg> all;
  void add(const typename Msg::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex);
    all.push_back(*m);
  }
  std::vector<Msg> get() {
    std::lock_guard<std::mutex> lock(mutex);
    return all;
  }
};

double planar(const geometry_msgs::Point& a, const geometry_msgs::Point& b) { return std::hypot(a.x - b.x, a.y - b.y); }

TEST(ClosedLoop, AVehicleInWindGetsTheRestPlannedFromWhereItIs) {
  ros::NodeHandle nh;
  Log<urp::RelayPlan> plans;
  Log<urp::RelayState> states;
  Log<geometry_msgs::PoseStamped> poses;
  ros::Subscriber s1 = nh.subscribe("/uav_relay_planner/plan", 10, &Log<urp::RelayPlan>::add, &plans);
  ros::Subscriber s2 = nh.subscribe("/relay_vehicle/state", 5000, &Log<urp::RelayState>::add, &states);
  ros::Subscriber s3 = nh.subscribe("/uav_relay_planner/setpoint/pose", 5000, &Log<geometry_msgs::PoseStamped>::add, &poses);
  ros::ServiceClient client = nh.serviceClient<urp::PlanRelay>("/uav_relay_planner/plan_relay");
  ASSERT_TRUE(client.waitForExistence(ros::Duration(60.0)));
  ros::ServiceClient replan = nh.serviceClient<urp::Replan>("/uav_relay_planner/replan");
  ASSERT_TRUE(replan.waitForExistence(ros::Duration(10.0)));

  urp::PlanRelay srv;
  urp::PlanRequest& req = srv.request.request;
  req.alice = rb::to_point(0, 0, 0);
  req.bob = rb::to_point(2000, 0, 0);
  req.eves = {rb::to_point(1000, 100, 0)};
  req.start = urp::PlanRequest::ENDPOINT_FIXED;
  req.start_point = rb::to_point(1400, -100, 0);
  req.end = urp::PlanRequest::ENDPOINT_FIXED;
  req.end_point = rb::to_point(1800, -100, 0);
  req.mode = urp::PlanRequest::MODE_AO;
  req.overrides = {"horizon_s: 60", "slot_s: 1"};
  req.mission_start = ros::Time::now() + ros::Duration(1.0);
  ASSERT_TRUE(client.call(srv));
  ASSERT_TRUE(srv.response.success) << srv.response.message;
  const urp::RelayPlan first = srv.response.plan;

  // A from_vehicle request names what it refuses.
  urp::Replan bad;
  bad.request.from_vehicle = true;
  bad.request.eves = {rb::to_point(1000, 300, 0)};
  ASSERT_TRUE(replan.call(bad));
  EXPECT_FALSE(bad.response.success);
  EXPECT_NE(bad.response.message.find("replan.eves"), std::string::npos) << bad.response.message;

  // Wait for the segment and for the vehicle to fly it a while (real time).
  std::optional<urp::RelayPlan> segment;
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(50.0);
  while (ros::WallTime::now() < deadline) {
    for (const auto& p : plans.get())
      if (p.continues == first.header.stamp) segment = p;
    if (segment && ros::Time::now() > segment->header.stamp + ros::Duration(3.0)) break;
    ros::WallDuration(0.05).sleep();
  }
  ASSERT_TRUE(segment) << "no segment from the vehicle was published";
  EXPECT_TRUE(segment->feasible) << segment->worst_constraint;
  const urp::Scenario segment_scenario = rb::scenario_from_msg(*segment);
  ASSERT_TRUE(segment_scenario.initial_state) << "a segment carries the mission's state in:\n" << segment->scenario_yaml;
  const urp::InitialState& carried = *segment_scenario.initial_state;
  EXPECT_TRUE(segment->fixed_start && segment->fixed_end);
  EXPECT_GT(segment->header.stamp, first.header.stamp);
  const double offset_s = (segment->header.stamp - first.header.stamp).toSec();  // time_scale 1
  const int kept = static_cast<int>(first.positions.size() - segment->positions.size()) - 1;
  EXPECT_NEAR(carried.elapsed_s, (kept + 1) * first.slot_s, 1e-9);
  EXPECT_GT(carried.relay_received_bits_per_hz, 0.0);
  EXPECT_EQ(carried.eve_information_bits_per_hz.size(), first.eves.size());
  EXPECT_NEAR(segment->end.x, first.end.x, 1e-9) << "the segment ends where the mission does";

  const std::vector<urp::RelayState> got = states.get();
  std::optional<urp::RelayState> last_old, first_new, trigger;
  double worst_new_m = 0.0;
  for (const auto& s : got) {
    if (s.plan_stamp == first.header.stamp) {
      last_old = s;
      if (!trigger && s.t_s > 8.0 && s.tracking_error_m > 1.0) trigger = s;  // after the holdoff
    }
    if (s.plan_stamp == segment->header.stamp) {
      if (!first_new) first_new = s;
      if (s.t_s < 2.0) worst_new_m = std::max(worst_new_m, s.tracking_error_m);
    }
  }
  ASSERT_TRUE(last_old && first_new && trigger) << "relay_sim never switched to the segment";
  std::printf("[ closed loop ] triggered at flight time %.2f s (error %.2f m); segment at %.2f s from slot %d; "
              "error %.2f m before the switch, %.2f m after it (worst in its first 2 s %.2f m); realized %.4f -> "
              "%.4f bits/Hz\n",
              trigger->t_s, trigger->tracking_error_m, offset_s, kept + 2, last_old->tracking_error_m,
              first_new->tracking_error_m, worst_new_m,
              last_old->realized_secrecy_bits_per_hz, first_new->realized_secrecy_bits_per_hz);
  EXPECT_LT(first_new->t_s, 0.5) << "relay_sim switches at the segment's stamp";
  EXPECT_LT(first_new->tracking_error_m, 0.5 * last_old->tracking_error_m)
      << "the segment starts where the vehicle is (predicted " << offset_s - trigger->t_s
      << " s ahead), so the error drops at the switch";
  EXPECT_GE(first_new->realized_secrecy_bits_per_hz, last_old->realized_secrecy_bits_per_hz - 0.05)
      << "the mission's realized secrecy carries on across the switch";
  EXPECT_GE(first_new->energy_used_j, last_old->energy_used_j) << "and its energy";

  // The setpoint stream: one re-anchoring step at the switch, about the tracking error, else
  // no step beyond speed * period + 1 cm.
  const std::vector<geometry_msgs::PoseStamped> sp = poses.get();
  ASSERT_GT(sp.size(), 100u);
  int big_steps = 0;
  double biggest_m = 0.0;
  for (std::size_t i = 1; i < sp.size(); ++i) {
    const double dt = (sp[i].header.stamp - sp[i - 1].header.stamp).toSec();
    const double step = planar(sp[i].pose.position, sp[i - 1].pose.position);
    if (step > first.max_speed_mps * dt + 0.01) {
      ++big_steps;
      biggest_m = std::max(biggest_m, step);
      std::printf("[ closed loop ] setpoint step of %.2f m at flight time %.2f s, (%.1f, %.1f) -> (%.1f, %.1f)\n", step,
                  (sp[i].header.stamp - first.header.stamp).toSec(), sp[i - 1].pose.position.x,
                  sp[i - 1].pose.position.y, sp[i].pose.position.x, sp[i].pose.position.y);
    }
  }
  EXPECT_LE(big_steps, 1) << "more than the one re-anchoring step";
  // From the old reference to the new one through the vehicle (states 20 ms apart at most).
  EXPECT_LE(biggest_m, last_old->tracking_error_m + first_new->tracking_error_m + 1.0)
      << "the re-anchoring step is at most the way from the old reference to the vehicle and on to the new";
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "closed_loop_test");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
