// rostest client for replanning on planner_node (replan.test): the paper mission replayed half
// way, then Eve moves 300 m toward the remaining path. Claims, checked on the published messages
// with the core's evaluator: the new plan starts within one slot's move of the UAV (relay_sim's
// state) at the splice, relay_sim flies the new plan after valid_from_s, the whole mission (flown
// part + new plan) satisfies every constraint across the splice, and its secrecy against the new
// Eve is at least that of keeping the old plan.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <cmath>
#include <cstdio>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "uav_relay_planner/EveEstimates.h"
#include "uav_relay_planner/PlanRelay.h"
#include "uav_relay_planner/RelayPlan.h"
#include "uav_relay_planner/RelayState.h"
#include "uav_relay_planner/Replan.h"
#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/io/scenario_schema.h"
#include "uav_relay_planner/ros/conversions.h"
#include "uav_relay_planner/ros/replay.h"

namespace urp = uav_relay_planner;
namespace rb = uav_relay_planner::ros_bridge;

namespace {

template <typename Msg>
struct Latest {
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

bool is_replan(const urp::RelayPlan& p) { return p.status_message.find("resumed at slot") != std::string::npos; }

urp::PlanRelay::Response plan_paper(const std::vector<std::string>& overrides = {}, const std::vector<double>& radii_m = {}) {
  ros::NodeHandle nh;
  ros::ServiceClient client = nh.serviceClient<urp::PlanRelay>("/uav_relay_planner/plan_relay");
  EXPECT_TRUE(client.waitForExistence(ros::Duration(60.0)));
  urp::PlanRelay srv;
  urp::PlanRequest& req = srv.request.request;
  req.alice = rb::to_point(0, 0, 0);
  req.bob = rb::to_point(2000, 0, 0);
  req.eves = {rb::to_point(1000, 100, 0)};
  req.eve_uncertainty_radius_m = radii_m;
  req.overrides = overrides;
  req.mode = urp::PlanRequest::MODE_AO;  // a replan in the running plan's mode: AO takes well under the lead time
  EXPECT_TRUE(client.call(srv));
  return srv.response;
}

urp::Replan::Response call_replan(const std::vector<geometry_msgs::Point>& eves) {
  ros::NodeHandle nh;
  ros::ServiceClient client = nh.serviceClient<urp::Replan>("/uav_relay_planner/replan");
  EXPECT_TRUE(client.waitForExistence(ros::Duration(60.0)));
  urp::Replan srv;
  srv.request.eves = eves;
  EXPECT_TRUE(client.call(srv));
  return srv.response;
}

// Eve moved `distance_m` toward the nearest slot of `plan` from slot `from` on.
geometry_msgs::Point moved_toward(const geometry_msgs::Point& eve, const urp::RelayPlan& plan, int from,
                                  double distance_m) {
  geometry_msgs::Point nearest = plan.positions[from];
  auto d = [&](const geometry_msgs::Point& q) { return std::hypot(q.x - eve.x, q.y - eve.y); };
  for (size_t n = from; n < plan.positions.size(); ++n)
    if (d(plan.positions[n]) < d(nearest)) nearest = plan.positions[n];
  const double f = distance_m / d(nearest);
  return rb::to_point(eve.x + f * (nearest.x - eve.x), eve.y + f * (nearest.y - eve.y), eve.z);
}

TEST(Replan, RefusedWithoutARunningMission) {
  const urp::Replan::Response r = call_replan({});
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("no running mission"), std::string::npos) << r.message;
}

TEST(Replan, EveMovesTowardTheRemainingPathAtHalfTime) {
  ros::NodeHandle nh;
  Latest<urp::RelayPlan> plans;
  Latest<urp::RelayState> states;
  ros::Subscriber plan_sub = nh.subscribe("/uav_relay_planner/plan", 10, &Latest<urp::RelayPlan>::add, &plans);
  ros::Subscriber state_sub = nh.subscribe("/relay_sim/state", 100, &Latest<urp::RelayState>::add, &states);
  ros::Publisher eves_pub = nh.advertise<urp::EveEstimates>("/uav_relay_planner/eves", 1, true);

  const urp::PlanRelay::Response first = plan_paper();
  ASSERT_TRUE(first.success) << first.message;
  const urp::RelayPlan& old = first.plan;

  // Fly to mission time 35 s (the splice is ~replan_lead_time_s = 15 s later: half time).
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
  auto flown_s = [&] {
    const auto got = states.get();
    return got.empty() || got.back().plan_stamp != old.header.stamp ? -1.0 : got.back().t_s;
  };
  while (flown_s() < 35.0 && ros::WallTime::now() < deadline) ros::WallDuration(0.01).sleep();
  ASSERT_GE(flown_s(), 35.0) << "the replay did not reach 35 s";

  // A bad estimate first: ignored, the node lives on.
  urp::EveEstimates bad;
  bad.eves = {rb::to_point(std::nan(""), 0, 0)};
  eves_pub.publish(bad);
  ros::WallDuration(0.2).sleep();

  const int half = static_cast<int>(old.positions.size()) / 2;
  urp::EveEstimates estimate;
  estimate.header.stamp = ros::Time::now();
  estimate.eves = {moved_toward(old.eves[0], old, half, 300.0)};
  eves_pub.publish(estimate);

  std::optional<urp::RelayPlan> replanned;
  while (!replanned && ros::WallTime::now() < deadline) {
    for (const auto& p : plans.get())
      if (is_replan(p)) replanned = p;
    ros::WallDuration(0.01).sleep();
  }
  ASSERT_TRUE(replanned) << "no replanned mission was published";
  // Anytime (issue 21): a first plan for the splice, then better ones for the same splice while it
  // is ahead. Wait until relay_sim is past the splice: the last one published is what it flies.
  while (flown_s() < replanned->valid_from_s + 1.0 && ros::WallTime::now() < deadline) ros::WallDuration(0.01).sleep();
  std::vector<urp::RelayPlan> stages;
  for (const auto& p : plans.get())
    if (is_replan(p) && p.header.stamp == old.header.stamp) stages.push_back(p);
  ASSERT_FALSE(stages.empty());
  EXPECT_EQ(stages.front().plan_stage, "first");
  for (size_t k = 1; k < stages.size(); ++k) {
    EXPECT_EQ(stages[k].plan_stage, "improved");
    EXPECT_EQ(stages[k].valid_from_s, stages[0].valid_from_s) << "an improved plan is for the same splice";
    EXPECT_GT(stages[k].avg_guaranteed_secrecy_rate_bps_hz, stages[k - 1].avg_guaranteed_secrecy_rate_bps_hz)
        << "a later plan for a splice must be better than the one before";
  }
  for (const auto& p : stages) {
    const urp::Evaluation e = urp::evaluate(rb::scenario_from_msg(p), rb::plan_from_msg(p));
    EXPECT_TRUE(e.feasible) << p.plan_stage << ": " << e.violations.worst();
  }
  std::printf("[ anytime ] %zu plan(s) for the splice: first %.6f bps/Hz, last (%s) %.6f bps/Hz\n", stages.size(),
              stages.front().avg_secrecy_rate_bps_hz, stages.back().plan_stage.c_str(), stages.back().avg_secrecy_rate_bps_hz);
  const urp::RelayPlan fresh = stages.back();
  EXPECT_EQ(fresh.header.stamp, old.header.stamp) << "a replan continues the same mission";

  // The message's own scenario has the new Eve; re-evaluate both plans on it.
  const urp::Scenario mission = rb::scenario_from_msg(fresh);
  ASSERT_EQ(mission.eves.size(), 1u);
  EXPECT_NEAR(mission.eves[0].x(), estimate.eves[0].x, 1e-9);
  const urp::Plan whole = rb::plan_from_msg(fresh), kept_old = rb::plan_from_msg(old);
  ASSERT_EQ(whole.slots(), kept_old.slots());
  int kept = 0;  // slots equal to the old plan's, from the start
  while (kept < whole.slots() && whole.position(kept) == kept_old.position(kept) &&
         whole.relay_power_w[kept] == kept_old.relay_power_w[kept] &&
         whole.source_power_w[kept] == kept_old.source_power_w[kept])
    ++kept;
  ASSERT_GT(kept, 0);
  ASSERT_LT(kept, whole.slots());
  const urp::Evaluation ev = urp::evaluate(mission, whole), ev_old = urp::evaluate(mission, kept_old);
  // The switch time is where both plans pass the last kept slot's waypoint.
  EXPECT_NEAR(fresh.valid_from_s, rb::slot_time(fresh, kept - 1), 1e-9) << "valid_from_s is not at the splice";

  // relay_sim: its last state before the switch lies on the old plan, its first one after on the
  // new plan; both plans put the UAV at the same point at the switch (no jump), which is where the
  // UAV is at the splice.
  const double switch_s = fresh.valid_from_s;
  std::optional<urp::RelayState> before, after;
  while (!after && ros::WallTime::now() < deadline) {
    for (const auto& st : states.get()) {
      if (st.plan_stamp != old.header.stamp) continue;
      if (st.t_s < switch_s) before = st;
      if (st.t_s >= switch_s + 0.5 * mission.slot_s && !after) after = st;
    }
    ros::WallDuration(0.01).sleep();
  }
  ASSERT_TRUE(before && after) << "relay_sim sent no state around the splice";
  auto off_m = [&](const urp::RelayPlan& p, const urp::RelayState& st) {
    const geometry_msgs::Point q = rb::position_at(p, st.t_s);
    return std::hypot(q.x - st.position.x, q.y - st.position.y);
  };
  const geometry_msgs::Point old_at = rb::position_at(old, switch_s), new_at = rb::position_at(fresh, switch_s);
  const urp::Vec2 uav(old_at.x, old_at.y);
  const double jump_m = std::hypot(new_at.x - old_at.x, new_at.y - old_at.y);
  const double start_distance_m = (whole.position(kept) - uav).norm();
  std::printf("[ replan ] ROS: Eve (%.1f, %.1f) -> (%.1f, %.1f); %d slots kept, relay_sim switches at %.1f s; the "
              "UAV there (%.1f, %.1f), the plans %.3g m apart; new plan start %.3f m from it (one slot's move V = "
              "%.1f m); relay_sim at t = %.2f s %.3g m off the old plan, at t = %.2f s %.3g m off the new (%.3f m off "
              "the old); whole mission: worst violation %.2e (%s); against the new Eve: keeping the old plan %.6f "
              "bps/Hz (%s), replanned %.6f bps/Hz\n",
              old.eves[0].x, old.eves[0].y, mission.eves[0].x(), mission.eves[0].y(), kept, switch_s, uav.x(), uav.y(),
              jump_m, start_distance_m, mission.step_m(), before->t_s, off_m(old, *before), after->t_s,
              off_m(fresh, *after), off_m(old, *after), ev.max_violation, ev.feasible ? "feasible" : "infeasible",
              ev_old.avg_secrecy_rate_bps_hz, ev_old.feasible ? "feasible" : "infeasible", ev.avg_secrecy_rate_bps_hz);
  RecordProperty("start_distance_m", std::to_string(start_distance_m));
  RecordProperty("whole_mission_max_violation", std::to_string(ev.max_violation));
  RecordProperty("old_plan_avg_secrecy_rate_bps_hz", std::to_string(ev_old.avg_secrecy_rate_bps_hz));
  RecordProperty("replanned_avg_secrecy_rate_bps_hz", std::to_string(ev.avg_secrecy_rate_bps_hz));
  EXPECT_NEAR(kept * mission.slot_s, 50.0, 5.0) << "the splice is not near half time";
  EXPECT_LT(jump_m, 1e-6) << "the UAV jumps at the switch";
  EXPECT_LE(start_distance_m, mission.step_m() * (1.0 + 1e-6)) << "the new plan jumps away from the UAV";
  EXPECT_LT(off_m(old, *before), 1e-6) << "relay_sim left the old plan before valid_from_s";
  EXPECT_LT(off_m(fresh, *after), 1e-6) << "relay_sim did not switch to the new plan after valid_from_s";
  EXPECT_TRUE(ev.feasible) << "whole mission violates " << ev.violations.worst() << " by " << ev.max_violation;
  EXPECT_TRUE(fresh.feasible);
  EXPECT_GE(ev.secrecy_rate_bits_per_hz, ev_old.secrecy_rate_bits_per_hz - 1e-9);
  EXPECT_NEAR(ev.avg_secrecy_rate_bps_hz, fresh.avg_secrecy_rate_bps_hz, 1e-9);

  // An explicit call on the same picture: the node answers and the mission stays feasible.
  const urp::Replan::Response again = call_replan({});
  EXPECT_TRUE(again.success || again.message.find("splice") != std::string::npos) << again.message;
  if (again.success) {
    EXPECT_GE(again.plan.avg_secrecy_rate_bps_hz, fresh.avg_secrecy_rate_bps_hz - 1e-9);
  }
}

// Issue 20 (2): an ~eves estimate belongs to the mission it was sent for. Mission A gets an
// estimate (Eve at (1000, -2000): it replans A); mission B is planned with its eve at (1700, -60);
// a plain ~replan of B (no eves) must replan B against B's eve, not A's estimate.
TEST(Replan, AnotherMissionsEstimateIsNotUsed) {
  ros::NodeHandle nh;
  Latest<urp::RelayPlan> plans;
  ros::Subscriber plan_sub = nh.subscribe("/uav_relay_planner/plan", 10, &Latest<urp::RelayPlan>::add, &plans);
  ros::Publisher eves_pub = nh.advertise<urp::EveEstimates>("/uav_relay_planner/eves", 1, true);
  const urp::PlanRelay::Response a = plan_paper();
  ASSERT_TRUE(a.success) << a.message;
  urp::EveEstimates estimate;
  estimate.eves = {rb::to_point(1000, -2000, 0)};
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
  while (eves_pub.getNumSubscribers() == 0 && ros::WallTime::now() < deadline) ros::WallDuration(0.01).sleep();
  eves_pub.publish(estimate);
  // The node heard it: A is replanned against it (a 2100 m move).
  bool heard = false;
  while (!heard && ros::WallTime::now() < deadline) {
    for (const auto& p : plans.get())
      if (is_replan(p) && p.header.stamp == a.plan.header.stamp && !p.eves.empty() && p.eves[0].y == -2000.0)
        heard = true;
    ros::WallDuration(0.01).sleep();
  }
  ASSERT_TRUE(heard) << "mission A was not replanned on its estimate";

  ros::ServiceClient client = nh.serviceClient<urp::PlanRelay>("/uav_relay_planner/plan_relay");
  urp::PlanRelay srv;
  urp::PlanRequest& req = srv.request.request;
  req.alice = rb::to_point(0, 0, 0);
  req.bob = rb::to_point(2000, 0, 0);
  req.eves = {rb::to_point(1700, -60, 0)};
  req.mode = urp::PlanRequest::MODE_AO;
  ASSERT_TRUE(client.call(srv));
  ASSERT_TRUE(srv.response.success) << srv.response.message;
  ASSERT_NE(srv.response.plan.header.stamp, a.plan.header.stamp);

  const urp::Replan::Response b = call_replan({});
  ASSERT_EQ(b.plan.eves.size(), 1u) << b.message;
  EXPECT_EQ(b.plan.eves[0].x, 1700.0) << "mission B was replanned against mission A's estimate: " << b.message;
  EXPECT_EQ(b.plan.eves[0].y, -60.0);
}

// Issue 21 item 2: a burst of estimates coalesces. 50 estimates at 50 Hz, each moving Eve 60 m
// farther (every one a replan on its own): at most one replan runs at a time, the ones waiting
// are replaced by newer ones, and the newest estimate is the one the mission ends up planned for.
// Before, each estimate blocked a spinner thread for its own replan and the subscriber queue (10)
// dropped the rest: a dozen replans, the newest estimate possibly lost.
TEST(Replan, ABurstOfEstimatesCoalescesAndTheNewestWins) {
  ros::NodeHandle nh;
  Latest<urp::RelayPlan> plans;
  ros::Subscriber plan_sub = nh.subscribe("/uav_relay_planner/plan", 100, &Latest<urp::RelayPlan>::add, &plans);
  ros::Publisher eves_pub = nh.advertise<urp::EveEstimates>("/uav_relay_planner/eves", 100);
  const urp::PlanRelay::Response mission = plan_paper();
  ASSERT_TRUE(mission.success) << mission.message;
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
  while (eves_pub.getNumSubscribers() == 0 && ros::WallTime::now() < deadline) ros::WallDuration(0.01).sleep();
  auto eve_of = [](int k) { return rb::to_point(100.0 + 60.0 * k, -300.0, 0.0); };
  const int burst = 50;
  for (int k = 0; k < burst; ++k) {
    urp::EveEstimates estimate;
    estimate.header.stamp = ros::Time::now();
    estimate.eves = {eve_of(k)};
    eves_pub.publish(estimate);
    ros::WallDuration(0.02).sleep();  // 50 Hz
  }
  const geometry_msgs::Point newest = eve_of(burst - 1);
  auto replans = [&] {
    std::vector<urp::RelayPlan> out;
    for (const auto& p : plans.get())
      if (is_replan(p) && p.header.stamp == mission.plan.header.stamp) out.push_back(p);
    return out;
  };
  bool planned_for_newest = false;
  while (!planned_for_newest && ros::WallTime::now() < deadline) {
    const auto got = replans();
    planned_for_newest = !got.empty() && got.back().eves.size() == 1 && got.back().eves[0].x == newest.x &&
                         got.back().eves[0].y == newest.y;
    ros::WallDuration(0.02).sleep();
  }
  ros::WallDuration(2.0).sleep();  // nothing more is coming: the newest was the last
  const auto got = replans();
  ASSERT_FALSE(got.empty()) << "no replan was published for the burst";
  EXPECT_TRUE(planned_for_newest) << "the mission's last replan is for Eve at (" << got.back().eves[0].x << ", "
                                  << got.back().eves[0].y << "), not the newest estimate (" << newest.x << ", "
                                  << newest.y << ")";
  // 1 s of burst, ~replan_min_interval_s 0.5: about 3 replans (the first at once, one per interval),
  // each publishing a first plan and maybe an improved one (anytime).
  size_t firsts = 0;
  for (const auto& p : got) firsts += p.plan_stage == "first";
  EXPECT_LE(firsts, 5u) << firsts << " replans for one 1 s burst: estimates were not coalesced";
  for (const auto& p : got) {
    const urp::Evaluation ev = urp::evaluate(rb::scenario_from_msg(p), rb::plan_from_msg(p));
    EXPECT_TRUE(ev.feasible) << ev.violations.worst();
  }
  std::printf("[ burst ] %d estimates at 50 Hz: %zu replans (%zu plans published), the last for the newest estimate: %s\n",
              burst, firsts, got.size(), planned_for_newest ? "yes" : "no");
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "replan_test");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}

// Issue 19 item 2: a replan keeps the running mission whole. A plan with overrides on several kinds
// of key (solver settings, a zone and its clearance, the acceleration limit, an uncertainty
// radius, an OMPL seed), replanned: the replan's scenario and solver settings are the request's,
// key by key (before, the node rebuilt the mission from message fields and its own defaults).
TEST(Replan, AReplanKeepsEveryKeyAndSolverSettingTheRequestSet) {
  const urp::PlanRelay::Response planned_res =
      plan_paper({"solver.max_outer_iterations: 7", "solver.relative_tolerance: 0.002", "solver.ipopt_tolerance: 1e-7",
                  "no_fly_zones: [{center: [700, -420], radius_m: 60}]", "clearance_m: 5", "max_accel_mps2: 30",
                  "initial_path.seed: 4", "bandwidth_hz: 2e7"},
                 {25.0});
  ASSERT_TRUE(planned_res.success) << planned_res.message;
  const rb::Mission planned = rb::mission_from_msg(planned_res.plan);
  ASSERT_EQ(planned.options.max_outer_iterations, 7) << "the request's solver setting is in the plan";

  const urp::Replan::Response r = call_replan({});
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_EQ(r.plan.header.stamp, planned_res.plan.header.stamp) << "a replan of the same mission";
  const rb::Mission replanned = rb::mission_from_msg(r.plan);
  std::string diff;
  EXPECT_TRUE(urp::same_settings({planned.scenario, planned.options}, {replanned.scenario, replanned.options}, &diff))
      << "a key or solver setting was lost on replan: " << diff;
  ASSERT_TRUE(replanned.scenario.max_accel_mps2);
  EXPECT_EQ(*replanned.scenario.max_accel_mps2, 30.0);
  EXPECT_EQ(replanned.scenario.eve_uncertainty_m, std::vector<double>{25.0});
  EXPECT_EQ(replanned.options.initial_path.seed, 4u);
  const urp::Evaluation e = urp::evaluate(replanned.scenario, rb::plan_from_msg(r.plan));
  EXPECT_TRUE(e.feasible) << "the replanned mission under the kept keys: " << e.violations.worst();
}
