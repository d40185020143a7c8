// rostest client for planner_node's ~plan service (planner_service.test).
#include <gtest/gtest.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <cmath>
#include <future>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "uav_relay_planner/PlanRelay.h"
#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/ros/conversions.h"
#include "uav_relay_planner/io/scenario_io.h"

namespace urp = uav_relay_planner;
namespace rb = uav_relay_planner::ros_bridge;

namespace {

const char* kService = "/uav_relay_planner/plan";

std::string paper_yaml() { return std::string(UAV_RELAY_TEST_SOURCE_DIR) + "/config/paper.yaml"; }

urp::PlanRelay::Request paper_nodes() {
  urp::PlanRelay::Request r;
  r.alice = rb::to_point(0, 0, 0);
  r.bob = rb::to_point(2000, 0, 0);
  r.eves.push_back(rb::to_point(1000, 100, 0));
  return r;
}

urp::PlanRelay::Response call(urp::PlanRelay::Request req) {
  ros::NodeHandle nh;
  ros::ServiceClient client = nh.serviceClient<urp::PlanRelay>(kService);
  EXPECT_TRUE(client.waitForExistence(ros::Duration(60.0))) << kService << " did not appear";
  urp::PlanRelay srv;
  srv.request = std::move(req);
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
  urp::PlanRelay::Request req = paper_nodes();
  req.max_outer_iterations = kPaperOuterIterations;  // 0 = the node's default
  const urp::PlanRelay::Response res = call(req);
  const urp::SolveResult expected = core.get();
  ASSERT_TRUE(expected.success());
  EXPECT_TRUE(res.success) << res.message;
  EXPECT_EQ(res.plan.mode, urp::to_string(urp::default_plan_mode()));
  EXPECT_EQ(res.plan.positions.size(), 200u);
  EXPECT_EQ(res.plan.header.frame_id, "world");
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
    std::function<void(urp::PlanRelay::Request&)> edit;
  };
  const std::vector<Case> cases = {
      {"NaN slot", "slot_s", [&](urp::PlanRelay::Request& r) { r.slot_s = nan; }},
      {"NaN node", "bob", [&](urp::PlanRelay::Request& r) { r.bob.y = nan; }},
      {"infinite horizon", "horizon_s",
       [](urp::PlanRelay::Request& r) { r.horizon_s = std::numeric_limits<double>::infinity(); }},
      {"negative budget", "relay_power_dbm", [](urp::PlanRelay::Request& r) { r.relay_power_dbm = -500; }},
      {"negative speed", "max_speed_mps", [](urp::PlanRelay::Request& r) { r.max_speed_mps = -50; }},
      {"zero slots", "slot_s", [](urp::PlanRelay::Request& r) { r.slot_s = 400; }},
      {"too many slots", "slot_s", [](urp::PlanRelay::Request& r) { r.slot_s = 1e-4; }},
      {"endpoints too far apart", "start/end",
       [](urp::PlanRelay::Request& r) {
         r.fixed_start = r.fixed_end = true;
         r.start = rb::to_point(0, 0, 0);
         r.end = rb::to_point(50000, 0, 0);
       }},
      {"no eavesdropper", "eves", [](urp::PlanRelay::Request& r) { r.eves.clear(); }},
      {"too many eavesdroppers", "eves", [](urp::PlanRelay::Request& r) { r.eves.resize(17); }},
      {"unknown mode", "mode", [](urp::PlanRelay::Request& r) { r.mode = "teleport"; }},
      {"both endpoint flags", "end", [](urp::PlanRelay::Request& r) { r.free_end = r.fixed_end = true; }},
      {"zone without a radius", "no_fly_zones[1].radius_m", [](urp::PlanRelay::Request& r) {
         r.no_fly_zones.resize(2);
         r.no_fly_zones[0].radius_m = 10;
       }},
      {"start inside a zone", "start", [](urp::PlanRelay::Request& r) {
         r.no_fly_zones.resize(1);
         r.no_fly_zones[0].center = rb::to_point(200, -100, 0);  // the default start
         r.no_fly_zones[0].radius_m = 30;
       }},
      {"negative iteration cap", "max_outer_iterations",
       [](urp::PlanRelay::Request& r) { r.max_outer_iterations = -1; }},
      {"negative time limit", "time_limit_s", [](urp::PlanRelay::Request& r) { r.time_limit_s = -3; }},
      {"altitude below a node", "altitude_m", [](urp::PlanRelay::Request& r) { r.eves[0].z = 150; }},
  };
  for (const auto& c : cases) {
    urp::PlanRelay::Request req = paper_nodes();
    c.edit(req);
    const urp::PlanRelay::Response res = call(req);
    EXPECT_FALSE(res.success) << c.what;
    EXPECT_NE(res.message.find(c.field), std::string::npos)
        << c.what << ": expected the message to name '" << c.field << "', got: " << res.message;
    EXPECT_TRUE(res.plan.positions.empty()) << c.what;
  }
  // Still answering, and correctly.
  urp::PlanRelay::Request good = paper_nodes();
  good.slot_s = 4.0;
  good.mode = "trajectory";
  const urp::PlanRelay::Response res = call(good);
  EXPECT_TRUE(res.success) << res.message;
  EXPECT_EQ(res.plan.positions.size(), 25u);
  expect_passes_evaluator(res.plan);
}

// Four clients at once get independent, correct answers (the node spins 4 threads and keeps no
// solver state between requests).
TEST(PlannerService, ConcurrentClientsGetIndependentAnswers) {
  std::vector<urp::PlanRelay::Request> reqs;
  for (int k = 0; k < 4; ++k) {
    urp::PlanRelay::Request r = paper_nodes();
    r.eves[0] = rb::to_point(600.0 + 250.0 * k, 150.0 - 100.0 * k, 0);
    r.slot_s = 4.0;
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

// ~plan, ~path and ~markers are latched and describe the last feasible plan.
TEST(PlannerService, LatchedTopicsCarryTheLastPlan) {
  urp::PlanRelay::Request req = paper_nodes();
  req.slot_s = 4.0;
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
  ASSERT_EQ(path->poses.size(), 25u);
  EXPECT_DOUBLE_EQ(path->poses[7].pose.position.x, res.plan.positions[7].x);
  EXPECT_EQ(path->header.frame_id, "world");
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
  urp::PlanRelay::Request req = paper_nodes();
  req.slot_s = 2.0;
  req.no_fly_zones = rb::zones_to_msg(zoned.no_fly_zones);
  req.clearance_m = zoned.clearance_m;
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

  urp::PlanRelay::Request walled = paper_nodes();
  walled.slot_s = 2.0;
  for (int k = 0; k < 12; ++k) {
    urp::KeepOutZone z;
    z.center = rb::to_point(1800 + 150 * std::cos(k * M_PI / 6), -100 + 150 * std::sin(k * M_PI / 6), 0);
    z.radius_m = 50;
    walled.no_fly_zones.push_back(z);
  }
  const urp::PlanRelay::Response blocked = call(walled);
  EXPECT_FALSE(blocked.success);
  EXPECT_NE(blocked.message.find("no obstacle-free path"), std::string::npos) << blocked.message;
  urp::PlanRelay::Request good = paper_nodes();
  good.slot_s = 4.0;
  good.mode = "power";
  EXPECT_TRUE(call(good).success);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "planner_service_test");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
