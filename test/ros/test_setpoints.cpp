// rostest client (setpoints.test): planner_node's setpoint stream and ~mavros_trajectory consumed as
// MAVROS would. A 16 s mission on the quadrotor profile (N = 32) is planned to start 2 s ahead,
// replanned at mission time ~4 s (Eve moves next to the rest of the path; the splice is
// ~replan_lead_time_s = 3 s later) and flown to its end. Claims: setpoints at >= 20 Hz; a hold at
// the start before the mission and at the end after it; every setpoint on the running plan's
// reference, the old one before the splice and the new one after, with no step larger than
// max_speed * dt + 1 cm; ~trajectory of the replan starts at the splice; MAVROS's timing of
// ~mavros_trajectory (the running sum of intervals from its receipt) is each point's mission
// time; a cancelled action goal publishes nothing.
#include <actionlib/client/simple_action_client.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "uav_relay_planner/PlanRelay.h"
#include "uav_relay_planner/PlanRelayAction.h"
#include "uav_relay_planner/RelayPlan.h"
#include "uav_relay_planner/Replan.h"
#include "uav_relay_planner/ros/conversions.h"

namespace urp = uav_relay_planner;
namespace rb = uav_relay_planner::ros_bridge;
using Trajectory = trajectory_msgs::MultiDOFJointTrajectory;

namespace {

// Every message of a topic with its receipt time.
template <typename Msg>
struct Log {
  std::mutex mutex;
  std::vector<Msg> all;
  std::vector<ros::Time> received;
  void add(const typename Msg::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex);
    all.push_back(*m);
    received.push_back(ros::Time::now());
  }
  std::vector<Msg> get() {
    std::lock_guard<std::mutex> lock(mutex);
    return all;
  }
  std::vector<ros::Time> times() {
    std::lock_guard<std::mutex> lock(mutex);
    return received;
  }
  std::size_t size() {
    std::lock_guard<std::mutex> lock(mutex);
    return all.size();
  }
};

struct Topics {
  ros::NodeHandle nh;
  Log<urp::RelayPlan> plans;
  Log<Trajectory> trajectories, mavros;
  Log<nav_msgs::Path> paths;
  Log<geometry_msgs::PoseStamped> poses;
  Log<geometry_msgs::TwistStamped> twists;
  std::vector<ros::Subscriber> subs;
  Topics() {
    const std::string ns = "/uav_relay_planner/";
    subs.push_back(nh.subscribe(ns + "plan", 10, &Log<urp::RelayPlan>::add, &plans));
    subs.push_back(nh.subscribe(ns + "trajectory", 10, &Log<Trajectory>::add, &trajectories));
    subs.push_back(nh.subscribe(ns + "mavros_trajectory", 10, &Log<Trajectory>::add, &mavros));
    subs.push_back(nh.subscribe(ns + "path", 10, &Log<nav_msgs::Path>::add, &paths));
    subs.push_back(nh.subscribe(ns + "setpoint/pose", 1000, &Log<geometry_msgs::PoseStamped>::add, &poses));
    subs.push_back(nh.subscribe(ns + "setpoint/twist", 1000, &Log<geometry_msgs::TwistStamped>::add, &twists));
  }
};

Topics* topics = nullptr;  // one set for the whole run: the cancel test compares with the mission's

void fill_scene(urp::PlanRequest& req) {
  req.alice = rb::to_point(0, 0, 0);
  req.bob = rb::to_point(2000, 0, 0);
  req.eves = {rb::to_point(1000, 100, 0)};
}

void sleep_until(const ros::Time& t) {
  while (ros::ok() && ros::Time::now() < t) ros::WallDuration(0.01).sleep();
}

double distance(const geometry_msgs::Point& p, const urp::Vec3& q) {
  return std::sqrt((p.x - q.x()) * (p.x - q.x()) + (p.y - q.y()) * (p.y - q.y()) + (p.z - q.z()) * (p.z - q.z()));
}

double speed(const geometry_msgs::TwistStamped& t) {
  return std::hypot(std::hypot(t.twist.linear.x, t.twist.linear.y), t.twist.linear.z);
}

// MAVROS's timing, rebuilt here from its plugin (setpoint_trajectory.cpp): on receipt it waits
// points[0].time_from_start, sends point 0, then waits points[k].time_from_start before point
// k + 1. So point k goes out at receipt + tfs[0] + sum_{i<k} tfs[i].
std::vector<ros::Time> mavros_send_times(const Trajectory& m, const ros::Time& receipt) {
  std::vector<ros::Time> t;
  if (m.points.empty()) return t;
  ros::Time at = receipt + m.points[0].time_from_start;
  for (const auto& pt : m.points) {
    t.push_back(at);
    at += pt.time_from_start;
  }
  return t;
}

TEST(Setpoints, AReplannedMissionFlownAsMavrosWould) {
  ros::NodeHandle nh;
  ros::ServiceClient plan_client = nh.serviceClient<urp::PlanRelay>("/uav_relay_planner/plan_relay");
  ASSERT_TRUE(plan_client.waitForExistence(ros::Duration(60.0)));
  urp::PlanRelay srv;
  urp::PlanRequest& req = srv.request.request;
  fill_scene(req);
  req.start = urp::PlanRequest::ENDPOINT_FIXED;
  req.start_point = rb::to_point(1700, -100, 0);
  req.end = urp::PlanRequest::ENDPOINT_FIXED;
  req.end_point = rb::to_point(1800, -100, 0);
  req.mode = urp::PlanRequest::MODE_AO;
  req.overrides = {"horizon_s: 16", "slot_s: 0.5"};
  req.mission_start = ros::Time::now() + ros::Duration(2.0);
  ASSERT_TRUE(plan_client.call(srv));
  ASSERT_TRUE(srv.response.success) << srv.response.message;
  const urp::RelayPlan first = srv.response.plan;
  ASSERT_EQ(first.header.stamp, req.mission_start);
  const urp::Scenario flown = rb::scenario_from_msg(first);
  ASSERT_EQ(flown.vehicle.yaw_policy, urp::YawPolicy::kMotion);
  ASSERT_EQ(flown.vehicle.setpoint_rate_hz, 50.0) << "config/quadrotor.yaml is planner.launch's default";
  const ros::Time start = first.header.stamp;

  // Replan at mission time 4 s: the splice comes ~replan_lead_time_s (3 s) later.
  sleep_until(start + ros::Duration(4.0));
  ros::ServiceClient replan_client = nh.serviceClient<urp::Replan>("/uav_relay_planner/replan");
  ASSERT_TRUE(replan_client.waitForExistence(ros::Duration(10.0)));
  urp::Replan rsrv;
  rsrv.request.eves = {rb::to_point(1760, -220, 0)};  // just south of the path: the rest of it moves away
  ASSERT_TRUE(replan_client.call(rsrv));
  ASSERT_TRUE(rsrv.response.success) << rsrv.response.message;
  const urp::RelayPlan second = rsrv.response.plan;
  ASSERT_EQ(second.header.stamp, start);
  const double splice_s = second.valid_from_s;
  ASSERT_GT(splice_s, 4.0);
  const urp::FlightReference old_ref = rb::reference_from_msg(first), new_ref = rb::reference_from_msg(second);
  const double end_s = new_ref.duration_s();
  sleep_until(start + ros::Duration(end_s + 1.5));
  // On a loaded machine this process may lag behind the stream: wait until the hold after the end
  // has arrived here (at most 10 s more).
  const ros::WallTime lag_deadline = ros::WallTime::now() + ros::WallDuration(10.0);
  while (ros::WallTime::now() < lag_deadline) {
    const auto got = topics->poses.get();
    if (!got.empty() && got.back().header.stamp >= start + ros::Duration(end_s + 1.0)) break;
    ros::WallDuration(0.05).sleep();
  }

  // The stream, as MAVROS's setpoint_position / setpoint_velocity plugins take it.
  const std::vector<geometry_msgs::PoseStamped> poses = topics->poses.get();
  const std::vector<geometry_msgs::TwistStamped> twists = topics->twists.get();
  ASSERT_GT(poses.size(), 100u);
  const double period_s = 1.0 / flown.vehicle.setpoint_rate_hz;
  const double seen_s = (poses.back().header.stamp - poses.front().header.stamp).toSec();
  const double rate_hz = (poses.size() - 1) / seen_s;
  double worst_gap_s = 0.0, worst_excess_m = -1e9, worst_off_m = 0.0, changed_m = 0.0;
  int before = 0, after_end = 0, after_splice = 0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const auto& p = poses[i].pose.position;
    const double t = (poses[i].header.stamp - start).toSec();
    if (i > 0) {
      const double dt = (poses[i].header.stamp - poses[i - 1].header.stamp).toSec();
      worst_gap_s = std::max(worst_gap_s, dt);
      const auto& q = poses[i - 1].pose.position;
      const double step = std::sqrt((p.x - q.x) * (p.x - q.x) + (p.y - q.y) * (p.y - q.y) + (p.z - q.z) * (p.z - q.z));
      worst_excess_m = std::max(worst_excess_m, step - (first.max_speed_mps * dt + 0.01));
    }
    if (t < 0.0) {
      ++before;
      EXPECT_LT(distance(p, old_ref.position(0.0)), 1e-9) << "no hold at the start at t = " << t;
      EXPECT_NEAR(p.x, 1700.0, 1e-9);
    } else if (t > end_s) {
      ++after_end;
      EXPECT_LT(distance(p, new_ref.position(end_s)), 1e-9) << "no hold at the end at t = " << t;
      EXPECT_NEAR(p.x, 1800.0, 1e-6);
    } else {
      const urp::FlightReference& ref = t < splice_s ? old_ref : new_ref;
      worst_off_m = std::max(worst_off_m, distance(p, ref.position(t)));
      if (t >= splice_s) {
        ++after_splice;
        changed_m = std::max(changed_m, (new_ref.position(t) - old_ref.position(t)).norm());
      }
    }
  }
  int moving_holds = 0;
  for (const auto& tw : twists) {
    const double t = (tw.header.stamp - start).toSec();
    if ((t < 0.0 || t > end_s) && (speed(tw) != 0.0 || tw.twist.angular.z != 0.0)) ++moving_holds;
  }
  std::printf("[ setpoints ] %zu poses at %.2f Hz (worst gap %.3f s), %d before the start, %d after the end; "
              "splice at %.2f s, %d after it, the plans up to %.1f m apart there; worst step excess %.4f m; "
              "worst distance from the running reference %.2e m\n",
              poses.size(), rate_hz, worst_gap_s, before, after_end, splice_s, after_splice, changed_m,
              worst_excess_m, worst_off_m);
  RecordProperty("setpoint_rate_hz", std::to_string(rate_hz));
  RecordProperty("worst_step_excess_m", std::to_string(worst_excess_m));
  EXPECT_GE(rate_hz, 20.0);
  EXPECT_LT(worst_gap_s, 0.5) << "PX4 offboard drops out after 0.5 s without a setpoint";
  EXPECT_GE(before, 20) << "no hold before the mission start";
  EXPECT_GE(after_end, 20) << "no hold after the end";
  EXPECT_GE(after_splice, 20);
  EXPECT_GT(changed_m, 1.0) << "the replan did not change the path: the splice test is void";
  EXPECT_LE(worst_excess_m, 0.0) << "a setpoint step larger than max_speed * dt + 1 cm";
  EXPECT_LT(worst_off_m, 1e-6) << "a setpoint off the running plan's reference";
  EXPECT_EQ(moving_holds, 0) << "a hold with a non-zero velocity";

  // ~trajectory: the fresh plan from its mission start, the replan from its splice (anytime: a
  // first plan for the splice, maybe an improved one after it; the last is the one flown).
  std::vector<Trajectory> all_trajs = topics->trajectories.get();
  ASSERT_GE(all_trajs.size(), 2u);
  ASSERT_LE(all_trajs.size(), 3u) << "the fresh plan, a first plan for the splice and at most one improved one";
  for (std::size_t k = 1; k < all_trajs.size(); ++k)
    EXPECT_NEAR((all_trajs[k].header.stamp - start).toSec(), splice_s, 1e-6) << "replan " << k << " is not at the splice";
  const std::vector<Trajectory> trajs = {all_trajs.front(), all_trajs.back()};
  EXPECT_EQ(trajs[0].header.stamp, start);
  EXPECT_NEAR((trajs[1].header.stamp - start).toSec(), splice_s, 1e-6) << "the replan's trajectory is not at the splice";
  for (const Trajectory& tr : trajs) {
    ASSERT_FALSE(tr.points.empty());
    EXPECT_EQ(tr.points[0].time_from_start.toSec(), 0.0);
    ASSERT_EQ(tr.points[0].accelerations.size(), 1u);
    EXPECT_NEAR(tr.points[1].time_from_start.toSec(), period_s, 1e-6);
  }
  const auto& first_new = trajs[1].points[0].transforms[0].translation;
  EXPECT_LT(std::hypot(first_new.x - old_ref.position(splice_s).x(), first_new.y - old_ref.position(splice_s).y()), 1e-6)
      << "the replan's first point is not where the running plan is at the splice";
  EXPECT_NEAR(trajs[1].points.back().time_from_start.toSec(), end_s - splice_s, 1e-6);

  // ~mavros_trajectory, played as MAVROS plays it from its receipt.
  // MAVROS gets the fresh plan and the replan it flies (a first plan for the splice that an improved
  // one replaced before its release time is never released).
  std::vector<Trajectory> mav = topics->mavros.get();
  std::vector<ros::Time> got_at = topics->mavros.times();
  ASSERT_GE(mav.size(), 2u);
  mav = {mav.front(), mav.back()};
  got_at = {got_at.front(), got_at.back()};
  for (std::size_t m = 0; m < mav.size(); ++m) {
    const Trajectory& tr = trajs[m];
    ASSERT_FALSE(mav[m].points.empty());
    // The running sum of intervals from the stamp is the mission time of each point.
    const std::size_t off = static_cast<std::size_t>(std::lround((mav[m].header.stamp - tr.header.stamp).toSec() / period_s));
    ASSERT_EQ(mav[m].points.size() + off, tr.points.size());
    ros::Time due = mav[m].header.stamp;
    double worst_s = 0.0;
    for (std::size_t k = 0; k < mav[m].points.size(); ++k) {
      const ros::Time mission = tr.header.stamp + tr.points[k + off].time_from_start;
      worst_s = std::max(worst_s, std::abs((due - mission).toSec()));
      EXPECT_EQ(mav[m].points[k].transforms[0].translation.x, tr.points[k + off].transforms[0].translation.x);
      due += mav[m].points[k].time_from_start;
    }
    EXPECT_LT(worst_s, 1e-6) << "MAVROS timing of ~mavros_trajectory " << m << " is off the mission clock";
    // And its receipt: MAVROS sends point 0 one interval after it, so it must come at stamp - interval.
    const std::vector<ros::Time> sent = mavros_send_times(mav[m], got_at[m]);
    const double late_s = (sent.front() - mav[m].header.stamp).toSec();
    std::printf("[ setpoints ] ~mavros_trajectory %zu: %zu points from mission time %.2f s (offset %zu), clock "
                "error %.2e s; MAVROS would send point 0 %.3f s late\n",
                m, mav[m].points.size(), (mav[m].header.stamp - start).toSec(), off, worst_s, late_s);
    EXPECT_LT(std::abs(late_s), 0.1) << "~mavros_trajectory " << m << " was not released on time";
  }
  EXPECT_NEAR((mav[1].header.stamp - start).toSec(), splice_s, 1e-6);
}

// A cancelled plan goes back in the action result only: nothing new on the topics, and the stream
// still holds at the end of the mission flown above.
TEST(Setpoints, ACancelledPlanIsNeverPublished) {
  using Client = actionlib::SimpleActionClient<urp::PlanRelayAction>;
  Client client("/uav_relay_planner/plan_action", true);
  ASSERT_TRUE(client.waitForServer(ros::Duration(60.0)));
  const std::size_t plans = topics->plans.size(), trajs = topics->trajectories.size(),
                    paths = topics->paths.size(), mav = topics->mavros.size();
  ASSERT_GE(plans, 1u);
  const geometry_msgs::Point held = topics->poses.get().back().pose.position;

  urp::PlanRelayGoal goal;
  fill_scene(goal.request);
  goal.request.mode = urp::PlanRequest::MODE_AO;
  // N = 1000 without the acceleration limit: feasible iterates come quickly, the solve runs on.
  goal.request.overrides = {"max_speed_mps: 50", "max_accel_mps2: null", "horizon_s: 100", "slot_s: 0.1",
                            "solver.max_outer_iterations: 1000", "solver.max_inner_iterations: 1000"};
  std::atomic<int> feasible_seen{0};
  client.sendGoal(goal, Client::SimpleDoneCallback(), Client::SimpleActiveCallback(),
                  [&](const urp::PlanRelayFeedbackConstPtr& fb) {
                    if (fb->iterate.feasible) ++feasible_seen;
                  });
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
  while (feasible_seen < 3 && ros::WallTime::now() < deadline) ros::WallDuration(0.005).sleep();
  ASSERT_GE(feasible_seen, 3) << "no feasible iterate within 60 s";
  client.cancelGoal();
  ASSERT_TRUE(client.waitForResult(ros::Duration(60.0)));
  EXPECT_EQ(client.getState(), actionlib::SimpleClientGoalState::PREEMPTED);
  const auto result = client.getResult();
  ASSERT_TRUE(result);
  EXPECT_EQ(result->plan.status, "cancelled") << result->message;
  EXPECT_TRUE(result->success && result->plan.feasible) << "a feasible cancelled plan is what must not be flown";
  ros::WallDuration(1.0).sleep();  // anything published would have arrived by now
  EXPECT_EQ(topics->plans.size(), plans) << "a cancelled plan was published on ~plan";
  EXPECT_EQ(topics->trajectories.size(), trajs) << "... on ~trajectory";
  EXPECT_EQ(topics->paths.size(), paths) << "... on ~path";
  EXPECT_EQ(topics->mavros.size(), mav) << "... on ~mavros_trajectory";
  const geometry_msgs::Point now = topics->poses.get().back().pose.position;
  EXPECT_LT(std::hypot(now.x - held.x, now.y - held.y), 1e-9) << "the setpoints left the mission for a cancelled plan";
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "setpoints_test");
  ros::AsyncSpinner spinner(4);
  spinner.start();
  Topics t;
  topics = &t;
  ros::WallDuration(1.0).sleep();  // connect before anything is published
  const int rc = RUN_ALL_TESTS();
  topics = nullptr;
  return rc;
}
