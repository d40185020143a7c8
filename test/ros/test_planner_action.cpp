// rostest client for planner_node's ~plan_action (planner_action.test).
#include <actionlib/client/simple_action_client.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <algorithm>
#include <atomic>
#include <future>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "uav_relay_planner/PlanRelay.h"
#include "uav_relay_planner/PlanRelayAction.h"
#include "uav_relay_planner/Replan.h"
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
  g.request.alice = rb::to_point(0, 0, 0);
  g.request.bob = rb::to_point(2000, 0, 0);
  g.request.eves.push_back(rb::to_point(1000, 100, 0));
  g.request.overrides.push_back(rb::override_line("slot_s", slot_s));
  g.request.mode = urp::PlanRequest::MODE_AO;  // the AO history these tests read
  return g;
}

// A goal that solves for a long time (N = 5000, up to 90 s), sent and seen started (its first
// feedback); false if it did not start within 60 s.
bool start_long_goal(Client& client, std::atomic<int>& feedbacks) {
  if (!client.waitForServer(ros::Duration(60.0))) return false;
  urp::PlanRelayGoal goal = paper_goal(0.02);
  goal.request.overrides.push_back("solver.max_outer_iterations: 1000");
  goal.request.overrides.push_back("solver.time_limit_s: 90");
  client.sendGoal(goal, Client::SimpleDoneCallback(), Client::SimpleActiveCallback(),
                  [&feedbacks](const urp::PlanRelayFeedbackConstPtr&) { ++feedbacks; });
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
  while (feedbacks < 1 && ros::WallTime::now() < deadline) ros::WallDuration(0.01).sleep();
  return feedbacks >= 1;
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

// Sends `goal` with its feedback collected in `fbs`; true when its result came within 120 s.
bool run_goal(Client& client, const urp::PlanRelayGoal& goal, Feedbacks& fbs) {
  client.sendGoal(goal, Client::SimpleDoneCallback(), Client::SimpleActiveCallback(),
                  [&fbs](const urp::PlanRelayFeedbackConstPtr& fb) { fbs.add(fb); });
  return client.waitForResult(ros::Duration(120.0));
}

}  // namespace

// One feedback per iterate of the history (so at least one per AO iteration), in order. Mode ao:
// the default mode (best) sends feedback for the iterates of every portfolio member, while its
// history keeps AO's rows and one row per member that raised the best.
TEST(PlannerAction, FeedbackForEveryIterate) {
  Client client(kAction, true);
  ASSERT_TRUE(client.waitForServer(ros::Duration(60.0)));
  Feedbacks fbs;
  urp::PlanRelayGoal goal = paper_goal(4.0);
  goal.request.mode = urp::PlanRequest::MODE_AO;
  ASSERT_TRUE(run_goal(client, goal, fbs));
  EXPECT_EQ(client.getState(), SimpleClientGoalState::SUCCEEDED);
  const auto result = client.getResult();
  ASSERT_TRUE(result);
  EXPECT_TRUE(result->success) << result->message;
  EXPECT_EQ(result->plan.positions.size(), 25u);
  ros::Duration(0.5).sleep();  // feedback and result travel on different topics
  const auto received = fbs.copy();
  ASSERT_EQ(received.size(), result->history.size());
  for (std::size_t i = 0; i < received.size(); ++i) {
    EXPECT_EQ(received[i].iterate.outer, result->history[i].outer) << i;
    EXPECT_EQ(received[i].iterate.stage, result->history[i].stage) << i;
    EXPECT_EQ(received[i].iterate.ipopt_iterations, result->history[i].ipopt_iterations) << i;
    EXPECT_DOUBLE_EQ(received[i].iterate.avg_secrecy_rate_bps_hz, result->history[i].avg_secrecy_rate_bps_hz) << i;
  }
  // Every AO iteration that ran sent feedback.
  int max_outer = 0;
  for (const auto& h : result->history) max_outer = std::max(max_outer, h.outer);
  for (int outer = 0; outer <= max_outer; ++outer) {
    EXPECT_TRUE(std::any_of(received.begin(), received.end(), [&](const auto& f) { return f.iterate.outer == outer; }))
        << "no feedback for outer iteration " << outer;
  }
  EXPECT_GE(max_outer, 2);
}

// Issue 20: in best mode the feedback mixes the portfolio's members (2.1587, 0.4359, 2.2, ...), so
// each feedback names its member and stage: the ones that ran (the continuation's rungs, joint,
// the exact improvements' power re-solve) appear by name, and a mode's own goal names the mode.
TEST(PlannerAction, BestModeFeedbackNamesItsMemberAndStage) {
  Client client(kAction, true);
  ASSERT_TRUE(client.waitForServer(ros::Duration(60.0)));
  Feedbacks fbs;
  urp::PlanRelayGoal goal = paper_goal(4.0);
  goal.request.mode = urp::PlanRequest::MODE_BEST;
  ASSERT_TRUE(run_goal(client, goal, fbs));
  ASSERT_TRUE(client.getResult() && client.getResult()->success) << client.getResult()->message;
  ros::Duration(0.5).sleep();
  std::set<std::string> members;
  for (const auto& f : fbs.copy()) {
    EXPECT_FALSE(f.iterate.member.empty()) << "a feedback without its member (stage " << f.iterate.stage << ")";
    EXPECT_FALSE(f.iterate.stage.empty());
    members.insert(f.iterate.member);
  }
  std::string seen;
  for (const auto& m : members) seen += m + "; ";
  for (const char* expected : {"joint", "power re-solve"})
    EXPECT_EQ(members.count(expected), 1u) << "no feedback named " << expected << " (seen: " << seen << ")";
  EXPECT_TRUE(std::any_of(members.begin(), members.end(), [](const std::string& m) { return m.rfind("continuation (", 0) == 0; }))
      << "no continuation rung named (seen: " << seen << ")";

  Feedbacks ao;
  goal.request.mode = urp::PlanRequest::MODE_AO;
  ASSERT_TRUE(run_goal(client, goal, ao));
  ros::Duration(0.5).sleep();
  for (const auto& f : ao.copy()) EXPECT_EQ(f.iterate.member, "ao");
}

// Cancelling stops the solve and returns the best feasible plan so far.
TEST(PlannerAction, CancelReturnsTheBestFeasiblePlan) {
  Client client(kAction, true);
  ASSERT_TRUE(client.waitForServer(ros::Duration(60.0)));
  Feedbacks fbs;
  std::atomic<int> feasible_seen{0};
  urp::PlanRelayGoal goal = paper_goal(0.1);  // N = 1000: several seconds of AO
  goal.request.overrides.push_back("solver.max_outer_iterations: 1000");
  goal.request.overrides.push_back("solver.max_inner_iterations: 1000");
  client.sendGoal(goal, Client::SimpleDoneCallback(), Client::SimpleActiveCallback(),
                  [&](const urp::PlanRelayFeedbackConstPtr& fb) {
                    fbs.add(fb);
                    if (fb->iterate.feasible) ++feasible_seen;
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
  goal.request.overrides.push_back("source_power_dbm: 1000");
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
  goal.request.overrides.push_back(rb::zones_override(
      {urp::NoFlyZone::cylinder(urp::Vec2(700, -20), 120),
       urp::NoFlyZone::polygon({urp::Vec2(1200, -200), urp::Vec2(1400, -200), urp::Vec2(1400, 60), urp::Vec2(1200, 60)})}));
  goal.request.overrides.push_back("clearance_m: 20");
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

// Issue 14 item 1: a cancel is handled at once even when every service thread is busy (the action
// server has its own callback queue and thread), and service calls beyond ~max_waiting_requests
// (2 here) are refused with "busy" instead of piling up. On the single-queue node the cancel waited
// for the running solve (145 s in the adversarial run) and the goal ended SUCCEEDED.
TEST(PlannerAction, CancelActsAtOnceWhileServiceCallsWait) {
  Client client(kAction, true);
  std::atomic<int> feedbacks{0};
  ASSERT_TRUE(start_long_goal(client, feedbacks)) << "the goal did not start within 60 s";

  // Five calls at once, more than the node's 4 threads: they wait for the solver behind the goal.
  std::vector<std::future<urp::PlanRelay::Response>> calls;
  for (int k = 0; k < 5; ++k) {
    calls.push_back(std::async(std::launch::async, [] {
      urp::PlanRelay srv;
      srv.request.request = paper_goal(4.0).request;
      srv.request.request.overrides.push_back("solver.time_limit_s: 5");
      EXPECT_TRUE(ros::service::call("/uav_relay_planner/plan_relay", srv));
      return srv.response;
    }));
  }
  ros::WallDuration(1.5).sleep();
  const ros::WallTime cancelled_at = ros::WallTime::now();
  client.cancelGoal();
  ASSERT_TRUE(client.waitForResult(ros::Duration(30.0))) << "the cancel was not acted on within 30 s";
  const double took_s = (ros::WallTime::now() - cancelled_at).toSec();
  EXPECT_EQ(client.getState(), SimpleClientGoalState::PREEMPTED);
  EXPECT_LT(took_s, 15.0) << "cancel took " << took_s << " s";
  std::printf("cancel under load: preempted %.2f s after the cancel\n", took_s);
  int busy = 0, planned = 0;
  for (auto& c : calls) {
    const urp::PlanRelay::Response r = c.get();
    if (!r.success && r.message.rfind("busy", 0) == 0) ++busy;
    if (r.success) ++planned;
  }
  EXPECT_EQ(busy, 2) << "5 calls, at most 1 solving + 2 waiting: 2 are refused as busy";
  EXPECT_EQ(planned, 3);
}

// Issue 20 item 3: ~replan calls hold a spinner thread like ~plan_relay calls, so they count toward
// ~max_waiting_requests. With a long goal solving, 3 replans and 3 plans at once: 1 + 2 may wait,
// the other 3 are answered busy at once. Before, the replans were not counted: all 6 waited (up
// to 54 s) with every spinner thread blocked.
TEST(PlannerAction, ReplanCallsCountTowardTheWaitingBound) {
  urp::PlanRelay mission;  // a running mission for the replans
  mission.request.request = paper_goal(4.0).request;
  ASSERT_TRUE(ros::service::call("/uav_relay_planner/plan_relay", mission));
  ASSERT_TRUE(mission.response.success) << mission.response.message;

  Client client(kAction, true);
  std::atomic<int> feedbacks{0};
  ASSERT_TRUE(start_long_goal(client, feedbacks)) << "the goal did not start within 60 s";

  struct Answer {
    bool busy = false;
    double took_s = 0.0;
    std::string what;
  };
  std::vector<std::future<Answer>> calls;
  for (int k = 0; k < 6; ++k) {
    calls.push_back(std::async(std::launch::async, [k] {
      Answer a;
      const ros::WallTime began = ros::WallTime::now();
      std::string message;
      if (k % 2 == 0) {
        urp::Replan srv;
        EXPECT_TRUE(ros::service::call("/uav_relay_planner/replan", srv));
        message = srv.response.message;
        a.what = "replan";
      } else {
        urp::PlanRelay srv;
        srv.request.request = paper_goal(4.0).request;
        EXPECT_TRUE(ros::service::call("/uav_relay_planner/plan_relay", srv));
        message = srv.response.message;
        a.what = "plan";
      }
      a.busy = message.rfind("busy", 0) == 0;
      a.took_s = (ros::WallTime::now() - began).toSec();
      return a;
    }));
  }
  ros::WallDuration(3.0).sleep();
  client.cancelGoal();
  ASSERT_TRUE(client.waitForResult(ros::Duration(30.0)));
  int busy = 0;
  for (auto& c : calls) {
    const Answer a = c.get();
    if (!a.busy) continue;
    ++busy;
    EXPECT_LT(a.took_s, 2.5) << "a busy " << a.what << " answer took " << a.took_s << " s: it waited for a thread";
  }
  EXPECT_EQ(busy, 3) << "6 calls (3 replans, 3 plans), at most 1 + ~max_waiting_requests 2 in progress";
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "planner_action_test");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
