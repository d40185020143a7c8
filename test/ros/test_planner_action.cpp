// rostest client for planner_node's ~plan_action (planner_action.test).
#include <actionlib/client/simple_action_client.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <atomic>
#include <mutex>
#include <string>
#include <vector>

#include "uav_relay_planner/PlanRelayAction.h"
#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/ros/conversions.h"

namespace urp = uav_relay_planner;
namespace rb = uav_relay_planner::ros_bridge;
using Client = actionlib::SimpleActionClient<urp::PlanRelayAction>;
using actionlib::SimpleClientGoalState;

namespace {

const char* kAction = "/uav_relay_planner/plan_action";

urp::PlanRelayGoal paper_goal(double slot_s) {
  urp::PlanRelayGoal g;
  g.alice = rb::to_point(0, 0, 0);
  g.bob = rb::to_point(2000, 0, 0);
  g.eves.push_back(rb::to_point(1000, 100, 0));
  g.slot_s = slot_s;
  return g;
}

struct Feedbacks {
  std::mutex mutex;
  std::vector<urp::PlanRelayFeedback> received;
  void add(const urp::PlanRelayFeedbackConstPtr& fb) {
    std::lock_guard<std::mutex> lock(mutex);
    received.push_back(*fb);
  }
  std::vector<urp::PlanRelayFeedback> copy() {
    std::lock_guard<std::mutex> lock(mutex);
    return received;
  }
};

}  // namespace

// One feedback per iterate of the history (so at least one per AO iteration), in order. Mode ao:
// the default mode (best) sends feedback for the iterates of every portfolio member, while its
// history keeps AO's rows and one row per member that raised the best.
TEST(PlannerAction, FeedbackForEveryIterate) {
  Client client(kAction, true);
  ASSERT_TRUE(client.waitForServer(ros::Duration(60.0)));
  Feedbacks fbs;
  urp::PlanRelayGoal goal = paper_goal(4.0);
  goal.mode = "ao";
  client.sendGoal(goal, Client::SimpleDoneCallback(), Client::SimpleActiveCallback(),
                  [&](const urp::PlanRelayFeedbackConstPtr& fb) { fbs.add(fb); });
  ASSERT_TRUE(client.waitForResult(ros::Duration(120.0)));
  EXPECT_EQ(client.getState(), SimpleClientGoalState::SUCCEEDED);
  const auto result = client.getResult();
  ASSERT_TRUE(result);
  EXPECT_TRUE(result->success) << result->message;
  EXPECT_EQ(result->plan.positions.size(), 25u);
  ros::Duration(0.5).sleep();  // feedback and result travel on different topics
  const auto received = fbs.copy();
  ASSERT_EQ(received.size(), result->history.size());
  for (std::size_t i = 0; i < received.size(); ++i) {
    EXPECT_EQ(received[i].outer, result->history[i].outer) << i;
    EXPECT_EQ(received[i].stage, result->history[i].stage) << i;
    EXPECT_DOUBLE_EQ(received[i].avg_secrecy_rate_bps_hz, result->history[i].avg_secrecy_rate_bps_hz) << i;
  }
  // Every AO iteration that ran sent feedback.
  int max_outer = 0;
  for (const auto& h : result->history) max_outer = std::max(max_outer, h.outer);
  for (int outer = 0; outer <= max_outer; ++outer) {
    EXPECT_TRUE(std::any_of(received.begin(), received.end(), [&](const auto& f) { return f.outer == outer; }))
        << "no feedback for outer iteration " << outer;
  }
  EXPECT_GE(max_outer, 2);
}

// Cancelling stops the solve and returns the best feasible plan so far.
TEST(PlannerAction, CancelReturnsTheBestFeasiblePlan) {
  Client client(kAction, true);
  ASSERT_TRUE(client.waitForServer(ros::Duration(60.0)));
  Feedbacks fbs;
  std::atomic<int> feasible_seen{0};
  urp::PlanRelayGoal goal = paper_goal(0.1);  // N = 1000: several seconds of AO
  goal.max_outer_iterations = 1000;
  goal.max_inner_iterations = 1000;
  client.sendGoal(goal, Client::SimpleDoneCallback(), Client::SimpleActiveCallback(),
                  [&](const urp::PlanRelayFeedbackConstPtr& fb) {
                    fbs.add(fb);
                    if (fb->feasible) ++feasible_seen;
                  });
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
  while (feasible_seen < 3 && ros::WallTime::now() < deadline) ros::WallDuration(0.005).sleep();
  ASSERT_GE(feasible_seen, 3) << "no feasible iterate within 60 s";
  client.cancelGoal();
  ASSERT_TRUE(client.waitForResult(ros::Duration(60.0)));
  EXPECT_EQ(client.getState(), SimpleClientGoalState::PREEMPTED);
  const auto result = client.getResult();
  ASSERT_TRUE(result);
  EXPECT_EQ(result->plan.status, "cancelled") << result->message;
  EXPECT_TRUE(result->success) << result->message;
  EXPECT_TRUE(result->plan.feasible);
  ASSERT_EQ(result->plan.positions.size(), 1000u);
  const urp::Evaluation e = urp::evaluate(rb::scenario_from_msg(result->plan), rb::plan_from_msg(result->plan));
  EXPECT_TRUE(e.feasible);
  // The best feasible iterate so far, not the final one of an uncancelled run.
  double best = -1e300;
  for (const auto& h : result->history) {
    if (h.feasible) best = std::max(best, h.secrecy_rate_bits_per_hz);
  }
  EXPECT_NEAR(result->plan.secrecy_rate_bits_per_hz, best, 1e-9 * std::max(1.0, std::abs(best)));
  EXPECT_LT(result->history.size(), 200u) << "the solve does not look cancelled";
}

TEST(PlannerAction, BadGoalIsAbortedWithTheField) {
  Client client(kAction, true);
  ASSERT_TRUE(client.waitForServer(ros::Duration(60.0)));
  urp::PlanRelayGoal goal = paper_goal(4.0);
  goal.source_power_dbm = 1000;
  client.sendGoal(goal);
  ASSERT_TRUE(client.waitForResult(ros::Duration(30.0)));
  EXPECT_EQ(client.getState(), SimpleClientGoalState::ABORTED);
  const auto result = client.getResult();
  ASSERT_TRUE(result);
  EXPECT_FALSE(result->success);
  EXPECT_NE(result->message.find("source_power_dbm"), std::string::npos) << result->message;
}

// The goal carries no-fly zones like the service request: the result keeps out of them.
TEST(PlannerAction, GoalWithNoFlyZonesSucceedsClearOfThem) {
  Client client(kAction, true);
  ASSERT_TRUE(client.waitForServer(ros::Duration(60.0)));
  urp::PlanRelayGoal goal = paper_goal(4.0);
  urp::KeepOutZone cylinder, polygon;
  cylinder.type = urp::KeepOutZone::CYLINDER;
  cylinder.center = rb::to_point(700, -20, 0);
  cylinder.radius_m = 120;
  polygon.type = urp::KeepOutZone::POLYGON;
  polygon.vertices = {rb::to_point(1200, -200, 0), rb::to_point(1400, -200, 0), rb::to_point(1400, 60, 0),
                      rb::to_point(1200, 60, 0)};
  goal.no_fly_zones = {cylinder, polygon};
  goal.clearance_m = 20;
  client.sendGoal(goal);
  ASSERT_TRUE(client.waitForResult(ros::Duration(120.0)));
  EXPECT_EQ(client.getState(), SimpleClientGoalState::SUCCEEDED);
  const auto result = client.getResult();
  ASSERT_TRUE(result);
  ASSERT_TRUE(result->success) << result->message;
  EXPECT_EQ(result->plan.no_fly_zones.size(), 2u);
  EXPECT_EQ(result->plan.no_fly_violation_m, 0.0);
  const urp::Evaluation ev = urp::evaluate(rb::scenario_from_msg(result->plan), rb::plan_from_msg(result->plan));
  EXPECT_TRUE(ev.feasible) << ev.violations.worst();
  EXPECT_EQ(ev.no_fly_violation_m, 0.0);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "planner_action_test");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
