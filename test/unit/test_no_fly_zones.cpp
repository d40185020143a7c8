// No-fly zones (issue 5): the shared geometry, validation, the evaluator's incursion check, the
// OMPL initial path and its time parameterisation, and the planner keeping every iterate out of
// the zones. Each test is a scenario, a claim, and an assertion that says what was seen.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "uav_relay_planner/modes/baselines.h"
#include "uav_relay_planner/starts/baseline_plans.h"
#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/starts/initial_path.h"
#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/model/no_fly_zone.h"
#include "uav_relay_planner/model/scenario.h"
#include "uav_relay_planner/io/scenario_io.h"

namespace urp = uav_relay_planner;
using urp::NoFlyZone;
using urp::Vec2;

namespace {

NoFlyZone square(const Vec2& c, double half) {
  return NoFlyZone::polygon({c + Vec2(-half, -half), c + Vec2(half, -half), c + Vec2(half, half), c + Vec2(-half, half)});
}

// Deepest sampled penetration of segment a-b: the brute-force reference.
double sampled_penetration(const NoFlyZone& z, const Vec2& a, const Vec2& b, double clearance, int samples = 20001) {
  double worst = -1e300;
  for (int i = 0; i < samples; ++i)
    worst = std::max(worst, urp::penetration_m(z, a + (double(i) / (samples - 1)) * (b - a), clearance));
  return worst;
}

std::string describe(const urp::SolveResult& r) {
  return "status " + urp::to_string(r.status) + ", avg " + std::to_string(r.evaluation.avg_secrecy_rate_bps_hz) +
         " bps/Hz, max violation " + std::to_string(r.evaluation.max_violation) + " (" +
         r.evaluation.violations.worst() + "), no-fly incursion " + std::to_string(r.evaluation.no_fly_violation_m) +
         " m, message: " + r.message;
}

// The paper scenario on coarse slots (T = 100 s, 2.5 s slots: N = 40), fixed endpoints.
urp::Scenario coarse_paper() {
  urp::Scenario s;
  s.slot_s = 2.5;
  return s;
}

// Independent check of a plan against the zones: every slot and every straight flight, sampled.
double sampled_incursion(const urp::Scenario& s, const urp::Plan& plan) {
  const std::vector<Vec2> path = urp::flown_path(s, plan);
  double worst = 0.0;
  for (size_t i = 0; i + 1 < path.size(); ++i)
    for (const NoFlyZone& z : s.no_fly_zones)
      worst = std::max(worst, sampled_penetration(z, path[i], path[i + 1], s.clearance_m, 201));
  return worst;
}

}  // namespace

// ----- geometry ------------------------------------------------------------------------------

TEST(NoFlyGeometry, SegmentPenetrationMatchesDenseSamplingForCylindersAndPolygons) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-300.0, 300.0);
  const std::vector<NoFlyZone> zones{NoFlyZone::cylinder(Vec2(10, -20), 80.0), square(Vec2(-30, 40), 70.0),
                                     NoFlyZone::polygon({Vec2(0, 0), Vec2(150, 20), Vec2(60, 140)})};
  for (const NoFlyZone& z : zones) {
    for (int trial = 0; trial < 150; ++trial) {
      const Vec2 a(coord(rng), coord(rng)), b(coord(rng), coord(rng));
      const double exact = urp::segment_penetration_m(z, a, b, 15.0);
      const double sampled = sampled_penetration(z, a, b, 15.0);
      // Far segments report an upper bound of a negative value; near and crossing ones are exact.
      if (sampled > -1.0) {
        EXPECT_NEAR(exact, sampled, 0.05) << "segment (" << a.transpose() << ") -> (" << b.transpose() << ")";
      } else {
        EXPECT_GE(exact, sampled - 1e-9);
        EXPECT_LT(exact, 0.0);
      }
    }
  }
}

TEST(NoFlyGeometry, SeparatingHalfPlaneKeepsTheSegmentAndExcludesTheInflatedZone) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coord(-400.0, 400.0);
  const double clearance = 10.0;
  const std::vector<NoFlyZone> zones{NoFlyZone::cylinder(Vec2(0, 0), 100.0), square(Vec2(20, -10), 90.0)};
  int checked = 0;
  for (const NoFlyZone& z : zones) {
    for (int trial = 0; trial < 300; ++trial) {
      const Vec2 a(coord(rng), coord(rng)), b(coord(rng), coord(rng));
      if (urp::segment_penetration_m(z, a, b, clearance) >= 0.0) continue;  // only clear segments
      const urp::HalfPlane h = urp::separating_half_plane(z, a, b, clearance);
      EXPECT_GE(h.slack_m(a), -1e-9);
      EXPECT_GE(h.slack_m(b), -1e-9);
      // Every point of the inflated zone's boundary is on the other side.
      for (int k = 0; k < 360; ++k) {
        const Vec2 u(std::cos(k * M_PI / 180.0), std::sin(k * M_PI / 180.0));
        const Vec2 edge = (z.shape == NoFlyZone::Shape::kCylinder ? z.center + z.radius_m * u
                                                                   : *std::max_element(z.vertices.begin(), z.vertices.end(),
                                                                                       [&](const Vec2& p, const Vec2& q) {
                                                                                         return u.dot(p) < u.dot(q);
                                                                                       })) +
                          clearance * u;
        EXPECT_LE(h.slack_m(edge), 1e-9) << "zone point " << edge.transpose() << " is inside the half-plane";
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 200);
}

// ----- validation and YAML -------------------------------------------------------------------

TEST(NoFlyValidation, BadZonesAreRejectedNamingTheFieldAndTheRule) {
  auto rejects = [](const NoFlyZone& z, const std::string& expected) {
    urp::Scenario s;
    s.no_fly_zones = {NoFlyZone::cylinder(Vec2(1000, 500), 50.0), z};
    try {
      urp::validate(s);
      ADD_FAILURE() << "accepted a zone that should fail with: " << expected;
    } catch (const urp::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("no_fly_zones[1]"), std::string::npos) << e.what();
    }
  };
  rejects(NoFlyZone::cylinder(Vec2(0, 0), 0.0), "radius_m: must be a finite number in (0, ");
  rejects(NoFlyZone::cylinder(Vec2(0, 0), -5.0), "radius_m: must be a finite number in (0, ");
  rejects(NoFlyZone::cylinder(Vec2(NAN, 0), 5.0), "center: every coordinate must be a finite number");
  rejects(NoFlyZone::polygon({Vec2(0, 0), Vec2(1, 1)}), "between 3 and 64 vertices");
  rejects(NoFlyZone::polygon({Vec2(0, 0), Vec2(1, 1), Vec2(2, 2)}), "must not be collinear");
  rejects(NoFlyZone::polygon({Vec2(0, 0), Vec2(4, 0), Vec2(1, 1), Vec2(0, 4)}), "must be a convex polygon");
  rejects(NoFlyZone::polygon({Vec2(0, 0), Vec2(4, 0), Vec2(INFINITY, 4)}), "must be a finite number");
}

TEST(NoFlyValidation, FixedEndpointInsideAZoneIsAnInputErrorNamingTheEndpointAndTheZone) {
  urp::Scenario s;  // start (200, -100)
  s.no_fly_zones = {NoFlyZone::cylinder(Vec2(900, 900), 50.0), NoFlyZone::cylinder(Vec2(230, -100), 20.0)};
  s.clearance_m = 15.0;  // 30 m from the centre: inside once inflated
  try {
    urp::validate(s);
    FAIL() << "a start inside no_fly_zones[1] was accepted";
  } catch (const urp::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("start: [200, -100] lies inside no_fly_zones[1]"), std::string::npos) << e.what();
  }
  s.clearance_m = 5.0;  // 30 m > 20 + 5: clear
  EXPECT_NO_THROW(urp::validate(s));
  s.flight_area = urp::FlightArea{Vec2(0, 0), Vec2(2000, 500)};
  EXPECT_THROW(urp::validate(s), urp::InputError) << "start y = -100 is outside the flight area";
}

TEST(NoFlyValidation, YamlReadsZonesAreaAndClearanceAndRejectsMalformedZones) {
  urp::Scenario s;
  urp::PlannerOptions o;
  const std::string scene = "alice: [0, 0, 0]\nbob: [2000, 0, 0]\neves: [[1000, 100, 0]]\n";
  urp::load_scenario_string(
      scene + "start: [200, -100]\nend: [1800, -100]\n"
      "no_fly_zones:\n  - {center: [700, -20], radius_m: 120}\n  - {vertices: [[1200, -200], [1400, -200], [1400, 60]]}\n"
      "clearance_m: 20\nflight_area: {min_x: -500, max_x: 2500, min_y: -1000, max_y: 1000}\n"
      "initial_path: {planner: prmstar, seed: 4, time_budget_s: 0.5}\n",
      s, o);
  ASSERT_EQ(s.no_fly_zones.size(), 2u);
  EXPECT_EQ(s.no_fly_zones[0].shape, NoFlyZone::Shape::kCylinder);
  EXPECT_DOUBLE_EQ(s.no_fly_zones[0].radius_m, 120.0);
  EXPECT_EQ(s.no_fly_zones[1].shape, NoFlyZone::Shape::kPolygon);
  EXPECT_EQ(s.no_fly_zones[1].vertices.size(), 3u);
  EXPECT_DOUBLE_EQ(s.clearance_m, 20.0);
  ASSERT_TRUE(s.flight_area.has_value());
  EXPECT_DOUBLE_EQ(s.flight_area->max_m.y(), 1000.0);
  EXPECT_EQ(o.initial_path.planner, "prmstar");
  EXPECT_EQ(o.initial_path.seed, 4u);

  const std::pair<const char*, const char*> bad[] = {
      {"no_fly_zones: [{center: [1, 2]}]", "no_fly_zones[0]: a cylinder needs both center and radius_m"},
      {"no_fly_zones: [{center: [1, 2], radius_m: 3, vertices: [[0,0],[1,0],[0,1]]}]", "not both"},
      {"no_fly_zones: [{centre: [1, 2], radius_m: 3}]", "no_fly_zones[0].centre: unknown key"},
      {"no_fly_zones: [{center: [1, 2], radius_m: -3}]", "no_fly_zones[0].radius_m: must be a finite number in (0, "},
      {"no_fly_zones: 5", "no_fly_zones: must be a list of zones"},
      {"clearance_m: -1", "clearance_m: must be a finite number in [0, "},
      {"flight_area: {min_x: 0, max_x: 10, min_y: 0}", "flight_area.max_y: missing"},
      {"flight_area: {min_x: 10, max_x: 0, min_y: 0, max_y: 5}", "flight_area: needs min_x < max_x"},
      {"initial_path: {planner: astar}", "initial_path.planner: must be rrtstar or prmstar"},
      {"initial_path: {time_budget_s: 0}", "initial_path.time_budget_s: must be a finite number in (0, 600]"},
      {"initial_path: {seed: -1}", "initial_path.seed: must be an integer in [0, 4294967295]"},
  };
  for (const auto& [yaml, expected] : bad) {
    try {
      urp::load_scenario_string(scene + yaml, s, o);
      ADD_FAILURE() << "accepted: " << yaml;
    } catch (const urp::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << yaml << " -> " << e.what();
    }
  }
}

// ----- evaluator -----------------------------------------------------------------------------

TEST(NoFlyEvaluator, AFlightThatCutsAZoneBetweenTwoClearSlotsIsNotFeasible) {
  // Two slots either side of a cylinder: both points clear, the straight flight between them not.
  urp::Scenario s;
  s.horizon_s = 2.0;
  s.slot_s = 1.0;
  s.max_speed_mps = 300.0;
  s.start.reset();
  s.end.reset();
  s.no_fly_zones = {NoFlyZone::cylinder(Vec2(1000, 0), 50.0)};
  urp::Plan plan = urp::hover_plan(2, Vec2(900, 0));
  plan.set_position(1, Vec2(1100, 0));
  const urp::Evaluation ev = urp::evaluate(s, plan);
  EXPECT_NEAR(ev.no_fly_violation_m, 50.0, 1e-9) << "the flight passes through the zone's centre";
  EXPECT_FALSE(ev.feasible);
  EXPECT_EQ(ev.violations.worst(), "no_fly");
  // Moved 60 m north the flight clears the zone; with 20 m clearance it does not.
  plan.set_position(0, Vec2(900, 60));
  plan.set_position(1, Vec2(1100, 60));
  EXPECT_EQ(urp::evaluate(s, plan).no_fly_violation_m, 0.0);
  s.clearance_m = 20.0;
  EXPECT_NEAR(urp::evaluate(s, plan).no_fly_violation_m, 10.0, 1e-9);
}

// ----- OMPL initial path ---------------------------------------------------------------------

TEST(InitialPath, RoutesAroundAWallAndIsRepeatableWithASeed) {
  urp::Scenario s = coarse_paper();
  s.no_fly_zones = {NoFlyZone::polygon({Vec2(950, -400), Vec2(1050, -400), Vec2(1050, 300), Vec2(950, 300)})};
  s.clearance_m = 10.0;
  urp::InitialPathOptions options;
  options.time_budget_s = 120.0;  // the iteration cap stops it, so the path is repeatable even on a slow (sanitizer) build
  const urp::PathResult a = urp::plan_obstacle_free_path(s, *s.start, *s.end, options);
  ASSERT_TRUE(a.found()) << a.message;
  EXPECT_GT(a.waypoints.size(), 2u) << "the straight line is blocked, so the path must turn";
  EXPECT_EQ(urp::path_incursion_m(s.no_fly_zones, s.clearance_m, {}, a.waypoints), 0.0);
  const double straight = (*s.end - *s.start).norm();
  EXPECT_GT(a.length_m, straight);
  EXPECT_LT(a.length_m, 1.6 * straight) << "RRT* + simplification should find a near-shortest detour";
  const urp::PathResult b = urp::plan_obstacle_free_path(s, *s.start, *s.end, options);
  ASSERT_EQ(a.waypoints.size(), b.waypoints.size()) << "same seed, different path";
  for (size_t i = 0; i < a.waypoints.size(); ++i) EXPECT_EQ(a.waypoints[i], b.waypoints[i]) << "waypoint " << i;

  // Time-parameterised: every corner is a slot, every move within V, the ends fixed.
  const auto plan = urp::path_plan(s, a.waypoints);
  ASSERT_TRUE(plan.has_value());
  const urp::Evaluation ev = urp::evaluate(s, *plan);
  EXPECT_EQ(ev.violations.at("mobility"), 0.0);
  EXPECT_EQ(ev.violations.at("start"), 0.0);
  EXPECT_EQ(ev.violations.at("end"), 0.0);
  EXPECT_EQ(ev.no_fly_violation_m, 0.0);
  for (size_t i = 1; i + 1 < a.waypoints.size(); ++i) {
    double nearest = 1e300;
    for (int n = 0; n < plan->slots(); ++n) nearest = std::min(nearest, (plan->position(n) - a.waypoints[i]).norm());
    EXPECT_LT(nearest, 1e-9) << "corner " << i << " is not a slot";
  }

  // PRM* (the other asymptotically optimal planner on offer) routes around the wall as well.
  options.planner = "prmstar";
  const urp::PathResult prm = urp::plan_obstacle_free_path(s, *s.start, *s.end, options);
  ASSERT_TRUE(prm.found()) << prm.message;
  EXPECT_EQ(urp::path_incursion_m(s.no_fly_zones, s.clearance_m, {}, prm.waypoints), 0.0);
  EXPECT_LT(prm.length_m, 1.6 * straight);
}

TEST(InitialPath, BlockedStartWalledOffEndAndTooLongPathGiveTheirErrors) {
  urp::Scenario s = coarse_paper();
  const urp::InitialPathOptions options{"rrtstar", 0.3, 2000, 1, 0.05};
  s.no_fly_zones = {NoFlyZone::cylinder(Vec2(200, -100), 30.0)};
  EXPECT_EQ(urp::plan_obstacle_free_path(s, *s.start, *s.end, options).status, urp::PathStatus::kStartBlocked);

  // The end (1800, -100) inside a ring of overlapping cylinders.
  s.no_fly_zones.clear();
  for (int k = 0; k < 12; ++k) {
    const double a = 2.0 * M_PI * k / 12.0;
    s.no_fly_zones.push_back(NoFlyZone::cylinder(Vec2(1800, -100) + 150.0 * Vec2(std::cos(a), std::sin(a)), 50.0));
  }
  urp::validate(s);  // the end itself is clear
  const urp::PathResult walled = urp::plan_obstacle_free_path(s, *s.start, *s.end, options);
  EXPECT_EQ(walled.status, urp::PathStatus::kNoPath) << walled.message;
  EXPECT_NE(walled.message.find("walled off"), std::string::npos) << walled.message;
  const urp::SolveResult r = urp::plan_relay(s, urp::PlannerOptions{}, urp::PlanMode::kAlternating);
  EXPECT_FALSE(r.success());
  EXPECT_EQ(r.status, urp::SolveStatus::kInfeasible);
  EXPECT_NE(r.message.find("no obstacle-free path"), std::string::npos) << r.message;

  // A wall that forces a detour longer than the horizon allows (T = 40 s: 2025 m of reach).
  s = coarse_paper();
  s.horizon_s = 40.0;
  s.slot_s = 1.0;
  s.no_fly_zones = {NoFlyZone::polygon({Vec2(950, -1500), Vec2(1050, -1500), Vec2(1050, 1500), Vec2(950, 1500)})};
  const urp::PathResult longer = urp::plan_obstacle_free_path(s, *s.start, *s.end, options);
  EXPECT_EQ(longer.status, urp::PathStatus::kTooLong) << longer.message;
  EXPECT_NE(longer.message.find("longer than"), std::string::npos) << longer.message;
}

// ----- planning with zones -------------------------------------------------------------------

// Seeded random fields of zones between start and end: every plan returned as a success is clear
// of every zone at every slot and along every flight (the evaluator, and a sampled re-check), and
// its rate is at most the best rate found without the zones (AO from the default start, and AO
// from the zone plan with the zones removed: AO is local, so both are tried).
TEST(NoFlyPlanning, RandomZoneFieldsGiveClearPlansNoBetterThanWithoutZones) {
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> x(350.0, 1650.0), y(-200.0, 100.0), radius(30.0, 140.0), unit(0.0, 1.0);
  urp::PlannerOptions options;
  options.max_outer_iterations = 12;
  int planned = 0, fields = 0, blocked = 0;
  for (int field = 0; field < 24; ++field) {
    urp::Scenario s = coarse_paper();
    s.clearance_m = 10.0;
    const int zones = 1 + field % 4;
    while (static_cast<int>(s.no_fly_zones.size()) < zones) {
      const Vec2 c(x(rng), y(rng));
      const double r = radius(rng);
      NoFlyZone z = unit(rng) < 0.5 ? NoFlyZone::cylinder(c, r)
                                    : NoFlyZone::polygon({c + Vec2(-r, -0.6 * r), c + Vec2(r, -r), c + Vec2(0.7 * r, r),
                                                          c + Vec2(-0.8 * r, 0.9 * r)});
      urp::Scenario trial = s;
      trial.no_fly_zones.push_back(z);
      try {
        urp::validate(trial);
        s = trial;
      } catch (const urp::InputError&) {
      }  // covers an endpoint: draw again
    }
    ++fields;
    const urp::SolveResult with = urp::plan_relay(s, options, urp::PlanMode::kAlternating);
    if (!with.success()) {
      ADD_FAILURE() << "field " << field << ": " << describe(with);
      continue;
    }
    ++planned;
    EXPECT_EQ(with.evaluation.no_fly_violation_m, 0.0) << "field " << field << ": " << describe(with);
    EXPECT_EQ(sampled_incursion(s, with.plan), 0.0) << "field " << field;
    for (const urp::IterateRecord& it : with.history)
      if (it.stage != "initial") {
        EXPECT_TRUE(it.feasible) << "field " << field << " iterate " << it.stage;
      }

    urp::Scenario open = s;
    open.no_fly_zones.clear();
    const urp::SolveResult open_ao = urp::plan_relay(open, options, urp::PlanMode::kAlternating);
    blocked += urp::evaluate(s, open_ao.plan).no_fly_violation_m > 0.0;
    const double without = std::max(
        open_ao.evaluation.secrecy_rate_bits_per_hz,
        urp::plan_relay_from(open, options, urp::PlanMode::kAlternating, with.plan).evaluation.secrecy_rate_bits_per_hz);
    EXPECT_LE(with.evaluation.secrecy_rate_bits_per_hz, without + 1e-9) << "field " << field << ": " << describe(with);
    // ...and not far below it: the keep-out rows let SCP slide around the zones rather than stall
    // at the initial path (without them AO stalled near 0.3 bps/Hz in half of these fields).
    EXPECT_GE(with.evaluation.secrecy_rate_bits_per_hz, 0.7 * without) << "field " << field << ": " << describe(with);
  }
  EXPECT_EQ(planned, fields);
  // The fields matter: in most of them the open-airspace optimum flies through a zone.
  EXPECT_GE(blocked, fields / 2) << blocked << " of " << fields << " fields block the open-airspace AO plan";
}

// The paper scenario with config/paper_obstacles.yaml's zones: the AO plan goes around them, is
// below the open-airspace AO rate, and the trajectory and joint modes keep out as well (joint
// below the open-airspace joint rate).
TEST(NoFlyPlanning, PaperObstaclesConfigIsPlannedAroundInEveryTrajectoryMode) {
  urp::Scenario s;
  urp::PlannerOptions o;
  urp::load_scenario_file(std::string(UAV_RELAY_PLANNER_SOURCE_DIR) + "/config/paper_obstacles.yaml", s, o);
  s.slot_s = 1.0;  // N = 100 keeps the joint NLP short
  ASSERT_EQ(s.no_fly_zones.size(), 3u);
  urp::Scenario open = s;
  open.no_fly_zones.clear();
  const urp::SolveResult free_ao = urp::plan_relay(open, o, urp::PlanMode::kAlternating);
  // The joint NLP's open-airspace plan is its own yardstick: in trust regions (issue 21) the joint
  // step with the zones gains more than AO does without them (2.1724 against 2.17085).
  const urp::SolveResult free_joint = urp::plan_relay(open, o, urp::PlanMode::kJoint);
  for (urp::PlanMode mode : {urp::PlanMode::kAlternating, urp::PlanMode::kTrajectory, urp::PlanMode::kJoint}) {
    const urp::SolveResult r = urp::plan_relay(s, o, mode);
    ASSERT_TRUE(r.success()) << urp::to_string(mode) << ": " << describe(r);
    EXPECT_EQ(r.evaluation.no_fly_violation_m, 0.0) << urp::to_string(mode);
    EXPECT_EQ(sampled_incursion(s, r.plan), 0.0) << urp::to_string(mode);
    EXPECT_GT(r.evaluation.avg_secrecy_rate_bps_hz, 0.5) << urp::to_string(mode) << ": " << describe(r);
    if (mode != urp::PlanMode::kTrajectory) {
      const urp::SolveResult& open_plan = mode == urp::PlanMode::kJoint ? free_joint : free_ao;
      EXPECT_LT(r.evaluation.avg_secrecy_rate_bps_hz, open_plan.evaluation.avg_secrecy_rate_bps_hz)
          << urp::to_string(mode) << " with zones beat the same mode in open airspace: " << describe(r);
    }
  }
}

TEST(NoFlyPlanning, StaticRelayAvoidsAZoneOverItsOpenAirspacePoint) {
  urp::Scenario s;
  s.start.reset();
  s.end.reset();
  s.slot_s = 2.0;
  const urp::StaticPoint open = urp::find_static_point(s);
  s.no_fly_zones = {NoFlyZone::cylinder(open.point, 150.0)};
  const urp::SolveResult r = urp::plan_static(s, urp::PlannerOptions{});
  ASSERT_TRUE(r.success()) << describe(r);
  EXPECT_GE((r.plan.position(0) - open.point).norm(), 150.0 - 1e-6);
  EXPECT_LE(r.evaluation.avg_secrecy_rate_bps_hz, open.avg_secrecy_rate_bps_hz + 1e-9);

  // Data ferrying flies a fixed route: a zone on it is reported, not flown through.
  s.no_fly_zones = {NoFlyZone::cylinder(Vec2(1000, 0), 100.0)};
  const urp::SolveResult ferry = urp::plan_ferry(s, urp::PlannerOptions{});
  EXPECT_FALSE(ferry.success());
  EXPECT_NE(ferry.message.find("enters a no-fly zone"), std::string::npos) << ferry.message;
}
