// ROS-side unit tests without a master: the rosparam loader and the msg <-> core conversions.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/ros/conversions.h"
#include "uav_relay_planner/ros/parameters.h"
#include "uav_relay_planner/ros/replay.h"
#include "uav_relay_planner/io/scenario_io.h"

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
  rb::NodeDefaults d;
  XmlRpc::XmlRpcValue t = paper_tree();
  rb::load_scenario_xmlrpc(t, d.scenario, d.options);
  return d;
}

urp::PlanRelayRequest basic_request() {
  urp::PlanRelayRequest r;
  r.alice = rb::to_point(0, 0, 0);
  r.bob = rb::to_point(2000, 0, 0);
  r.eves.push_back(rb::to_point(1000, 100, 0));
  return r;
}

std::string request_error(const urp::PlanRelayRequest& r) {
  try {
    rb::plan_input_from_request(r, paper_defaults());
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

TEST(Conversions, ZeroFieldsTakeTheDefaults) {
  const rb::PlanInput in = rb::plan_input_from_request(basic_request(), paper_defaults());
  EXPECT_EQ(in.scenario.slots(), 200);
  EXPECT_DOUBLE_EQ(in.scenario.altitude_m, 100.0);
  EXPECT_DOUBLE_EQ(in.scenario.source_power_dbm, 10.0);
  ASSERT_TRUE(in.scenario.start);
  EXPECT_EQ(*in.scenario.start, urp::Vec2(200, -100));
  EXPECT_EQ(in.mode, urp::default_plan_mode());
  EXPECT_EQ(in.options.max_outer_iterations, 30);
}

TEST(Conversions, RequestFieldsOverrideTheDefaults) {
  urp::PlanRelayRequest r = basic_request();
  r.eves.push_back(rb::to_point(500, -80, 0));
  r.slot_s = 2.0;
  r.altitude_m = 120;
  r.free_start = true;
  r.fixed_end = true;
  r.end = rb::to_point(1900, 50, 7);
  r.mode = "trajectory";
  r.max_outer_iterations = 3;
  r.time_limit_s = 5;
  const rb::PlanInput in = rb::plan_input_from_request(r, paper_defaults());
  EXPECT_EQ(in.scenario.eves.size(), 2u);
  EXPECT_EQ(in.scenario.slots(), 50);
  EXPECT_DOUBLE_EQ(in.scenario.altitude_m, 120.0);
  EXPECT_FALSE(in.scenario.start);
  ASSERT_TRUE(in.scenario.end);
  EXPECT_EQ(*in.scenario.end, urp::Vec2(1900, 50));
  EXPECT_EQ(in.mode, urp::PlanMode::kTrajectory);
  EXPECT_EQ(in.options.max_outer_iterations, 3);
  EXPECT_DOUBLE_EQ(in.options.time_limit_s, 5.0);
}

TEST(Conversions, BadRequestsNameTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    const char* field;
    std::function<void(urp::PlanRelayRequest&)> edit;
  };
  const std::vector<Case> cases = {
      {"slot_s", [&](urp::PlanRelayRequest& r) { r.slot_s = nan; }},
      {"alice", [&](urp::PlanRelayRequest& r) { r.alice.x = nan; }},
      {"source_power_dbm", [](urp::PlanRelayRequest& r) { r.source_power_dbm = -1000; }},
      {"slot_s", [](urp::PlanRelayRequest& r) { r.slot_s = 1000; }},     // N = 0 slots
      {"slot_s", [](urp::PlanRelayRequest& r) { r.slot_s = 0.001; }},    // N = 100000 > cap
      {"start/end", [](urp::PlanRelayRequest& r) {
         r.fixed_start = r.fixed_end = true;
         r.end.x = 1e6;
       }},
      {"eves", [](urp::PlanRelayRequest& r) { r.eves.clear(); }},
      {"mode", [](urp::PlanRelayRequest& r) { r.mode = "static-ish"; }},
      {"start", [](urp::PlanRelayRequest& r) { r.free_start = r.fixed_start = true; }},
      {"no_fly_zones[0].radius_m", [](urp::PlanRelayRequest& r) { r.no_fly_zones.resize(1); }},  // radius 0
      {"no_fly_zones[0].type", [](urp::PlanRelayRequest& r) {
         r.no_fly_zones.resize(1);
         r.no_fly_zones[0].type = 7;
       }},
      {"no_fly_zones[0].vertices", [](urp::PlanRelayRequest& r) {
         r.no_fly_zones.resize(1);
         r.no_fly_zones[0].type = urp::KeepOutZone::POLYGON;
         r.no_fly_zones[0].vertices = {rb::to_point(0, 0, 0), rb::to_point(1, 1, 0), rb::to_point(2, 2, 0)};
       }},
      {"no_fly_zones", [](urp::PlanRelayRequest& r) {
         r.clear_zones = true;
         r.no_fly_zones.resize(1);
       }},
      {"flight_area", [](urp::PlanRelayRequest& r) { r.free_flight_area = r.fixed_flight_area = true; }},
      {"flight_area", [](urp::PlanRelayRequest& r) { r.fixed_flight_area = true; }},  // min == max
      {"clearance_m", [](urp::PlanRelayRequest& r) { r.clearance_m = -4; }},
      {"max_outer_iterations", [](urp::PlanRelayRequest& r) { r.max_outer_iterations = -2; }},
      {"time_limit_s", [](urp::PlanRelayRequest& r) { r.time_limit_s = -1; }},
      {"altitude_m", [](urp::PlanRelayRequest& r) { r.altitude_m = -5; }},
  };
  for (const auto& c : cases) {
    urp::PlanRelayRequest r = basic_request();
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
  ASSERT_EQ(path.poses.size(), 25u);
  EXPECT_DOUBLE_EQ((path.poses[2].header.stamp - m.header.stamp).toSec(), 2.5 * 4.0);
  const visualization_msgs::MarkerArray markers = rb::to_marker_array(m);
  ASSERT_FALSE(markers.markers.empty());
  EXPECT_EQ(markers.markers.front().action, visualization_msgs::Marker::DELETEALL);
}

// Zones and the flight area travel in the request and in the plan, the plan's evaluation counts
// them, and the markers draw each zone and its clearance ring.
TEST(Conversions, NoFlyZonesRoundTripThroughRequestPlanAndMarkers) {
  urp::PlanRelayRequest req = basic_request();
  urp::KeepOutZone cylinder, polygon;
  cylinder.type = urp::KeepOutZone::CYLINDER;
  cylinder.center = rb::to_point(1000, 300, 0);
  cylinder.radius_m = 50;
  polygon.type = urp::KeepOutZone::POLYGON;
  polygon.vertices = {rb::to_point(400, -400, 0), rb::to_point(600, -400, 0), rb::to_point(500, -250, 0)};
  req.no_fly_zones = {cylinder, polygon};
  req.clearance_m = 15;
  req.fixed_flight_area = true;
  req.flight_area_min = rb::to_point(-500, -800, 0);
  req.flight_area_max = rb::to_point(2500, 800, 0);
  const rb::PlanInput in = rb::plan_input_from_request(req, rb::NodeDefaults{});
  ASSERT_EQ(in.scenario.no_fly_zones.size(), 2u);
  EXPECT_EQ(in.scenario.no_fly_zones[1].shape, urp::NoFlyZone::Shape::kPolygon);
  EXPECT_DOUBLE_EQ(in.scenario.clearance_m, 15.0);
  ASSERT_TRUE(in.scenario.flight_area.has_value());
  EXPECT_DOUBLE_EQ(in.scenario.flight_area->min_m.y(), -800.0);

  // A hover plan over the cylinder: the message keeps the zones, so re-evaluation sees the incursion.
  urp::SolveResult r;
  r.plan = urp::hover_plan(in.scenario.slots(), urp::Vec2(1000, 300));
  r.evaluation = urp::evaluate(in.scenario, r.plan);
  EXPECT_NEAR(r.evaluation.no_fly_violation_m, 65.0, 1e-9);
  const urp::RelayPlan m = rb::to_plan_msg(in.scenario, r, urp::PlanMode::kStatic, "world", ros::Time(1, 0));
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

  // clear_zones drops the node's default zones.
  rb::NodeDefaults defaults;
  defaults.scenario.no_fly_zones = in.scenario.no_fly_zones;
  urp::PlanRelayRequest plain = basic_request();
  EXPECT_EQ(rb::plan_input_from_request(plain, defaults).scenario.no_fly_zones.size(), 2u);
  plain.clear_zones = true;
  EXPECT_TRUE(rb::plan_input_from_request(plain, defaults).scenario.no_fly_zones.empty());
}

TEST(Replay, InterpolatesBetweenSlotMidpoints) {
  urp::RelayPlan p;
  p.slot_s = 2.0;
  for (int i = 0; i < 3; ++i) p.positions.push_back(rb::to_point(10.0 * i, -5.0 * i, 100));
  p.source_power_w = {1, 1, 0};
  p.relay_power_w = {0, 1, 1};
  EXPECT_EQ(rb::replay_problem(p), "");
  EXPECT_DOUBLE_EQ(rb::position_at(p, 0.0).x, 0.0);   // held before the first midpoint (t = 1)
  EXPECT_DOUBLE_EQ(rb::position_at(p, 1.0).x, 0.0);
  EXPECT_DOUBLE_EQ(rb::position_at(p, 2.0).x, 5.0);   // halfway between midpoints 1 and 3
  EXPECT_DOUBLE_EQ(rb::position_at(p, 3.0).y, -5.0);
  EXPECT_DOUBLE_EQ(rb::position_at(p, 6.0).x, 20.0);  // held after the last midpoint (t = 5)
  EXPECT_EQ(rb::slot_at(p, 0.0), 0);
  EXPECT_EQ(rb::slot_at(p, 3.9), 1);
  EXPECT_EQ(rb::slot_at(p, 6.0), 2);
  p.relay_power_w.pop_back();
  EXPECT_NE(rb::replay_problem(p), "");
}

// Issue 14 item 5: `alice = [1e200, 0, 0]` with free endpoints made the service answer "internal
// error" (a std::length_error); it is a request error naming the field now.
TEST(Conversions, HugeCoordinatesAreRefusedNamingTheField) {
  urp::PlanRelayRequest r = basic_request();
  r.alice = rb::to_point(1e200, 0, 0);
  r.free_start = r.free_end = true;
  EXPECT_EQ(request_error(r).rfind("alice: every coordinate must be a finite number in", 0), 0u) << request_error(r);
  r = basic_request();
  r.altitude_m = 1e-300;
  EXPECT_EQ(request_error(r).rfind("altitude_m: must be at least 1 m above", 0), 0u) << request_error(r);
}

// Issue 14 item 10: static and ferry ignore the endpoints, so a start inside a zone is accepted.
TEST(Conversions, StaticAndFerryAcceptAStartInsideAZone) {
  urp::PlanRelayRequest r = basic_request();
  r.fixed_start = true;
  r.start = rb::to_point(200, -100, 0);
  urp::KeepOutZone zone;
  zone.type = urp::KeepOutZone::CYLINDER;
  zone.center = rb::to_point(200, -100, 0);
  zone.radius_m = 50;
  r.no_fly_zones.push_back(zone);
  EXPECT_NE(request_error(r).find("start: [200, -100] lies inside no_fly_zones[0]"), std::string::npos) << request_error(r);
  for (const char* mode : {"static", "ferry"}) {
    r.mode = mode;
    EXPECT_EQ(request_error(r), "") << mode;
  }
}
