// ROS-side unit tests without a master: the rosparam loader and the msg <-> core conversions.
#include <gtest/gtest.h>

#include <boost/make_shared.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>

#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/ros/conversions.h"
#include "uav_relay_planner/ros/markers.h"
#include "uav_relay_planner/ros/parameters.h"
#include "uav_relay_planner/ros/replay.h"
#include "uav_relay_planner/ros/trajectory.h"
#include "uav_relay_planner/io/scenario_io.h"
#include "uav_relay_planner/io/scenario_schema.h"

namespace urp = uav_relay_planner;
namespace rb = uav_relay_planner::ros_bridge;

namespace {

XmlRpc::XmlRpcValue vec(std::initializer_list<double> xs) {
  XmlRpc::XmlRpcValue v;
  v.setSize(static_cast<int>(xs.size()));
  int i = 0;
  for (double x : xs) v[i++] = x;
  return v;
}

// The rosparam form of config/paper.yaml, as `rosparam load` builds it (ints stay ints).
XmlRpc::XmlRpcValue paper_tree() {
  XmlRpc::XmlRpcValue t;
  t["alice"] = vec({0, 0, 0});
  t["bob"] = vec({2000, 0, 0});
  XmlRpc::XmlRpcValue eves;
  eves.setSize(1);
  eves[0] = vec({1000, 100, 0});
  t["eves"] = eves;
  t["altitude_m"] = 100;
  t["horizon_s"] = 100;
  t["slot_s"] = 0.5;
  t["max_speed_mps"] = 50;
  t["start"] = vec({200, -100});
  t["end"] = vec({1800, -100});
  t["source_power_dbm"] = 10;
  t["relay_power_dbm"] = 10;
  t["ref_snr_db"] = 80;
  t["bandwidth_hz"] = 2.0e7;
  XmlRpc::XmlRpcValue solver;
  solver["max_outer_iterations"] = 30;
  solver["relative_tolerance"] = 1.0e-4;
  solver["verbose"] = false;
  solver["time_limit_s"] = 0;
  t["solver"] = solver;
  return t;
}

std::string load_error(XmlRpc::XmlRpcValue t) {
  urp::Scenario s;
  urp::PlannerOptions o;
  try {
    rb::load_scenario_xmlrpc(t, s, o, "parameter /p/scenario");
  } catch (const urp::InputError& e) {
    return e.what();
  }
  return "";
}

rb::NodeDefaults paper_defaults() {
  XmlRpc::XmlRpcValue t = paper_tree();
  return rb::node_defaults_from_xmlrpc(t);
}

urp::PlanRequest basic_request() {
  urp::PlanRequest r;
  r.alice = rb::to_point(0, 0, 0);
  r.bob = rb::to_point(2000, 0, 0);
  r.eves.push_back(rb::to_point(1000, 100, 0));
  return r;
}

std::string request_error(const urp::PlanRequest& r, const std::optional<urp::Vec2>& current = std::nullopt) {
  try {
    rb::plan_input_from_request(r, paper_defaults(), current);
  } catch (const urp::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Parameters, PaperTreeMatchesPaperYaml) {
  urp::Scenario from_params, from_yaml;
  urp::PlannerOptions o1, o2;
  XmlRpc::XmlRpcValue t = paper_tree();
  rb::load_scenario_xmlrpc(t, from_params, o1);
  urp::load_scenario_file(std::string(UAV_RELAY_TEST_SOURCE_DIR) + "/config/paper.yaml", from_yaml, o2);
  EXPECT_EQ(from_params.alice, from_yaml.alice);
  EXPECT_EQ(from_params.bob, from_yaml.bob);
  ASSERT_EQ(from_params.eves.size(), 1u);
  EXPECT_EQ(from_params.eves[0], from_yaml.eves[0]);
  EXPECT_EQ(from_params.slots(), 200);
  ASSERT_TRUE(from_params.start && from_params.end);
  EXPECT_EQ(*from_params.start, *from_yaml.start);
  EXPECT_EQ(*from_params.end, *from_yaml.end);
  ASSERT_TRUE(from_params.bandwidth_hz);
  EXPECT_DOUBLE_EQ(*from_params.bandwidth_hz, 2.0e7);
  EXPECT_EQ(o1.max_outer_iterations, o2.max_outer_iterations);
  EXPECT_DOUBLE_EQ(o1.relative_tolerance, o2.relative_tolerance);
}

TEST(Parameters, FullPrecisionAndSpecialValues) {
  XmlRpc::XmlRpcValue v = 0.1 + 0.2;
  EXPECT_EQ(std::stod(rb::xmlrpc_to_yaml(v)), 0.1 + 0.2);
  XmlRpc::XmlRpcValue nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(rb::xmlrpc_to_yaml(nan), ".nan");
  XmlRpc::XmlRpcValue inf = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(rb::xmlrpc_to_yaml(inf), "-.inf");
  XmlRpc::XmlRpcValue s = std::string("a\"b");
  EXPECT_EQ(rb::xmlrpc_to_yaml(s), "\"a\\\"b\"");
  XmlRpc::XmlRpcValue f = std::string("free");
  EXPECT_EQ(rb::xmlrpc_to_yaml(f), "null");
}

TEST(Parameters, FreeEndpointsAndNoBandwidthViaStrings) {
  XmlRpc::XmlRpcValue t = paper_tree();
  t["start"] = std::string("free");
  t["end"] = std::string("null");
  t["bandwidth_hz"] = std::string("none");
  urp::Scenario s;
  urp::PlannerOptions o;
  rb::load_scenario_xmlrpc(t, s, o);
  EXPECT_FALSE(s.start);
  EXPECT_FALSE(s.end);
  EXPECT_FALSE(s.bandwidth_hz);
}

TEST(Parameters, InvalidValuesNameTheField) {
  XmlRpc::XmlRpcValue t = paper_tree();
  t["slot_s"] = -1.0;
  std::string e = load_error(t);
  EXPECT_NE(e.find("parameter /p/scenario"), std::string::npos) << e;
  EXPECT_NE(e.find("slot_s"), std::string::npos) << e;

  t = paper_tree();
  t["horizon_s"] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(load_error(t).find("horizon_s"), std::string::npos);

  t = paper_tree();
  t["altitude_m"] = std::string("100");  // a string, not a number
  EXPECT_NE(load_error(t).find("altitude_m"), std::string::npos);

  t = paper_tree();
  t["speed"] = 3;  // unknown key
  EXPECT_NE(load_error(t).find("unknown key"), std::string::npos);

  t = paper_tree();
  t["solver"]["max_outer_iterations"] = 0;
  EXPECT_NE(load_error(t).find("solver.max_outer_iterations"), std::string::npos);

  XmlRpc::XmlRpcValue not_a_map = 3;
  EXPECT_NE(load_error(not_a_map).find("mapping"), std::string::npos);
}

TEST(Conversions, ARequestWithOnlyTheSceneGetsTheNodesScenario) {
  const rb::PlanInput in = rb::plan_input_from_request(basic_request(), paper_defaults());
  EXPECT_EQ(in.scenario.slots(), 200);
  EXPECT_DOUBLE_EQ(in.scenario.altitude_m, 100.0);
  EXPECT_DOUBLE_EQ(in.scenario.source_power_dbm, 10.0);
  ASSERT_TRUE(in.scenario.start);
  EXPECT_EQ(*in.scenario.start, urp::Vec2(200, -100));
  ASSERT_TRUE(in.scenario.end);
  EXPECT_EQ(in.mode, urp::default_plan_mode()) << "the node's ~mode, the mode table's default";
  EXPECT_EQ(in.options.max_outer_iterations, 30);
  EXPECT_FALSE(in.options.verbose);
}

// Interface v2: every setting the core has can be sent, including the values v1 could not say
// (0 dBm budgets, clearance 0, starts, initial_path, bandwidth, a free flight area), and each one
// arrives in the planning job unchanged.
// Issue 19: every key of the settings table travels in a request's `overrides` (written by the
// table's own writer) and comes back whole in the plan's scenario_yaml: nothing is mirrored by hand,
// so no key can be left out. A mission under way, a zone, the acceleration limit, a battery budget,
// a fixed wing's parameters and every solver setting included.
TEST(Conversions, EveryScenarioKeyTravelsInTheRequestAndBackInThePlan) {
  urp::Settings want;
  urp::load_scenario_file(std::string(UAV_RELAY_TEST_SOURCE_DIR) + "/config/paper_obstacles.yaml", want.scenario,
                          want.options, {"max_accel_mps2=40", "max_energy_j=9e5", "energy_reserve_j=1000",
                                         "vehicle.fixed_wing.c1_kg_per_m=0.002", "vehicle.yaw_policy=face_bob",
                                         "bandwidth_hz=1e6", "solver.starts=2", "initial_path.seed=5",
                                         "eves=[{position: [1000, 100, 0], uncertainty_radius_m: 20}]"});
  urp::InitialState st;
  st.elapsed_s = 10.0;
  st.velocity_mps = urp::Vec2(1.0, 0.5);
  st.relay_received_bits_per_hz = 30.0;
  st.relay_buffer_bits_per_hz = 5.0;
  st.eve_information_bits_per_hz = {3.0};
  st.propulsion_energy_j = 2000.0;
  want.scenario.initial_state = st;
  want.options.verbose = false;  // the node logs through rosconsole: a request never turns it on
  urp::PlanRequest r;
  r.alice = rb::to_point(want.scenario.alice);
  r.bob = rb::to_point(want.scenario.bob);
  r.eves = {rb::to_point(want.scenario.eves[0])};
  r.eve_uncertainty_radius_m = want.scenario.eve_uncertainty_m;
  r.start = r.end = urp::PlanRequest::ENDPOINT_FIXED;
  r.start_point = rb::to_point(want.scenario.start->x(), want.scenario.start->y(), 0.0);
  r.end_point = rb::to_point(want.scenario.end->x(), want.scenario.end->y(), 0.0);
  r.mode = urp::PlanRequest::MODE_AO;
  int keys = 0;
  for (const urp::SchemaKey& k : urp::scenario_schema()) {
    const std::string top = k.path.substr(0, k.path.find('.'));
    if (!k.write || top == "alice" || top == "bob" || top == "eves" || top == "start" || top == "end") continue;
    r.overrides.push_back(k.path + ": " + k.write(want));
    ++keys;
  }
  EXPECT_GT(keys, 60);
  const rb::PlanInput in = rb::plan_input_from_request(r, paper_defaults());
  std::string diff;
  EXPECT_TRUE(urp::same_settings(want, {in.scenario, in.options}, &diff)) << "request -> job: " << diff;
  urp::SolveResult res;
  res.plan = urp::hover_plan(in.scenario.slots(), urp::Vec2(1000, -100));
  res.evaluation = urp::evaluate(in.scenario, res.plan);
  const rb::Mission back = rb::mission_from_msg(rb::to_plan_msg(in.scenario, in.options, res, in.mode, "map", ros::Time(1, 0)));
  EXPECT_TRUE(urp::same_settings(want, {back.scenario, back.options}, &diff)) << "job -> plan -> mission: " << diff;
}

TEST(Conversions, EveryV2RequestFieldRoundTrips) {
  urp::PlanRequest r = basic_request();
  r.header.frame_id = "map";
  r.alice = rb::to_point(10, -20, 0);
  r.bob = rb::to_point(1990, 15, 5);
  r.eves = {rb::to_point(900, 120, 0), rb::to_point(0.1 + 0.2, -300, 1)};
  r.start = urp::PlanRequest::ENDPOINT_FIXED;
  r.start_point = rb::to_point(150, -90, 42);  // z ignored
  r.end = urp::PlanRequest::ENDPOINT_FREE;
  r.mode = urp::PlanRequest::MODE_JOINT;
  r.overrides = {"altitude_m: 120",
                 "horizon_s: 80",
                 "slot_s: 4",
                 "max_speed_mps: 45",
                 "source_power_dbm: 0",
                 "relay_power_dbm: 0",
                 "ref_snr_db: 75.5",
                 "bandwidth_hz: 1e6",
                 "clearance_m: 0",
                 "no_fly_zones: [{center: [1000, 400], radius_m: 60}, {vertices: [[400, -400], [600, -400], [500, -250]]}]",
                 "flight_area: {min_x: -500, max_x: 2500, min_y: -800, max_y: 800}",
                 "initial_path.seed: 7",
                 "initial_path.max_iterations: 1234",
                 "solver.max_outer_iterations: 3",
                 "solver.max_inner_iterations: 4",
                 "solver.inner_iterations_per_outer: 2",
                 "solver.relative_tolerance: 1e-5",
                 "solver.ipopt_max_iterations: 77",
                 "solver.ipopt_tolerance: 1e-7",
                 "solver.time_limit_s: 12.5",
                 "solver.starts: 3",
                 "solver.warm_start: false"};
  const rb::PlanInput in = rb::plan_input_from_request(r, paper_defaults());
  const urp::Scenario& s = in.scenario;
  const urp::PlannerOptions& o = in.options;
  EXPECT_EQ(s.alice, urp::Vec3(10, -20, 0));
  EXPECT_EQ(s.bob, urp::Vec3(1990, 15, 5));
  ASSERT_EQ(s.eves.size(), 2u);
  EXPECT_EQ(s.eves[1].x(), 0.1 + 0.2) << "coordinates travel at full precision";
  ASSERT_TRUE(s.start);
  EXPECT_EQ(*s.start, urp::Vec2(150, -90));
  EXPECT_FALSE(s.end);
  EXPECT_EQ(in.mode, urp::PlanMode::kJoint);
  EXPECT_EQ(s.altitude_m, 120.0);
  EXPECT_EQ(s.horizon_s, 80.0);
  EXPECT_EQ(s.slots(), 20);
  EXPECT_EQ(s.max_speed_mps, 45.0);
  EXPECT_EQ(s.source_power_dbm, 0.0) << "0 dBm is a budget, not 'the default'";
  EXPECT_EQ(s.relay_power_dbm, 0.0);
  EXPECT_EQ(s.ref_snr_db, 75.5);
  ASSERT_TRUE(s.bandwidth_hz);
  EXPECT_EQ(*s.bandwidth_hz, 1e6);
  EXPECT_EQ(s.clearance_m, 0.0);
  ASSERT_EQ(s.no_fly_zones.size(), 2u);
  EXPECT_EQ(s.no_fly_zones[0].radius_m, 60.0);
  EXPECT_EQ(s.no_fly_zones[1].shape, urp::NoFlyZone::Shape::kPolygon);
  ASSERT_TRUE(s.flight_area);
  EXPECT_EQ(s.flight_area->min_m, urp::Vec2(-500, -800));
  EXPECT_EQ(o.initial_path.seed, 7u);
  EXPECT_EQ(o.initial_path.max_iterations, 1234);
  EXPECT_EQ(o.max_outer_iterations, 3);
  EXPECT_EQ(o.max_inner_iterations, 4);
  EXPECT_EQ(o.inner_iterations_per_outer, 2);
  EXPECT_EQ(o.relative_tolerance, 1e-5);
  EXPECT_EQ(o.ipopt_max_iterations, 77);
  EXPECT_EQ(o.ipopt_tolerance, 1e-7);
  EXPECT_EQ(o.time_limit_s, 12.5);
  EXPECT_EQ(o.starts, 3);
  EXPECT_FALSE(o.warm_start);

  // And back out: the plan message of this job carries the scenario values.
  urp::SolveResult res;
  res.plan = urp::hover_plan(s.slots(), urp::Vec2(1000, 0));
  res.evaluation = urp::evaluate(s, res.plan);
  const urp::RelayPlan m = rb::to_plan_msg(s, in.options, res, in.mode, "map", ros::Time(3, 0), ros::Time(2, 0));
  const rb::Mission mission = rb::mission_from_msg(m);
  const urp::Scenario& back = mission.scenario;
  std::string diff;
  EXPECT_TRUE(urp::same_settings({s, in.options}, {back, mission.options}, &diff))
      << "the plan carries the job whole, solver settings included: " << diff;
  EXPECT_EQ(mission.options.starts, 3);
  EXPECT_EQ(back.source_power_dbm, 0.0);
  EXPECT_EQ(back.clearance_m, 0.0);
  EXPECT_EQ(back.no_fly_zones.size(), 2u);
  EXPECT_EQ(m.mode, "joint");
  EXPECT_EQ(m.header.stamp, ros::Time(3, 0));
  EXPECT_EQ(m.planned_at, ros::Time(2, 0));

  // An override list can also take a setting away: no zones, no flight area, no bandwidth.
  r.overrides = {"no_fly_zones: []", "flight_area: null", "bandwidth_hz: null"};
  XmlRpc::XmlRpcValue t = paper_tree();
  rb::NodeDefaults zoned = rb::node_defaults_from_xmlrpc(t);
  urp::load_scenario_string(zoned.scenario_yaml, zoned.scenario, zoned.options,
                            {"no_fly_zones=[{center: [1000, 500], radius_m: 50}]"});
  const rb::PlanInput cleared = rb::plan_input_from_request(r, zoned);
  EXPECT_TRUE(cleared.scenario.no_fly_zones.empty());
  EXPECT_FALSE(cleared.scenario.flight_area);
  EXPECT_FALSE(cleared.scenario.bandwidth_hz);
}

TEST(Conversions, EndpointChoices) {
  urp::PlanRequest r = basic_request();
  r.start = urp::PlanRequest::ENDPOINT_FREE;
  r.end = urp::PlanRequest::ENDPOINT_FIXED;
  r.end_point = rb::to_point(1900, 50, 7);
  rb::PlanInput in = rb::plan_input_from_request(r, paper_defaults());
  EXPECT_FALSE(in.scenario.start);
  ASSERT_TRUE(in.scenario.end);
  EXPECT_EQ(*in.scenario.end, urp::Vec2(1900, 50));

  r.start = urp::PlanRequest::ENDPOINT_CURRENT;
  EXPECT_NE(request_error(r).find("start: ENDPOINT_CURRENT"), std::string::npos) << request_error(r);
  in = rb::plan_input_from_request(r, paper_defaults(), urp::Vec2(321, -45));
  ASSERT_TRUE(in.scenario.start);
  EXPECT_EQ(*in.scenario.start, urp::Vec2(321, -45));

  r.end = urp::PlanRequest::ENDPOINT_CURRENT;
  EXPECT_NE(request_error(r, urp::Vec2(0, 0)).find("end: ENDPOINT_CURRENT (3) is for start only"), std::string::npos);
  r.end = 9;
  EXPECT_NE(request_error(r, urp::Vec2(0, 0)).find("end: must be ENDPOINT_DEFAULT"), std::string::npos);
}

TEST(Conversions, BadRequestsNameTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    const char* field;
    std::function<void(urp::PlanRequest&)> edit;
  };
  const std::vector<Case> cases = {
      {"slot_s", [](urp::PlanRequest& r) { r.overrides = {"slot_s: .nan"}; }},
      {"alice", [&](urp::PlanRequest& r) { r.alice.x = nan; }},
      {"eves[0]", [&](urp::PlanRequest& r) { r.eves[0].y = nan; }},
      {"source_power_dbm", [](urp::PlanRequest& r) { r.overrides = {"source_power_dbm: -1000"}; }},
      {"slot_s", [](urp::PlanRequest& r) { r.overrides = {"slot_s: 1000"}; }},   // N = 0 slots
      {"slot_s", [](urp::PlanRequest& r) { r.overrides = {"slot_s: 0.001"}; }},  // N = 100000 > cap
      {"slot_s", [](urp::PlanRequest& r) { r.overrides = {"slot_s: four"}; }},
      {"start/end", [](urp::PlanRequest& r) {
         r.start = r.end = urp::PlanRequest::ENDPOINT_FIXED;
         r.end_point.x = 1e6;
       }},
      {"eves", [](urp::PlanRequest& r) { r.eves.clear(); }},
      {"eves", [](urp::PlanRequest& r) { r.eves.resize(17); }},
      {"mode", [](urp::PlanRequest& r) { r.mode = "static-ish"; }},
      {"start: must be ENDPOINT_DEFAULT", [](urp::PlanRequest& r) { r.start = 4; }},
      {"no_fly_zones[0]", [](urp::PlanRequest& r) { r.overrides = {"no_fly_zones: [{center: [5, 5]}]"}; }},
      {"no_fly_zones[0]", [](urp::PlanRequest& r) {
         r.overrides = {"no_fly_zones: [{vertices: [[0, 0], [1, 1], [2, 2]]}]"};
       }},
      {"flight_area", [](urp::PlanRequest& r) { r.overrides = {"flight_area: {min_x: 0, max_x: 0, min_y: 0, max_y: 1}"}; }},
      {"clearance_m", [](urp::PlanRequest& r) { r.overrides = {"clearance_m: -4"}; }},
      {"solver.max_outer_iterations", [](urp::PlanRequest& r) { r.overrides = {"solver.max_outer_iterations: -2"}; }},
      {"solver.time_limit_s", [](urp::PlanRequest& r) { r.overrides = {"solver.time_limit_s: -1"}; }},
      {"altitude_m", [](urp::PlanRequest& r) { r.overrides = {"altitude_m: -5"}; }},
      {"unknown key", [](urp::PlanRequest& r) { r.overrides = {"speed: 3"}; }},
      {"overrides[1]: expected a `key: value`", [](urp::PlanRequest& r) { r.overrides = {"slot_s: 4", "slot_s=4"}; }},
      {"overrides[0]: slot_s has no value", [](urp::PlanRequest& r) { r.overrides = {"slot_s:"}; }},
      {"overrides[0]: eves is a request field", [](urp::PlanRequest& r) { r.overrides = {"eves: [[1, 2, 3]]"}; }},
      {"overrides[0]: start is a request field", [](urp::PlanRequest& r) { r.overrides = {"start: null"}; }},
      {"overrides", [](urp::PlanRequest& r) { r.overrides = {"solver.starts: [1"}; }},  // not YAML
      {"header.frame_id", [](urp::PlanRequest& r) { r.header.frame_id = "odom"; }},
  };
  for (const auto& c : cases) {
    urp::PlanRequest r = basic_request();
    c.edit(r);
    const std::string e = request_error(r);
    EXPECT_NE(e.find(c.field), std::string::npos) << "expected '" << c.field << "' in: '" << e << "'";
  }
}

TEST(Conversions, PlanMessageRoundTrip) {
  urp::Scenario s;
  urp::PlannerOptions o;
  urp::load_scenario_string("alice: [0, 0, 0]\nbob: [2000, 0, 0]\neves: [[1000, 100, 0]]\nslot_s: 4.0\nbandwidth_hz: 1.0e+6", s, o);
  urp::SolveResult r;
  r.plan = urp::hover_plan(s.slots(), urp::Vec2(1000, 0));
  for (int n = 0; n + 1 < s.slots(); ++n) r.plan.source_power_w[n] = 0.01;
  for (int n = 1; n < s.slots(); ++n) r.plan.relay_power_w[n] = 0.01 * n / s.slots();
  r.evaluation = urp::evaluate(s, r.plan);
  r.status = urp::SolveStatus::kConverged;
  const urp::RelayPlan m = rb::to_plan_msg(s, r, urp::PlanMode::kPower, "world", ros::Time(5, 0));
  EXPECT_EQ(m.mode, "power");
  EXPECT_EQ(m.status, "converged");
  EXPECT_EQ(m.positions.size(), 25u);
  EXPECT_DOUBLE_EQ(m.positions[3].z, 100.0);

  const urp::Scenario s2 = rb::scenario_from_msg(m);
  const urp::Plan p2 = rb::plan_from_msg(m);
  const urp::Evaluation e2 = urp::evaluate(s2, p2);
  EXPECT_EQ(e2.secrecy_rate_bits_per_hz, r.evaluation.secrecy_rate_bits_per_hz);
  EXPECT_EQ(e2.feasible, r.evaluation.feasible);
  ASSERT_TRUE(s2.bandwidth_hz);
  EXPECT_EQ(s2.slots(), 25);

  const nav_msgs::Path path = rb::to_path_msg(m);
  ASSERT_EQ(path.poses.size(), 25u);  // free endpoints: one pose per slot, slot n at n * slot_s
  EXPECT_DOUBLE_EQ((path.poses[2].header.stamp - m.header.stamp).toSec(), 2 * 4.0);
  const visualization_msgs::MarkerArray markers = rb::to_marker_array(m);
  ASSERT_FALSE(markers.markers.empty());
  EXPECT_EQ(markers.markers.front().action, visualization_msgs::Marker::DELETEALL);
}

// Issue 20: the trajectory's relay-power colours get a legend: five swatches from 0 to the plan's
// largest relay power, each the colour the trajectory uses for that power, labelled in mW; a
// silent relay says so.
TEST(Markers, ALegendNamesTheRelayPowerColours) {
  urp::RelayPlan m;
  m.header.frame_id = "map";
  m.alice = rb::to_point(0, 0, 0);
  m.bob = rb::to_point(2000, 0, 0);
  m.eves = {rb::to_point(1000, 100, 0)};
  m.altitude_m = 100.0;
  for (int n = 0; n < 4; ++n) m.positions.push_back(rb::to_point(500.0 * n, -100.0, 100.0));
  m.relay_power_w = {0.0, 0.004, 0.008, 0.002};
  std::vector<visualization_msgs::Marker> legend;
  const visualization_msgs::MarkerArray all = rb::to_marker_array(m);
  for (const auto& marker : all.markers)
    if (marker.ns == "legend") legend.push_back(marker);
  ASSERT_EQ(legend.size(), 11u) << "a title and 5 swatches with their values";
  EXPECT_EQ(legend[0].text, "relay power (trajectory colour)");
  const visualization_msgs::Marker* dots = nullptr;
  for (const auto& marker : all.markers)
    if (marker.ns == "trajectory" && marker.type == visualization_msgs::Marker::SPHERE_LIST) dots = &marker;
  ASSERT_NE(dots, nullptr);
  // The full-power swatch is the colour of slot 2 (the largest power), the zero one that of slot 0.
  const auto& top = legend[9], &bottom = legend[1];
  EXPECT_EQ(legend[10].text, "8 mW");
  EXPECT_EQ(legend[2].text, "0 mW");
  EXPECT_EQ(legend[6].text, "4 mW");
  EXPECT_FLOAT_EQ(top.color.r, dots->colors[2].r);
  EXPECT_FLOAT_EQ(top.color.b, dots->colors[2].b);
  EXPECT_FLOAT_EQ(bottom.color.b, dots->colors[0].b);
  EXPECT_FLOAT_EQ(bottom.color.r, dots->colors[0].r);
  for (const auto& marker : legend) EXPECT_LT(marker.pose.position.y, -100.0) << "the legend is below the scene";

  m.relay_power_w.assign(4, 0.0);
  legend.clear();
  for (const auto& marker : rb::to_marker_array(m).markers)
    if (marker.ns == "legend") legend.push_back(marker);
  ASSERT_EQ(legend.size(), 1u);
  EXPECT_NE(legend[0].text.find("silent"), std::string::npos) << legend[0].text;
}

// Zones travel in the request (as an override line) and in the plan, the plan's evaluation counts
// them, and the markers draw each zone and its clearance ring.
TEST(Conversions, NoFlyZonesRoundTripThroughRequestPlanAndMarkers) {
  urp::PlanRequest req = basic_request();
  const std::vector<urp::NoFlyZone> sent = {
      urp::NoFlyZone::cylinder(urp::Vec2(1000, 300), 50),
      urp::NoFlyZone::polygon({urp::Vec2(400, -400), urp::Vec2(600, -400), urp::Vec2(500, -250)})};
  req.overrides = {rb::zones_override(sent), rb::override_line("clearance_m", 15),
                   "flight_area: {min_x: -500, max_x: 2500, min_y: -800, max_y: 800}"};
  const rb::PlanInput in = rb::plan_input_from_request(req, rb::NodeDefaults{});
  ASSERT_EQ(in.scenario.no_fly_zones.size(), 2u);
  EXPECT_EQ(in.scenario.no_fly_zones[1].shape, urp::NoFlyZone::Shape::kPolygon);
  EXPECT_EQ(in.scenario.no_fly_zones[1].vertices, sent[1].vertices);
  EXPECT_DOUBLE_EQ(in.scenario.clearance_m, 15.0);
  ASSERT_TRUE(in.scenario.flight_area.has_value());
  EXPECT_DOUBLE_EQ(in.scenario.flight_area->min_m.y(), -800.0);

  // A hover plan over the cylinder: the message keeps the zones, so re-evaluation sees the incursion.
  urp::SolveResult r;
  r.plan = urp::hover_plan(in.scenario.slots(), urp::Vec2(1000, 300));
  r.evaluation = urp::evaluate(in.scenario, r.plan);
  EXPECT_NEAR(r.evaluation.no_fly_violation_m, 65.0, 1e-9);
  const urp::RelayPlan m = rb::to_plan_msg(in.scenario, r, urp::PlanMode::kStatic, "map", ros::Time(1, 0));
  EXPECT_EQ(m.no_fly_zones.size(), 2u);
  EXPECT_NEAR(m.no_fly_violation_m, 65.0, 1e-9);
  const urp::Evaluation again = urp::evaluate(rb::scenario_from_msg(m), rb::plan_from_msg(m));
  EXPECT_FALSE(again.feasible);
  EXPECT_NEAR(again.no_fly_violation_m, 65.0, 1e-9);

  int zones = 0, rings = 0;
  for (const auto& marker : rb::to_marker_array(m).markers) {
    zones += marker.ns == "no_fly_zones";
    rings += marker.ns == "no_fly_clearance";
    if (marker.ns == "no_fly_clearance") {  // the ring is the inflated zone's boundary
      const urp::NoFlyZone& zone = in.scenario.no_fly_zones.at(marker.id);
      for (const auto& q : marker.points)
        EXPECT_NEAR(urp::signed_distance_m(zone, urp::Vec2(q.x, q.y)), 15.0, 1e-6) << "zone " << marker.id;
    }
    if (marker.ns == "no_fly_zones" && marker.type == visualization_msgs::Marker::CYLINDER) {
      EXPECT_DOUBLE_EQ(marker.scale.x, 100.0);
    }
    if (marker.ns == "no_fly_zones" && marker.type == visualization_msgs::Marker::TRIANGLE_LIST) {
      EXPECT_EQ(marker.points.size(), 3u * 6u + 3u) << "3 walls of 2 triangles and a 1-triangle top";
    }
  }
  EXPECT_EQ(zones, 2);
  EXPECT_EQ(rings, 2);
}

namespace {

// A 3-slot plan with fixed start (0, 0) and end (40, -20): waypoints 0, slots 1..3, 4 at k * 2 s.
urp::RelayPlan small_plan() {
  urp::RelayPlan p;
  p.header.frame_id = "map";
  p.header.stamp = ros::Time(100, 0);
  p.slot_s = 2.0;
  p.altitude_m = 100;
  p.max_speed_mps = 10;
  p.fixed_start = p.fixed_end = true;
  p.start = rb::to_point(0, 0, 100);
  p.end = rb::to_point(40, -20, 100);
  for (int i = 1; i <= 3; ++i) p.positions.push_back(rb::to_point(10.0 * i, -5.0 * i, 100));
  p.source_power_w = {1, 1, 0};
  p.relay_power_w = {0, 1, 1};
  p.rate_relay = {3, 2, 0};
  p.rate_bob = {0, 2, 3};
  p.rate_eve = {0, 0.5, 1};
  p.alice = rb::to_point(0, 0, 0);
  p.bob = rb::to_point(50, 0, 0);
  p.eves = {rb::to_point(20, 10, 0)};
  // The scenario it carries: the same geometry, the vehicle profile's defaults sampled at 10 Hz.
  urp::Scenario s;
  s.alice = urp::Vec3(0, 0, 0);
  s.bob = urp::Vec3(50, 0, 0);
  s.eves = {urp::Vec3(20, 10, 0)};
  s.slot_s = 2.0;
  s.horizon_s = 6.0;
  s.altitude_m = 100;
  s.max_speed_mps = 10;
  s.start = urp::Vec2(0, 0);
  s.end = urp::Vec2(40, -20);
  s.vehicle.setpoint_rate_hz = 10.0;
  p.scenario_yaml = urp::to_yaml(s, urp::PlannerOptions{});
  return p;
}

urp::RelayPlan::ConstPtr shared(const urp::RelayPlan& p) { return boost::make_shared<urp::RelayPlan>(p); }

}  // namespace

// The Path has one pose per waypoint at k * slot_s, the fixed start and end included.
TEST(Trajectory, PathMatchesThePlanIncludingTheFixedEndpoints) {
  const urp::RelayPlan p = small_plan();
  const nav_msgs::Path path = rb::to_path_msg(p);
  std::vector<geometry_msgs::Point> expected = {p.start};
  for (const auto& q : p.positions) expected.push_back(q);
  expected.push_back(p.end);
  ASSERT_EQ(path.poses.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_DOUBLE_EQ((path.poses[k].header.stamp - p.header.stamp).toSec(), 2.0 * k) << "pose " << k;
    EXPECT_DOUBLE_EQ(path.poses[k].pose.position.x, expected[k].x) << "pose " << k;
    EXPECT_DOUBLE_EQ(path.poses[k].pose.position.y, expected[k].y) << "pose " << k;
  }
}

// ~trajectory is the flight reference sampled at setpoint_rate_hz: time_from_start from the stamp
// (the mission start), velocities and accelerations the curve's derivatives, yaw along the motion,
// starting and ending at rest at the fixed endpoints (issue 17: today it was one point per waypoint
// with central differences, cumulative times and no accelerations).
TEST(Trajectory, IsTheReferenceSampledAtTheSetpointRate) {
  const urp::RelayPlan p = small_plan();
  const urp::FlightReference ref = rb::reference_from_msg(p);
  const trajectory_msgs::MultiDOFJointTrajectory traj = rb::to_trajectory_msg(p);
  const double period = 0.1, duration = ref.duration_s();
  EXPECT_DOUBLE_EQ(duration, 5 * 2.0);  // 5 waypoints, one slot each
  ASSERT_EQ(traj.points.size(), static_cast<std::size_t>(std::lround(duration / period)) + 1);
  ASSERT_EQ(traj.joint_names.size(), 1u);
  EXPECT_EQ(traj.header.stamp, p.header.stamp);
  EXPECT_EQ(traj.header.frame_id, "map");
  for (std::size_t k = 0; k < traj.points.size(); ++k) {
    const auto& pt = traj.points[k];
    ASSERT_EQ(pt.transforms.size(), 1u);
    ASSERT_EQ(pt.velocities.size(), 1u);
    ASSERT_EQ(pt.accelerations.size(), 1u);
    const double t = pt.time_from_start.toSec();
    EXPECT_NEAR(t, k * period, 1e-9) << "point " << k;
    EXPECT_NEAR(pt.transforms[0].translation.x, ref.position(t).x(), 1e-9);
    EXPECT_NEAR(pt.transforms[0].translation.z, 100.0, 1e-12);
    EXPECT_NEAR(pt.velocities[0].linear.y, ref.velocity(t).y(), 1e-9);
    if (k > 0 && k + 1 < traj.points.size()) {
      EXPECT_NEAR(pt.accelerations[0].linear.x, ref.accel(t).x(), 1e-9);
    }
    EXPECT_LE(std::hypot(pt.velocities[0].linear.x, pt.velocities[0].linear.y), p.max_speed_mps + 1e-9);
    EXPECT_LE(std::abs(pt.velocities[0].angular.z), rb::scenario_from_msg(p).vehicle.max_yaw_rate_radps + 1e-9);
    // Every move here is (10, -5): the motion policy heads that way from the start.
    const double yaw = 2.0 * std::atan2(pt.transforms[0].rotation.z, pt.transforms[0].rotation.w);
    EXPECT_NEAR(yaw, std::atan2(-5.0, 10.0), 1e-9) << "point " << k;
  }
  const auto& a = traj.points.front(), &b = traj.points.back();
  EXPECT_NEAR(a.transforms[0].translation.x, 0.0, 1e-12);
  EXPECT_NEAR(b.transforms[0].translation.x, 40.0, 1e-9);
  EXPECT_NEAR(std::hypot(a.velocities[0].linear.x, a.velocities[0].linear.y), 0.0, 1e-12) << "leaves at rest";
  EXPECT_NEAR(std::hypot(b.velocities[0].linear.x, b.velocities[0].linear.y), 0.0, 1e-9) << "arrives at rest";
}

// A replan's trajectory starts at its splice, stamped there (never at the old point 0).
TEST(Trajectory, AReplanStartsAtTheSplice) {
  urp::RelayPlan p = small_plan();
  p.valid_from_s = 4.0;
  const trajectory_msgs::MultiDOFJointTrajectory traj = rb::to_trajectory_msg(p);
  const urp::FlightReference ref = rb::reference_from_msg(p);
  EXPECT_EQ(traj.header.stamp, p.header.stamp + ros::Duration(4.0));
  ASSERT_EQ(traj.points.size(), 61u);  // 4 s .. 10 s at 10 Hz
  EXPECT_EQ(traj.points[0].time_from_start.toSec(), 0.0);
  EXPECT_NEAR(traj.points[0].transforms[0].translation.x, ref.position(4.0).x(), 1e-9);
  EXPECT_NEAR(traj.points.back().time_from_start.toSec(), 6.0, 1e-9);
}

// MAVROS's setpoint_trajectory plugin waits points[k].time_from_start after sending point k (and
// points[0]'s before point 0): rebuilt here from the plugin, its send times equal each point's
// mission time when the message arrives at mavros_release_time (issue 17: cumulative times made
// the last point of the paper mission go out after 10050 s instead of 100.5 s).
TEST(Trajectory, MavrosTimingIsTheMissionClock) {
  for (const double valid_from_s : {0.0, 4.0}) {
    urp::RelayPlan p = small_plan();
    p.valid_from_s = valid_from_s;
    const trajectory_msgs::MultiDOFJointTrajectory traj = rb::to_trajectory_msg(p);
    const trajectory_msgs::MultiDOFJointTrajectory mav = rb::to_mavros_trajectory_msg(traj);
    ASSERT_EQ(mav.points.size(), traj.points.size());
    EXPECT_EQ(mav.header.stamp, traj.header.stamp);
    const ros::Time receipt = rb::mavros_release_time(mav);
    EXPECT_NEAR((traj.header.stamp - receipt).toSec(), 0.1, 1e-9) << "one interval ahead of the first point";
    ros::Time send = receipt + mav.points[0].time_from_start;  // the plugin's timer chain
    for (std::size_t k = 0; k < mav.points.size(); ++k) {
      const ros::Time mission = traj.header.stamp + traj.points[k].time_from_start;
      EXPECT_NEAR((send - mission).toSec(), 0.0, 1e-9) << "point " << k << " (valid_from " << valid_from_s << ")";
      EXPECT_EQ(mav.points[k].transforms[0].translation.x, traj.points[k].transforms[0].translation.x);
      EXPECT_GT(mav.points[k].time_from_start.toSec(), 0.0) << "a zero wait";
      send += mav.points[k].time_from_start;
    }
    // The running sum from the stamp (mavros_point_times) is the same clock.
    const std::vector<ros::Time> due = rb::mavros_point_times(mav);
    for (std::size_t k = 0; k < due.size(); ++k)
      EXPECT_EQ(due[k], traj.header.stamp + traj.points[k].time_from_start) << "point " << k;
    // Received late, only the points MAVROS can still send on time remain, restamped.
    const ros::Time late = traj.header.stamp + ros::Duration(1.05);
    const trajectory_msgs::MultiDOFJointTrajectory rest = rb::mavros_suffix(mav, late);
    ASSERT_FALSE(rest.points.empty());
    EXPECT_GE(rb::mavros_release_time(rest), late);
    EXPECT_NEAR((rest.header.stamp - traj.header.stamp).toSec(), 1.2, 1e-9);
    EXPECT_EQ(rest.points.size(), mav.points.size() - 12);
  }
}

// The vehicle profile travels in RelayPlan both ways, so any consumer rebuilds the reference.
// A replan or a segment rebuilds its scenario from the running plan's message: the battery
// budget, the objective and a mission under way's carried state (energy used included) must
// travel with it, else a replan would plan without the budget, for the rate, from rest.
TEST(Conversions, BudgetObjectiveAndCarriedStateRoundTripThroughThePlan) {
  urp::Scenario s;
  urp::PlannerOptions o;
  urp::load_scenario_file(std::string(UAV_RELAY_TEST_SOURCE_DIR) + "/config/quadrotor.yaml", s, o);
  s.max_energy_j = 30000.0;
  s.energy_reserve_j = 2000.0;
  s.objective = urp::Objective::kSecrecyEnergyEfficiency;
  urp::InitialState st;
  st.elapsed_s = 20.0;
  st.velocity_mps = urp::Vec2(3.0, -1.0);
  st.relay_received_bits_per_hz = 50.0;
  st.relay_buffer_bits_per_hz = 12.5;
  st.eve_information_bits_per_hz = {7.25};
  st.source_energy_j = 0.2;
  st.relay_energy_j = 0.05;
  st.propulsion_energy_j = 3100.0;
  s.initial_state = st;
  urp::SolveResult r;
  r.plan = urp::hover_plan(s.slots(), urp::Vec2(300, -100));
  r.evaluation = urp::evaluate(s, r.plan);
  const urp::RelayPlan m = rb::to_plan_msg(s, r, urp::PlanMode::kAlternating, "map", ros::Time(5, 0));
  EXPECT_NE(m.scenario_yaml.find("max_energy_j: 30000"), std::string::npos) << m.scenario_yaml;
  EXPECT_NE(m.scenario_yaml.find("objective: secrecy_energy_efficiency"), std::string::npos) << m.scenario_yaml;
  const urp::Scenario back = rb::scenario_from_msg(m);
  ASSERT_TRUE(back.max_energy_j && back.energy_reserve_j);
  EXPECT_EQ(*back.max_energy_j, 30000.0);
  EXPECT_EQ(*back.energy_reserve_j, 2000.0);
  EXPECT_EQ(back.objective, urp::Objective::kSecrecyEnergyEfficiency);
  ASSERT_TRUE(back.initial_state);
  const urp::InitialState& b = *back.initial_state;
  EXPECT_EQ(b.elapsed_s, st.elapsed_s);
  EXPECT_EQ(b.velocity_mps, st.velocity_mps);
  EXPECT_EQ(b.relay_received_bits_per_hz, st.relay_received_bits_per_hz);
  EXPECT_EQ(b.relay_buffer_bits_per_hz, st.relay_buffer_bits_per_hz);
  EXPECT_EQ(b.eve_information_bits_per_hz, st.eve_information_bits_per_hz);
  EXPECT_EQ(b.source_energy_j, st.source_energy_j);
  EXPECT_EQ(b.relay_energy_j, st.relay_energy_j);
  EXPECT_EQ(b.propulsion_energy_j, st.propulsion_energy_j);
  EXPECT_DOUBLE_EQ(back.usable_energy_j(), 30000.0 - 2000.0 - 3100.0) << "the energy used so far counts";
  // Without them: no budget, the rate, a fresh start.
  urp::Scenario plain;
  urp::SolveResult pr;
  pr.plan = urp::hover_plan(plain.slots(), urp::Vec2(300, -100));
  pr.evaluation = urp::evaluate(plain, pr.plan);
  const urp::Scenario plain_back = rb::scenario_from_msg(rb::to_plan_msg(plain, pr, urp::PlanMode::kAlternating, "map", ros::Time(5, 0)));
  EXPECT_FALSE(plain_back.max_energy_j || plain_back.initial_state);
  EXPECT_EQ(plain_back.objective, urp::Objective::kSecrecyRate);
}

TEST(Conversions, VehicleProfileRoundTripsThroughThePlan) {
  urp::Scenario s;
  urp::PlannerOptions o;
  urp::load_scenario_file(std::string(UAV_RELAY_TEST_SOURCE_DIR) + "/config/quadrotor.yaml", s, o);
  s.horizon_s = 10.0;
  s.start = urp::Vec2(0, 0);
  s.end = urp::Vec2(60, 0);
  s.vehicle.start_velocity_mps = urp::Vec2(9.0, -0.5);  // a valid fixed wing: above its min speed,
  s.vehicle.end_at_rest = false;                         // never at rest
  s.vehicle.yaw_policy = urp::YawPolicy::kFaceBob;
  s.vehicle.fixed_yaw_rad = 0.25;
  s.vehicle.setpoint_rate_hz = 25.0;
  s.vehicle.start_altitude_m = 20.0;
  s.vehicle.propulsion.kind = urp::PropulsionKind::kFixedWing;  // the model travels with the plan
  s.vehicle.propulsion.rotary_wing.weight_n = 30.0;
  s.vehicle.propulsion.fixed_wing.min_speed_mps = 8.0;
  urp::SolveResult r;
  r.plan = urp::hover_plan(s.slots(), urp::Vec2(30, 0));
  r.evaluation = urp::evaluate(s, r.plan);
  const urp::RelayPlan m = rb::to_plan_msg(s, r, urp::PlanMode::kPower, "map", ros::Time(5, 0));
  EXPECT_NE(m.scenario_yaml.find("yaw_policy: face_bob"), std::string::npos) << m.scenario_yaml;
  EXPECT_NE(m.scenario_yaml.find("propulsion: fixed_wing"), std::string::npos) << m.scenario_yaml;
  EXPECT_EQ(m.move_propulsion_power_w.size(), static_cast<size_t>(s.moves()));
  EXPECT_NE(m.propulsion_note.find("fixed wing cannot hover"), std::string::npos) << m.propulsion_note;  // a hover plan
  EXPECT_NE(m.scenario_yaml.find("start_altitude_m: 20"), std::string::npos) << m.scenario_yaml;
  const urp::Scenario back = rb::scenario_from_msg(m);
  EXPECT_TRUE(back.vehicle == s.vehicle);
  const urp::FlightReference a(s, r.plan), b = rb::reference_from_msg(m);
  for (double t = -1.0; t <= a.duration_s() + 1.0; t += 0.05) {
    EXPECT_EQ(a.position(t), b.position(t)) << "t = " << t;
    EXPECT_EQ(a.velocity(t), b.velocity(t)) << "t = " << t;
  }
  EXPECT_DOUBLE_EQ(m.reference_duration_s, a.duration_s());
  EXPECT_DOUBLE_EQ(m.reference_worst_accel_mps2, a.worst_accel_mps2());
  EXPECT_GT(m.reference_secrecy_ratio, 0.0);

  auto with = [&m](const std::string& from, const std::string& to) {
    urp::RelayPlan bad = m;
    const auto at = bad.scenario_yaml.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) bad.scenario_yaml.replace(at, from.size(), to);
    return bad;
  };
  try {
    rb::scenario_from_msg(with("yaw_policy: face_bob", "yaw_policy: spin"));
    ADD_FAILURE() << "an unknown yaw policy was accepted";
  } catch (const urp::InputError& e) {
    EXPECT_EQ(e.source(), "plan.scenario_yaml") << e.what();
    EXPECT_EQ(e.field(), "vehicle.yaw_policy") << e.what();
  }
  EXPECT_THROW(rb::reference_from_msg(with("setpoint_rate_hz: 25", "setpoint_rate_hz: 0")), urp::InputError);
  urp::RelayPlan old = m;
  old.scenario_yaml.clear();  // a plan from before scenario_yaml
  EXPECT_THROW(rb::scenario_from_msg(old), urp::InputError);
}

TEST(Replay, FliesTheWaypointsOnTheMissionClock) {
  const urp::RelayPlan p = small_plan();
  EXPECT_EQ(rb::replay_problem(p), "");
  EXPECT_DOUBLE_EQ(rb::replay_duration(p), 8.0);
  EXPECT_DOUBLE_EQ(rb::position_at(p, 0.0).x, 0.0);   // the fixed start
  EXPECT_DOUBLE_EQ(rb::position_at(p, 1.0).x, 5.0);   // halfway to slot 0's waypoint (t = 2)
  EXPECT_DOUBLE_EQ(rb::position_at(p, 2.0).x, 10.0);
  EXPECT_DOUBLE_EQ(rb::position_at(p, 3.0).y, -7.5);
  EXPECT_DOUBLE_EQ(rb::position_at(p, 8.0).x, 40.0);  // the fixed end
  EXPECT_DOUBLE_EQ(rb::position_at(p, 9.0).x, 40.0);  // held
  EXPECT_EQ(rb::slot_at(p, 0.0), 0);
  EXPECT_EQ(rb::slot_at(p, 3.9), 1);
  EXPECT_EQ(rb::slot_at(p, 7.0), 2);
  EXPECT_NEAR(rb::heading_at(p, 3.0), std::atan2(-5.0, 10.0), 1e-12);
  urp::RelayPlan bad = p;
  bad.relay_power_w.pop_back();
  EXPECT_NE(rb::replay_problem(bad), "");
}

// Issue 14 item 7: a plan with a NaN Alice or eve is refused, not replayed.
TEST(Replay, RefusesNonFiniteNodes) {
  urp::RelayPlan p = small_plan();
  p.alice.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(rb::replay_problem(p).find("alice"), std::string::npos);
  p = small_plan();
  p.eves[0].y = std::numeric_limits<double>::infinity();
  EXPECT_NE(rb::replay_problem(p).find("eve"), std::string::npos);
  rb::Replay replay(1.0, false);
  EXPECT_NE(replay.offer(shared(p), ros::Time(100, 0)), "");
  EXPECT_FALSE(replay.current());
}

// The buffer and secrecy totals are the integrals of the rates: at the end of the replay they
// equal the plan's sums times slot_s, and the buffer is what the relay received but not forwarded.
TEST(Replay, AccumulatesBufferAndSecrecyBits) {
  urp::RelayPlan p = small_plan();
  p.has_bandwidth = true;
  p.bandwidth_hz = 1e6;
  rb::Replay replay(2.0, false);  // 2 mission seconds per ROS second
  ASSERT_EQ(replay.offer(shared(p), ros::Time(100, 0)), "");
  urp::RelayState s;
  ASSERT_TRUE(replay.tick(ros::Time(101, 0), s));  // mission time 2: slot 0 done
  EXPECT_DOUBLE_EQ(s.t_s, 2.0);
  EXPECT_DOUBLE_EQ(s.received_bits_per_hz, 3 * 2.0);
  EXPECT_DOUBLE_EQ(s.buffer_bits_per_hz, 3 * 2.0);
  EXPECT_EQ(s.mission_time, ros::Time(102, 0)) << "the stamp of the Path pose the UAV is at";
  for (int k = 1; k <= 10; ++k) replay.tick(ros::Time(101, 0) + ros::Duration(0.37 * k), s);
  ASSERT_TRUE(replay.tick(ros::Time(110, 0), s));
  EXPECT_TRUE(s.finished);
  EXPECT_NEAR(s.received_bits_per_hz, (3 + 2 + 0) * 2.0, 1e-12);
  EXPECT_NEAR(s.buffer_bits_per_hz, (5 - 5) * 2.0, 1e-12);
  EXPECT_NEAR(s.secrecy_bits_per_hz, ((0 - 0) + (2 - 0.5) + (3 - 1)) * 2.0, 1e-12);
  EXPECT_NEAR(s.secrecy_bits, s.secrecy_bits_per_hz * 1e6, 1e-3);
}

// A replan with a later valid time takes over from that time on; a plain plan replaces at once.
TEST(Replay, SwitchesToAReplanAtItsSpliceTime) {
  const urp::RelayPlan a = small_plan();
  urp::RelayPlan b = small_plan();
  for (auto& q : b.positions) q.y += 100;  // the replan flies elsewhere after the splice
  b.valid_from_s = 4.0;
  rb::Replay replay(1.0, false);
  urp::RelayState s;
  rb::Replay::Tick ev;
  ASSERT_EQ(replay.offer(shared(a), ros::Time(100, 0)), "");
  replay.tick(ros::Time(101, 0), s);
  ASSERT_EQ(replay.offer(shared(b), ros::Time(101, 0)), "");
  ASSERT_TRUE(replay.pending());
  replay.tick(ros::Time(103, 500000000), s, &ev);  // mission time 3.5: still the old plan
  EXPECT_FALSE(ev.switched);
  EXPECT_DOUBLE_EQ(s.position.y, rb::position_at(a, 3.5).y);
  const double secrecy_before = s.secrecy_bits_per_hz;
  replay.tick(ros::Time(104, 500000000), s, &ev);  // 4.5: the replan
  EXPECT_TRUE(ev.switched);
  EXPECT_DOUBLE_EQ(s.t_s, 4.5) << "the same mission clock across the splice";
  EXPECT_DOUBLE_EQ(s.position.y, rb::position_at(b, 4.5).y);
  EXPECT_GE(s.secrecy_bits_per_hz, secrecy_before) << "the totals carry on across the splice";
  EXPECT_FALSE(replay.pending());

  urp::RelayPlan c = small_plan();
  c.header.stamp = ros::Time(105, 0);  // a new mission: replaces at once, from its own start
  ASSERT_EQ(replay.offer(shared(c), ros::Time(105, 0)), "");
  replay.tick(ros::Time(105, 0), s);
  EXPECT_DOUBLE_EQ(s.t_s, 0.0);
  EXPECT_EQ(s.plan_stamp, ros::Time(105, 0));
}

// Issue 14 item 7: with use_sim_time, a clock jumping back (1002 s to 10 s) restarts the replay at
// the new time instead of freezing at slot 0 until the clock catches up.
TEST(Replay, ResetsOnABackwardClockJump) {
  urp::RelayPlan p = small_plan();
  p.header.stamp = ros::Time(1000, 0);
  rb::Replay replay(1.0, false);
  urp::RelayState s;
  rb::Replay::Tick ev;
  ASSERT_EQ(replay.offer(shared(p), ros::Time(1000, 0)), "");
  replay.tick(ros::Time(1002, 0), s);
  EXPECT_DOUBLE_EQ(s.t_s, 2.0);
  replay.tick(ros::Time(10, 0), s, &ev);
  EXPECT_TRUE(ev.clock_reset);
  EXPECT_DOUBLE_EQ(s.t_s, 0.0);
  EXPECT_DOUBLE_EQ(s.received_bits_per_hz, 0.0);
  replay.tick(ros::Time(13, 0), s, &ev);
  EXPECT_FALSE(ev.clock_reset);
  EXPECT_DOUBLE_EQ(s.t_s, 3.0) << "the replay runs on from the jump, not frozen at slot 0";
  EXPECT_EQ(s.slot, 1);
  // Issue 20: the plan arriving again (a latched topic re-delivered, a republish) keeps the
  // restarted clock: before, it restarted at its stamp and the UAV teleported back to t = 0.
  ASSERT_EQ(replay.offer(shared(p), ros::Time(13, 0)), "");
  replay.tick(ros::Time(13, 0), s, &ev);
  EXPECT_DOUBLE_EQ(s.t_s, 3.0) << "the same plan again sent the replay back to t = 0";
  replay.tick(ros::Time(14, 0), s, &ev);
  EXPECT_DOUBLE_EQ(s.t_s, 4.0);
  // A replan of it (same stamp, a splice at mission time 6 s) takes over on the restarted clock.
  urp::RelayPlan r = small_plan();
  r.header.stamp = p.header.stamp;
  r.valid_from_s = 6.0;
  ASSERT_EQ(replay.offer(shared(r), ros::Time(14, 0)), "");
  EXPECT_TRUE(replay.pending()) << "the splice at 6 s is still ahead on the restarted clock";
  replay.tick(ros::Time(16, 500000000), s, &ev);
  EXPECT_TRUE(ev.switched);
  EXPECT_DOUBLE_EQ(s.t_s, 6.5);
}

TEST(Parameters, NodeDefaultsKeepTheScenarioText) {
  XmlRpc::XmlRpcValue t = paper_tree();
  const rb::NodeDefaults d = rb::node_defaults_from_xmlrpc(t);
  urp::Scenario s;
  urp::PlannerOptions o;
  urp::load_scenario_string(d.scenario_yaml, s, o);
  EXPECT_EQ(s.slots(), d.scenario.slots());
  EXPECT_EQ(*s.start, *d.scenario.start);
  EXPECT_EQ(d.world_frame, "map");
}

// Issue 14 item 5: `alice = [1e200, 0, 0]` with free endpoints made the service answer "internal
// error" (a std::length_error); it is a request error naming the field now.
TEST(Conversions, EveUncertaintyTravelsInTheRequestAndThePlan) {
  urp::PlanRequest req = basic_request();
  req.eve_uncertainty_radius_m = {75.0};
  const rb::PlanInput in = rb::plan_input_from_request(req, paper_defaults());
  ASSERT_EQ(in.scenario.eve_uncertainty_m.size(), 1u);
  EXPECT_EQ(in.scenario.eve_radius_m(0), 75.0);
  EXPECT_TRUE(rb::plan_input_from_request(basic_request(), paper_defaults()).scenario.eve_uncertainty_m.empty());

  urp::Scenario s = in.scenario;
  s.slot_s = 4.0;
  urp::SolveResult r;
  r.plan = urp::hover_plan(s.slots(), urp::Vec2(1000, 0));
  for (int n = 1; n < s.slots(); ++n) r.plan.relay_power_w[n] = 0.001;
  r.evaluation = urp::evaluate(s, r.plan);
  const urp::RelayPlan m = rb::to_plan_msg(s, r, urp::PlanMode::kPower, "world", ros::Time(5, 0));
  EXPECT_EQ(m.avg_guaranteed_secrecy_rate_bps_hz, r.evaluation.avg_guaranteed_secrecy_rate_bps_hz);
  EXPECT_LT(m.avg_guaranteed_secrecy_rate_bps_hz, m.avg_secrecy_rate_bps_hz) << "the hover point is near the disk";
  const urp::Scenario s2 = rb::scenario_from_msg(m);
  EXPECT_EQ(s2.eve_uncertainty_m, s.eve_uncertainty_m);
  EXPECT_EQ(urp::evaluate(s2, rb::plan_from_msg(m)).guaranteed_secrecy_rate_bits_per_hz,
            r.evaluation.guaranteed_secrecy_rate_bits_per_hz);
}


TEST(Conversions, EveUncertaintyNeedsOneRadiusPerEve) {
  urp::PlanRequest req = basic_request();
  req.eve_uncertainty_radius_m = {75.0, 10.0};
  EXPECT_EQ(request_error(req).rfind("eve_uncertainty_radius_m: must be empty or have one radius per eve", 0), 0u)
      << request_error(req);
  req.eve_uncertainty_radius_m = {-1.0};
  EXPECT_NE(request_error(req).find("uncertainty_radius_m"), std::string::npos) << request_error(req);
}

TEST(Conversions, HugeCoordinatesAreRefusedNamingTheField) {
  urp::PlanRequest r = basic_request();
  r.alice = rb::to_point(1e200, 0, 0);
  r.start = r.end = urp::PlanRequest::ENDPOINT_FREE;
  EXPECT_NE(request_error(r).find("alice: every coordinate must be a finite number in"), std::string::npos) << request_error(r);
  r = basic_request();
  r.overrides = {"altitude_m: 1e-300"};
  EXPECT_NE(request_error(r).find("altitude_m: must be at least 1 m above"), std::string::npos) << request_error(r);
}

// Issue 14 item 10: static and ferry ignore the endpoints, so a start inside a zone is accepted.
TEST(Conversions, StaticAndFerryAcceptAStartInsideAZone) {
  urp::PlanRequest r = basic_request();
  r.start = urp::PlanRequest::ENDPOINT_FIXED;
  r.start_point = rb::to_point(200, -100, 0);
  r.overrides = {"no_fly_zones: [{center: [200, -100], radius_m: 50}]"};
  EXPECT_NE(request_error(r).find("start: [200, -100] lies inside no_fly_zones[0]"), std::string::npos) << request_error(r);
  for (const char* mode : {"static", "ferry"}) {
    r.mode = mode;
    EXPECT_EQ(request_error(r), "") << mode;
  }
}
