// rostest client for planner_node's ~plan service (planner_service.test).
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <roscpp/GetLoggers.h>
#include <roscpp/SetLoggerLevel.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <chrono>
#include <future>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "uav_relay_planner/PlanRelay.h"
#include "uav_relay_planner/Replan.h"
#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/ros/conversions.h"
#include "uav_relay_planner/io/scenario_io.h"

namespace urp = uav_relay_planner;
namespace rb = uav_relay_planner::ros_bridge;

namespace {

const char* kService = "/uav_relay_planner/plan_relay";

std::string paper_yaml() { return std::string(UAV_RELAY_TEST_SOURCE_DIR) + "/config/paper.yaml"; }

urp::PlanRequest paper_nodes() {
  urp::PlanRequest r;
  r.alice = rb::to_point(0, 0, 0);
  r.bob = rb::to_point(2000, 0, 0);
  r.eves.push_back(rb::to_point(1000, 100, 0));
  return r;
}

urp::PlanRelay::Response call(urp::PlanRequest req) {
  ros::NodeHandle nh;
  ros::ServiceClient client = nh.serviceClient<urp::PlanRelay>(kService);
  EXPECT_TRUE(client.waitForExistence(ros::Duration(60.0))) << kService << " did not appear";
  urp::PlanRelay srv;
  srv.request.request = std::move(req);
  EXPECT_TRUE(client.call(srv)) << "the service call itself failed (node down?)";
  return srv.response;
}

void expect_rel(double actual, double expected, double rel, const std::string& what) {
  EXPECT_LE(std::abs(actual - expected), rel * std::max(1.0, std::abs(expected)))
      << what << ": " << actual << " vs " << expected;
}

// The service's plan against the core's result on the same scenario, to 1e-6 relative.
void expect_same_plan(const urp::RelayPlan& m, const urp::SolveResult& r, const std::string& what) {
  EXPECT_EQ(m.status, urp::to_string(r.status)) << what;
  expect_rel(m.avg_secrecy_rate_bps_hz, r.evaluation.avg_secrecy_rate_bps_hz, 1e-6, what + " avg rate");
  expect_rel(m.secrecy_rate_bits_per_hz, r.evaluation.secrecy_rate_bits_per_hz, 1e-6, what + " rate sum");
  ASSERT_EQ(static_cast<int>(m.positions.size()), r.plan.slots()) << what;
  for (int n = 0; n < r.plan.slots(); ++n) {
    expect_rel(m.positions[n].x, r.plan.x_m[n], 1e-6, what + " x");
    expect_rel(m.positions[n].y, r.plan.y_m[n], 1e-6, what + " y");
    expect_rel(m.relay_power_w[n], r.plan.relay_power_w[n], 1e-6, what + " relay power");
    expect_rel(m.source_power_w[n], r.plan.source_power_w[n], 1e-6, what + " source power");
  }
}

// Re-evaluates the received plan with the evaluator, from the message alone.
void expect_passes_evaluator(const urp::RelayPlan& m) {
  const urp::Evaluation e = urp::evaluate(rb::scenario_from_msg(m), rb::plan_from_msg(m));
  EXPECT_TRUE(e.feasible) << "max violation " << e.max_violation << " (" << e.violations.worst() << ")";
  EXPECT_LE(e.max_violation, urp::kFeasibilityTolerance);
  expect_rel(e.avg_secrecy_rate_bps_hz, m.avg_secrecy_rate_bps_hz, 1e-12, "re-evaluated avg rate");
}

// The UAV (map -> base_link, REP-105) at `at`, 100 m up, level.
void send_uav_pose(tf2_ros::StaticTransformBroadcaster& tf, const urp::Vec2& at, double z_m = 100.0) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = ros::Time::now();
  t.header.frame_id = "map";
  t.child_frame_id = "base_link";
  t.transform.translation.x = at.x();
  t.transform.translation.y = at.y();
  t.transform.translation.z = z_m;
  t.transform.rotation.w = 1;
  tf.sendTransform(t);
}

}  // namespace

// The paper's scenario (N = 200): a request with only the nodes, every other field 0 = the
// defaults from config/paper.yaml, against the core's plan_relay() on config/paper.yaml, which is
// what `relay_plan --config config/paper.yaml` computes. Both solves run at once (two processes)
// to save wall time. If the solver ever gets too slow for the rostest time limit, cap the AO
// iterations here (both sides), e.g. kPaperOuterIterations = 3; 0 keeps the scenario's cap.
constexpr int kPaperOuterIterations = 0;

TEST(PlannerService, PaperScenarioMatchesTheCore) {
  auto core = std::async(std::launch::async, [] {
    urp::Scenario s;
    urp::PlannerOptions o;
    urp::load_scenario_file(paper_yaml(), s, o);
    if (kPaperOuterIterations > 0) o.max_outer_iterations = kPaperOuterIterations;
    return urp::plan_relay(s, o, urp::default_plan_mode());
  });
  urp::PlanRequest req = paper_nodes();
  if (kPaperOuterIterations > 0) req.overrides.push_back("solver.max_outer_iterations: " + std::to_string(kPaperOuterIterations));
  const urp::PlanRelay::Response res = call(req);
  const urp::SolveResult expected = core.get();
  ASSERT_TRUE(expected.success());
  EXPECT_TRUE(res.success) << res.message;
  EXPECT_EQ(res.plan.mode, urp::to_string(urp::default_plan_mode()));
  EXPECT_EQ(res.plan.positions.size(), 200u);
  EXPECT_EQ(res.plan.header.frame_id, "map");
  EXPECT_TRUE(res.plan.fixed_start && res.plan.fixed_end);
  expect_same_plan(res.plan, expected, "paper");
  expect_passes_evaluator(res.plan);
  EXPECT_EQ(res.history.size(), expected.history.size());
  ASSERT_FALSE(res.history.empty());
  EXPECT_EQ(res.history.front().stage, "initial");
}

TEST(PlannerService, BadRequestsNameTheFieldAndTheNodeKeepsAnswering) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    const char* what;
    const char* field;
    std::function<void(urp::PlanRequest&)> edit;
  };
  const std::vector<Case> cases = {
      {"NaN slot", "slot_s", [&](urp::PlanRequest& r) { r.overrides.push_back(rb::override_line("slot_s", nan)); }},
      {"NaN node", "bob", [&](urp::PlanRequest& r) { r.bob.y = nan; }},
      {"infinite horizon", "horizon_s",
       [](urp::PlanRequest& r) { r.overrides.push_back(rb::override_line("horizon_s", std::numeric_limits<double>::infinity())); }},
      {"negative budget", "relay_power_dbm", [](urp::PlanRequest& r) { r.overrides.push_back(rb::override_line("relay_power_dbm", -500)); }},
      {"negative speed", "max_speed_mps", [](urp::PlanRequest& r) { r.overrides.push_back(rb::override_line("max_speed_mps", -50)); }},
      {"zero slots", "slot_s", [](urp::PlanRequest& r) { r.overrides.push_back(rb::override_line("slot_s", 400)); }},
      {"too many slots", "slot_s", [](urp::PlanRequest& r) { r.overrides.push_back(rb::override_line("slot_s", 1e-4)); }},
      {"endpoints too far apart", "start/end",
       [](urp::PlanRequest& r) {
         r.start = r.end = urp::PlanRequest::ENDPOINT_FIXED;
         r.start_point = rb::to_point(0, 0, 0);
         r.end_point = rb::to_point(50000, 0, 0);
       }},
      {"no eavesdropper", "eves", [](urp::PlanRequest& r) { r.eves.clear(); }},
      {"too many eavesdroppers", "eves", [](urp::PlanRequest& r) { r.eves.resize(17); }},
      {"unknown mode", "mode", [](urp::PlanRequest& r) { r.mode = "teleport"; }},
      {"unknown endpoint choice", "end", [](urp::PlanRequest& r) { r.end = 7; }},
      {"override of a request field", "overrides[0]", [](urp::PlanRequest& r) { r.overrides = {"bob: [0, 0, 0]"}; }},
      {"request in another frame", "header.frame_id", [](urp::PlanRequest& r) { r.header.frame_id = "odom"; }},
      {"zone without a radius", "no_fly_zones[1]", [](urp::PlanRequest& r) {
         r.overrides = {"no_fly_zones: [{center: [0, 500], radius_m: 10}, {center: [0, 900]}]"};
       }},
      {"start inside a zone", "start", [](urp::PlanRequest& r) {
         r.overrides = {"no_fly_zones: [{center: [200, -100], radius_m: 30}]"};  // the default start
       }},
      {"negative iteration cap", "max_outer_iterations",
       [](urp::PlanRequest& r) { r.overrides.push_back(rb::override_line("solver.max_outer_iterations", -1)); }},
      {"negative time limit", "time_limit_s", [](urp::PlanRequest& r) { r.overrides.push_back(rb::override_line("solver.time_limit_s", -3)); }},
      {"altitude below a node", "altitude_m", [](urp::PlanRequest& r) { r.eves[0].z = 150; }},
  };
  for (const auto& c : cases) {
    urp::PlanRequest req = paper_nodes();
    c.edit(req);
    const urp::PlanRelay::Response res = call(req);
    EXPECT_FALSE(res.success) << c.what;
    EXPECT_NE(res.message.find(c.field), std::string::npos)
        << c.what << ": expected the message to name '" << c.field << "', got: " << res.message;
    EXPECT_TRUE(res.plan.positions.empty()) << c.what;
  }
  // Still answering, and correctly.
  urp::PlanRequest good = paper_nodes();
  good.overrides.push_back(rb::override_line("slot_s", 4.0));
  good.mode = "trajectory";
  const urp::PlanRelay::Response res = call(good);
  EXPECT_TRUE(res.success) << res.message;
  EXPECT_EQ(res.plan.positions.size(), 25u);
  expect_passes_evaluator(res.plan);
}

// Four clients at once get independent, correct answers (the node spins 4 threads and keeps no
// solver state between requests).
TEST(PlannerService, ConcurrentClientsGetIndependentAnswers) {
  std::vector<urp::PlanRequest> reqs;
  for (int k = 0; k < 4; ++k) {
    urp::PlanRequest r = paper_nodes();
    r.eves[0] = rb::to_point(600.0 + 250.0 * k, 150.0 - 100.0 * k, 0);
    r.overrides.push_back(rb::override_line("slot_s", 4.0));
    r.mode = k % 2 ? "power" : "trajectory";
    reqs.push_back(r);
  }
  std::vector<std::future<urp::PlanRelay::Response>> futures;
  for (const auto& r : reqs) futures.push_back(std::async(std::launch::async, [r] { return call(r); }));
  urp::Scenario base;
  urp::PlannerOptions opts;
  urp::load_scenario_file(paper_yaml(), base, opts);
  for (int k = 0; k < 4; ++k) {
    const urp::PlanRelay::Response res = futures[k].get();
    urp::Scenario s = base;
    s.eves = {rb::to_vec3(reqs[k].eves[0])};
    s.slot_s = 4.0;
    const urp::SolveResult expected = urp::plan_relay(s, opts, urp::parse_plan_mode(reqs[k].mode));
    EXPECT_EQ(res.success, expected.success()) << "client " << k << ": " << res.message;
    ASSERT_EQ(res.plan.eves.size(), 1u);
    EXPECT_DOUBLE_EQ(res.plan.eves[0].x, reqs[k].eves[0].x) << "client " << k << " got another request's plan";
    expect_same_plan(res.plan, expected, "client " + std::to_string(k));
  }
}

// Issue 21 item 5: two solves run at once (~max_concurrent_solves 2, the default). A short plan
// sent while a long one solves comes back before the long one ends; with whole plan_relay() calls
// taking turns (before) it waited for the long solve.
TEST(PlannerService, AShortPlanIsNotHeldBehindALongOne) {
  urp::PlanRequest long_request = paper_nodes();
  long_request.overrides.push_back(rb::override_line("slot_s", 0.02));  // N = 5000
  long_request.overrides.push_back("solver.time_limit_s: 8");
  long_request.mode = "ao";
  auto long_call = std::async(std::launch::async, [long_request] { return call(long_request); });
  ros::WallDuration(1.5).sleep();  // the long one is solving now
  ASSERT_NE(long_call.wait_for(std::chrono::seconds(0)), std::future_status::ready) << "the long plan ended already";
  urp::PlanRequest short_request = paper_nodes();
  short_request.overrides.push_back(rb::override_line("slot_s", 4.0));
  short_request.mode = "ao";
  const urp::PlanRelay::Response short_answer = call(short_request);
  EXPECT_TRUE(short_answer.success) << short_answer.message;
  EXPECT_NE(long_call.wait_for(std::chrono::seconds(0)), std::future_status::ready)
      << "the short plan came back only after the long one: the solves took turns";
  const urp::PlanRelay::Response long_answer = long_call.get();
  EXPECT_EQ(long_answer.plan.positions.size(), 5000u) << long_answer.message;
  if (short_answer.success) expect_passes_evaluator(short_answer.plan);
}

// ~plan, ~path and ~markers are latched and describe the last feasible plan.
TEST(PlannerService, LatchedTopicsCarryTheLastPlan) {
  urp::PlanRequest req = paper_nodes();
  req.overrides.push_back(rb::override_line("slot_s", 4.0));
  req.mode = "power";
  req.eves.push_back(rb::to_point(1500, -200, 0));
  const urp::PlanRelay::Response res = call(req);
  ASSERT_TRUE(res.success) << res.message;

  ros::NodeHandle nh;
  auto plan = ros::topic::waitForMessage<urp::RelayPlan>("/uav_relay_planner/plan", nh, ros::Duration(10.0));
  auto path = ros::topic::waitForMessage<nav_msgs::Path>("/uav_relay_planner/path", nh, ros::Duration(10.0));
  auto markers =
      ros::topic::waitForMessage<visualization_msgs::MarkerArray>("/uav_relay_planner/markers", nh, ros::Duration(10.0));
  ASSERT_TRUE(plan && path && markers);
  EXPECT_EQ(plan->header.stamp, res.plan.header.stamp);
  EXPECT_EQ(plan->eves.size(), 2u);
  ASSERT_EQ(path->poses.size(), 27u) << "25 slots plus the fixed start and end";
  EXPECT_DOUBLE_EQ(path->poses[0].pose.position.x, res.plan.start.x);
  EXPECT_DOUBLE_EQ(path->poses[8].pose.position.x, res.plan.positions[7].x);
  EXPECT_DOUBLE_EQ(path->poses[26].pose.position.x, res.plan.end.x);
  EXPECT_EQ(path->header.stamp, res.plan.header.stamp);
  auto flight = ros::topic::waitForMessage<trajectory_msgs::MultiDOFJointTrajectory>(
      "/uav_relay_planner/trajectory", nh, ros::Duration(10.0));
  ASSERT_TRUE(flight);
  // The flight reference at 50 Hz: 27 waypoints of 4 s, from the fixed start to the fixed end.
  ASSERT_EQ(flight->points.size(), 27u * 4u * 50u + 1u);
  EXPECT_EQ(flight->header.stamp, res.plan.header.stamp);
  EXPECT_DOUBLE_EQ(flight->points.front().transforms[0].translation.x, res.plan.start.x);
  EXPECT_NEAR(flight->points.back().transforms[0].translation.x, res.plan.end.x, 1e-9);
  EXPECT_NEAR(flight->points.back().time_from_start.toSec(), 27 * 4.0, 1e-9);
  EXPECT_NEAR(flight->points.back().time_from_start.toSec(), res.plan.reference_duration_s, 1e-9);
  EXPECT_EQ(path->header.frame_id, "map");
  int nodes = 0, trajectory = 0;
  for (const auto& m : markers->markers) {
    nodes += m.ns == "nodes";
    trajectory += m.ns == "trajectory";
  }
  EXPECT_EQ(nodes, 4);  // Alice, Bob, 2 eves
  EXPECT_EQ(trajectory, 2);
}

// config/paper_obstacles.yaml's zones sent in the request: the plan goes around them (the same plan
// as in-process: the OMPL path is seeded), passes the evaluator with the zones, and the latched
// markers draw them. A walled-off end is a failure that says so, and the node keeps answering.
TEST(PlannerService, NoFlyZonesInTheRequestArePlannedAroundAndShown) {
  urp::Scenario zoned;
  urp::PlannerOptions opts;
  urp::load_scenario_file(std::string(UAV_RELAY_TEST_SOURCE_DIR) + "/config/paper_obstacles.yaml", zoned, opts);
  urp::PlanRequest req = paper_nodes();
  req.overrides.push_back(rb::override_line("slot_s", 2.0));
  req.overrides.push_back(rb::zones_override(zoned.no_fly_zones));
  req.overrides.push_back(rb::override_line("clearance_m", zoned.clearance_m));
  const urp::PlanRelay::Response res = call(req);
  ASSERT_TRUE(res.success) << res.message;
  EXPECT_EQ(res.plan.no_fly_zones.size(), 3u);
  EXPECT_EQ(res.plan.no_fly_violation_m, 0.0);
  expect_passes_evaluator(res.plan);

  urp::Scenario s;
  urp::load_scenario_file(paper_yaml(), s, opts);
  s.slot_s = 2.0;
  s.no_fly_zones = zoned.no_fly_zones;
  s.clearance_m = zoned.clearance_m;
  expect_same_plan(res.plan, urp::plan_relay(s, opts, urp::default_plan_mode()), "zones");

  ros::NodeHandle nh;
  auto markers =
      ros::topic::waitForMessage<visualization_msgs::MarkerArray>("/uav_relay_planner/markers", nh, ros::Duration(10.0));
  ASSERT_TRUE(markers);
  int zones = 0;
  for (const auto& m : markers->markers) zones += m.ns == "no_fly_zones";
  EXPECT_EQ(zones, 3);

  urp::PlanRequest walled = paper_nodes();
  walled.overrides.push_back(rb::override_line("slot_s", 2.0));
  std::vector<urp::NoFlyZone> wall;
  for (int k = 0; k < 12; ++k) {
    wall.push_back(urp::NoFlyZone::cylinder(
        urp::Vec2(1800 + 150 * std::cos(k * M_PI / 6), -100 + 150 * std::sin(k * M_PI / 6)), 50));
  }
  walled.overrides.push_back(rb::zones_override(wall));
  const urp::PlanRelay::Response blocked = call(walled);
  EXPECT_FALSE(blocked.success);
  EXPECT_NE(blocked.message.find("no obstacle-free path"), std::string::npos) << blocked.message;
  urp::PlanRequest good = paper_nodes();
  good.overrides.push_back(rb::override_line("slot_s", 4.0));
  good.mode = "power";
  EXPECT_TRUE(call(good).success);
}

// ENDPOINT_CURRENT: the plan starts where tf says the UAV (base_link in map) is at the request
// stamp; moving the frame moves the start. No tf at all is a clear failure.
TEST(PlannerService, StartCurrentUsesTheUavPoseFromTf) {
  urp::PlanRequest req = paper_nodes();
  req.overrides = {"slot_s: 4"};
  req.mode = urp::PlanRequest::MODE_TRAJECTORY;
  req.start = urp::PlanRequest::ENDPOINT_CURRENT;
  const urp::PlanRelay::Response none = call(req);
  EXPECT_FALSE(none.success);
  EXPECT_NE(none.message.find("start: ENDPOINT_CURRENT"), std::string::npos) << none.message;

  tf2_ros::StaticTransformBroadcaster tf;
  for (const auto& at : {urp::Vec2(150.0, -40.0), urp::Vec2(420.0, 130.0)}) {
    send_uav_pose(tf, at);
    ros::Duration(0.5).sleep();  // the planner's listener receives it
    const urp::PlanRelay::Response res = call(req);
    ASSERT_TRUE(res.success) << res.message;
    ASSERT_TRUE(res.plan.fixed_start);
    EXPECT_DOUBLE_EQ(res.plan.start.x, at.x());
    EXPECT_DOUBLE_EQ(res.plan.start.y, at.y());
    const double first_move = std::hypot(res.plan.positions[0].x - at.x(), res.plan.positions[0].y - at.y());
    EXPECT_LE(first_move, res.plan.max_speed_mps * res.plan.slot_s * (1 + 1e-6))
        << "the first slot is one move from the UAV";
    expect_passes_evaluator(res.plan);
    EXPECT_FALSE(rb::scenario_from_msg(res.plan).vehicle.start_altitude_m) << "at altitude: no climb";
  }

  // Issue 17: from 20 m up, the reference climbs to the plan's 100 m first (not silently dropped),
  // and ~trajectory starts at the UAV's height.
  send_uav_pose(tf, urp::Vec2(150.0, -40.0), 20.0);
  ros::Duration(0.5).sleep();
  const urp::PlanRelay::Response low = call(req);
  ASSERT_TRUE(low.success) << low.message;
  const std::optional<double> start_altitude_m = rb::scenario_from_msg(low.plan).vehicle.start_altitude_m;
  ASSERT_TRUE(start_altitude_m);
  EXPECT_DOUBLE_EQ(*start_altitude_m, 20.0);
  const urp::FlightReference ref = rb::reference_from_msg(low.plan);
  EXPECT_GT(ref.climb_s(), 0.0);
  EXPECT_NEAR(ref.position(0.0).z(), 20.0, 1e-9);
  ros::NodeHandle nh;
  auto flight = ros::topic::waitForMessage<trajectory_msgs::MultiDOFJointTrajectory>(
      "/uav_relay_planner/trajectory", nh, ros::Duration(10.0));
  ASSERT_TRUE(flight);
  EXPECT_NEAR(flight->points.front().transforms[0].translation.z, 20.0, 1e-9);
  EXPECT_NEAR(flight->points.back().transforms[0].translation.z, 100.0, 1e-9);
  expect_passes_evaluator(low.plan);
}

// Issue 12: under an acceleration limit a plan from where the UAV is starts at its current
// velocity. The UAV flies away from Bob at 40 m/s (odometry on ~odom_topic, planner_service.test);
// the first hop's second difference, taken from the point one slot behind the start along that
// velocity, stays within the limit: the plan brakes instead of turning toward Bob at once.
TEST(PlannerService, StartCurrentUnderAnAccelLimitStartsAtTheOdometryVelocity) {
  ros::NodeHandle nh;
  ros::Publisher odom_pub = nh.advertise<nav_msgs::Odometry>("/uav/odom", 1, true);
  const urp::Vec2 at(600.0, -100.0), velocity_mps(-40.0, 0.0);
  nav_msgs::Odometry odom;
  odom.header.stamp = ros::Time::now();
  odom.header.frame_id = "map";  // child_frame_id empty: the twist is in the world frame
  odom.pose.pose.position.x = at.x();
  odom.pose.pose.position.y = at.y();
  odom.pose.pose.orientation.w = 1;
  odom.twist.twist.linear.x = velocity_mps.x();
  odom.twist.twist.linear.y = velocity_mps.y();
  odom_pub.publish(odom);
  tf2_ros::StaticTransformBroadcaster tf;
  send_uav_pose(tf, at);
  ros::Duration(0.5).sleep();  // the planner's listener and subscriber receive them

  urp::PlanRequest req = paper_nodes();
  req.overrides = {"slot_s: 1", "max_accel_mps2: 5"};
  req.mode = urp::PlanRequest::MODE_AO;
  req.start = urp::PlanRequest::ENDPOINT_CURRENT;
  odom.header.stamp = ros::Time::now();  // fresh within ~odom_timeout_s
  odom_pub.publish(odom);
  ros::Duration(0.2).sleep();
  const urp::PlanRelay::Response res = call(req);
  ASSERT_TRUE(res.success) << res.message;
  const double slot_s = res.plan.slot_s;
  const urp::Vec2 first(res.plan.positions[0].x, res.plan.positions[0].y);
  const double first_hop_mps2 = (first - at - velocity_mps * slot_s).norm() / (slot_s * slot_s);
  std::printf("start at current velocity: first hop %.4f m/s^2 (limit 5), first move (%.2f, %.2f) m\n",
              first_hop_mps2, first.x() - at.x(), first.y() - at.y());
  EXPECT_LE(first_hop_mps2, 5.0 * (1 + 1e-6) + 1e-6)
      << "the first hop ignores the UAV's velocity (" << velocity_mps.transpose() << " m/s); first position "
      << first.transpose();
  expect_passes_evaluator(res.plan);
}

// The mission start in the request stamps the plan (and its Path and trajectory).
TEST(PlannerService, MissionStartStampsThePlan) {
  urp::PlanRequest req = paper_nodes();
  req.overrides = {"slot_s: 4"};
  req.mode = urp::PlanRequest::MODE_POWER;
  req.mission_start = ros::Time::now() + ros::Duration(30.0);
  const urp::PlanRelay::Response res = call(req);
  ASSERT_TRUE(res.success) << res.message;
  EXPECT_EQ(res.plan.header.stamp, req.mission_start);
  EXPECT_LE(res.plan.planned_at, ros::Time::now());
}

// Issue 20 (4): a mission start far from the clock is refused at the request, naming the field
// (4e9 s used to be accepted and then broke every later replan and ENDPOINT_CURRENT request; the
// largest stamp failed after the whole solve). A start an hour away is fine.
TEST(PlannerService, MissionStartFarFromTheClockIsRefused) {
  urp::PlanRequest req = paper_nodes();
  req.overrides = {"slot_s: 4"};
  req.mode = urp::PlanRequest::MODE_POWER;
  for (double far : {4e9, 4294967295.0}) {
    req.mission_start = ros::Time(far);
    const urp::PlanRelay::Response res = call(req);
    EXPECT_FALSE(res.success);
    EXPECT_EQ(res.message.rfind("mission_start: must be 0 or within 86400 s", 0), 0u) << res.message;
  }
  req.mission_start = ros::Time::now() + ros::Duration(3600.0);
  EXPECT_TRUE(call(req).success);
}

namespace odom_hardening {

nav_msgs::Odometry odom_at(const urp::Vec2& at, const urp::Vec2& velocity_mps, const ros::Time& stamp) {
  nav_msgs::Odometry odom;
  odom.header.stamp = stamp;
  odom.header.frame_id = "map";
  odom.pose.pose.position.x = at.x();
  odom.pose.pose.position.y = at.y();
  odom.pose.pose.orientation.w = 1;
  odom.twist.twist.linear.x = velocity_mps.x();
  odom.twist.twist.linear.y = velocity_mps.y();
  return odom;
}

// The first move of an ENDPOINT_CURRENT plan under max_accel_mps2 5 with slot_s 1 from `at`.
double first_move_m(const urp::PlanRelay::Response& res, const urp::Vec2& at) {
  return std::hypot(res.plan.positions[0].x - at.x(), res.plan.positions[0].y - at.y());
}

urp::PlanRequest from_current() {
  urp::PlanRequest req = paper_nodes();
  req.overrides = {"slot_s: 1", "max_accel_mps2: 5"};
  req.mode = urp::PlanRequest::MODE_AO;
  req.start = urp::PlanRequest::ENDPOINT_CURRENT;
  return req;
}

// No running plan the node could take the velocity from: one that starts in an hour.
void park_running_plan() {
  urp::PlanRequest later = paper_nodes();
  later.overrides = {"slot_s: 4"};
  later.mode = urp::PlanRequest::MODE_POWER;
  later.mission_start = ros::Time::now() + ros::Duration(3600.0);
  ASSERT_TRUE(call(later).success);
}

// Issue 20 (5): odometry stamped in the future (or 0) ages from its receipt, so when its publisher
// stops it times out (~odom_timeout_s 1 s): the plan then starts at rest (first move <= a slot^2 =
// 5 m), not at the stale 40 m/s (first move >= 35 m).
TEST(PlannerService, OdometryStampedInTheFutureTimesOut) {
  ros::NodeHandle nh;
  ros::Publisher odom_pub = nh.advertise<nav_msgs::Odometry>("/uav/odom", 1, true);
  tf2_ros::StaticTransformBroadcaster tf;
  const urp::Vec2 at(600.0, -100.0), velocity_mps(-40.0, 0.0);
  send_uav_pose(tf, at);
  for (const ros::Time stamp : {ros::Time::now() + ros::Duration(1e6), ros::Time()}) {
    park_running_plan();  // (the last round's plan runs now: its move would be the velocity)
    odom_pub.publish(odom_at(at, velocity_mps, stamp));
    ros::Duration(2.0).sleep();  // the publisher stops: older than ~odom_timeout_s by receipt
    const urp::PlanRelay::Response res = call(from_current());
    ASSERT_TRUE(res.success) << res.message;
    EXPECT_LE(first_move_m(res, at), 5.0 * (1 + 1e-6) + 1e-6)
        << "stale odometry stamped " << stamp.toSec() << " was used (first move " << first_move_m(res, at) << " m)";
  }
}

// Issue 20 (5): one non-finite odometry message is dropped at receipt; the last good one stays.
TEST(PlannerService, NonFiniteOdometryIsDroppedAndTheLastGoodOneStays) {
  park_running_plan();
  ros::NodeHandle nh;
  ros::Publisher odom_pub = nh.advertise<nav_msgs::Odometry>("/uav/odom", 10, false);
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(10.0);
  while (odom_pub.getNumSubscribers() == 0 && ros::WallTime::now() < deadline) ros::WallDuration(0.01).sleep();
  tf2_ros::StaticTransformBroadcaster tf;
  const urp::Vec2 at(600.0, -100.0), velocity_mps(-40.0, 0.0);
  send_uav_pose(tf, at);
  ros::Duration(0.3).sleep();
  odom_pub.publish(odom_at(at, velocity_mps, ros::Time::now()));
  nav_msgs::Odometry bad = odom_at(at, velocity_mps, ros::Time::now());
  bad.twist.twist.linear.x = std::nan("");
  ros::Duration(0.05).sleep();
  odom_pub.publish(bad);
  ros::Duration(0.2).sleep();
  const urp::PlanRelay::Response res = call(from_current());
  ASSERT_TRUE(res.success) << res.message;
  EXPECT_GE(first_move_m(res, at), 30.0) << "the last good odometry (40 m/s) was not used";
}

// Issue 20 (5): under an acceleration limit, a measured velocity more than 2 a slot_s off the
// running plan's move at the splice cannot be followed: ~replan says why (it used to end
// 'infeasible' with no reason).
TEST(PlannerService, ReplanWithOdometryOffThePathSaysWhy) {
  urp::PlanRequest req = paper_nodes();
  req.overrides = {"slot_s: 1", "max_accel_mps2: 5"};
  req.mode = urp::PlanRequest::MODE_AO;
  const urp::PlanRelay::Response running = call(req);
  ASSERT_TRUE(running.success) << running.message;
  // A velocity far (>= 2 a slot_s = 10 m/s) from every move of slots 3..30: the splice is ~10 s in.
  const auto& q = running.plan.positions;
  urp::Vec2 pick(0, 0);
  double best = -1.0;
  for (int deg = 0; deg < 360; deg += 5) {
    const urp::Vec2 v = 45.0 * urp::Vec2(std::cos(deg * M_PI / 180), std::sin(deg * M_PI / 180));
    double nearest = std::numeric_limits<double>::infinity();
    for (int n = 3; n <= 30; ++n) nearest = std::min(nearest, (v - urp::Vec2(q[n].x - q[n - 1].x, q[n].y - q[n - 1].y)).norm());
    if (nearest > best) best = nearest, pick = v;
  }
  ASSERT_GT(best, 12.0);
  ros::NodeHandle nh;
  ros::Publisher odom_pub = nh.advertise<nav_msgs::Odometry>("/uav/odom", 1, true);
  odom_pub.publish(odom_at(urp::Vec2(q[10].x, q[10].y), pick, ros::Time::now()));
  ros::Duration(0.3).sleep();
  ros::ServiceClient client = nh.serviceClient<urp::Replan>("/uav_relay_planner/replan");
  urp::Replan srv;
  ASSERT_TRUE(client.call(srv));
  EXPECT_FALSE(srv.response.success);
  EXPECT_NE(srv.response.message.find("m/s off the plan's last kept move"), std::string::npos) << srv.response.message;
  EXPECT_NE(srv.response.message.find("max_accel_mps2 5"), std::string::npos) << srv.response.message;
}

}  // namespace odom_hardening

// Issue 20 (1): after a client calls ~get_loggers (rqt_logger_level), planner_node's next new log
// message (a refused request's ROS_WARN) crashed it: signal 11 in log4cxx::LogManager::getLogger
// (Debian 12's rosconsole 1.14 with liblog4cxx 1.0). It answers both calls and a good request after.
TEST(PlannerService, SurvivesGetLoggersAndTheNextLogMessage) {
  roscpp::GetLoggers loggers;
  ASSERT_TRUE(ros::service::call("/uav_relay_planner/get_loggers", loggers));
  bool found = false;
  for (const auto& l : loggers.response.loggers) found = found || l.name == "ros.uav_relay_planner";
  EXPECT_TRUE(found) << "no ros.uav_relay_planner logger among " << loggers.response.loggers.size();
  roscpp::SetLoggerLevel level;
  level.request.logger = "ros.uav_relay_planner";
  level.request.level = "debug";
  EXPECT_TRUE(ros::service::call("/uav_relay_planner/set_logger_level", level));
  level.request.level = "info";
  EXPECT_TRUE(ros::service::call("/uav_relay_planner/set_logger_level", level));
  level.request.level = "loud";
  EXPECT_FALSE(ros::service::call("/uav_relay_planner/set_logger_level", level)) << "an unknown level fails";
  EXPECT_TRUE(ros::service::call("/uav_relay_planner/get_loggers", loggers));
  urp::PlanRequest bad = paper_nodes();
  bad.mode = "bogus";  // refused, with a ROS_WARN
  const urp::PlanRelay::Response refused = call(bad);
  EXPECT_FALSE(refused.success);
  EXPECT_NE(refused.message.find("mode"), std::string::npos) << refused.message;
  urp::PlanRequest good = paper_nodes();
  good.overrides = {"slot_s: 4"};
  good.mode = urp::PlanRequest::MODE_POWER;
  EXPECT_TRUE(call(good).success) << "planner_node died after get_loggers";
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "planner_service_test");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
