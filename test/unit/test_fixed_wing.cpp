// A fixed wing (issue 18 part 1): the model's least-power speed against Zeng and Zhang 2017, the
// min_speed family (families/min_speed.cpp: evaluator check, SCP rows and their derivatives), the
// keep-moving repair of starting plans (starts/keep_moving.h), and plans of every mode that keep
// every move at least min_speed_mps * slot_s. Core library only.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "../support/derivative_check.h"
#include "../support/scenarios.h"
#include "uav_relay_planner/campaign/metamorphic.h"
#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/model/propulsion.h"
#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/problems/joint_problem.h"
#include "uav_relay_planner/problems/trajectory_problem.h"
#include "uav_relay_planner/starts/baseline_plans.h"
#include "uav_relay_planner/starts/initial_plan.h"
#include "uav_relay_planner/starts/keep_moving.h"

namespace urp = uav_relay_planner;

namespace {

using uav_relay_planner_test::check_derivatives;
using uav_relay_planner_test::block_row;
using uav_relay_planner_test::config_scenario;
using uav_relay_planner_test::describe;

// The shortest move of the flown path [m].
double shortest_move_m(const urp::Scenario& s, const urp::Plan& p) {
  const std::vector<urp::Vec2> path = urp::flown_path(s, p);
  double least = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < path.size(); ++i) least = std::min(least, (path[i + 1] - path[i]).norm());
  return least;
}

urp::Scenario fixed_wing(urp::Scenario s, double min_speed_mps = 3.0) {
  s.vehicle.propulsion.kind = urp::PropulsionKind::kFixedWing;
  s.vehicle.propulsion.fixed_wing.min_speed_mps = min_speed_mps;
  return s;
}

// Feasible, and every move at least min_speed_mps * slot_s up to the evaluator's tolerance.
void expect_flying(const urp::Scenario& s, const urp::SolveResult& r, const std::string& what) {
  ASSERT_EQ(r.plan.slots(), s.slots()) << what << ": " << describe(r);
  const urp::Evaluation e = urp::evaluate(s, r.plan);
  EXPECT_TRUE(e.feasible) << what << ": " << describe(r);
  EXPECT_EQ(e.violations.at("min_speed"), 0.0) << what;
  const double least = s.vehicle.propulsion.fixed_wing.min_speed_mps * s.slot_s;
  EXPECT_GE(shortest_move_m(s, r.plan), least * (1.0 - 1e-6)) << what;
  EXPECT_TRUE(e.propulsion_note.empty()) << what << ": " << e.propulsion_note;
  EXPECT_TRUE(std::isfinite(e.propulsion_energy_j)) << what;
}

}  // namespace

TEST(FixedWing, LeastPowerSpeedAndPowerAreZengZhangsAndAScansMinimum) {
  urp::PropulsionModel m;
  m.kind = urp::PropulsionKind::kFixedWing;
  const double c1 = 9.26e-4, c2 = 2250.0;
  // dP/dV = 3 c1 V^2 - c2 / V^2 = 0 at V* = (c2 / (3 c1))^(1/4), where P* = (4/3) c2 / V*.
  const double v_star = std::pow(c2 / (3.0 * c1), 0.25);
  EXPECT_NEAR(v_star, 30.0, 0.05);
  EXPECT_NEAR(m.min_power_speed_mps(), v_star, 1e-6);
  EXPECT_NEAR(m.power_w(v_star), 4.0 / 3.0 * c2 / v_star, 1e-9);
  EXPECT_NEAR(m.power_w(v_star), 100.0, 0.05);
  EXPECT_NEAR(m.dpower_dspeed(v_star), 0.0, 1e-9);
  // A plain scan over [3, 150] m/s in 1 mm/s steps finds the same minimum.
  double best_v = 3.0, best_p = m.power_w(3.0);
  for (int i = 0; i <= 147000; ++i) {
    const double v = 3.0 + 1e-3 * i;
    if (m.power_w(v) < best_p) best_p = m.power_w(v), best_v = v;
  }
  EXPECT_NEAR(best_v, v_star, 1e-3);
  EXPECT_NEAR(best_p, m.power_w(v_star), 1e-6);
  EXPECT_NEAR(m.power_w(3.0), c1 * 27.0 + c2 / 3.0, 1e-9);  // 750 W at the default stall speed
}

TEST(FixedWing, AHoverIsInfeasibleForAFixedWingAndFeasibleForARotaryWing) {
  urp::Scenario rotary = uav_relay_planner_test::paper_free(20.0, 0.5);
  const urp::Plan hover = urp::hover_plan(rotary.slots(), urp::Vec2(1000.0, -100.0));  // silent: causality holds
  const urp::Evaluation r = urp::evaluate(rotary, hover);
  EXPECT_EQ(r.violations.at("min_speed"), 0.0);
  EXPECT_TRUE(r.feasible) << r.violations.worst();
  const urp::Scenario wing = fixed_wing(rotary);
  const urp::Evaluation w = urp::evaluate(wing, hover);
  EXPECT_FALSE(w.feasible);
  EXPECT_EQ(w.violations.worst(), "min_speed");
  // (d - 0) / V, d = 3 m/s * 0.5 s, V = 50 m/s * 0.5 s.
  EXPECT_NEAR(w.violations.at("min_speed"), 1.5 / 25.0, 1e-12);
  // A move just below d is caught, one at d is not.
  urp::Plan line = hover;
  for (int n = 0; n < line.slots(); ++n) line.set_position(n, urp::Vec2(1000.0 + 1.5 * n, -100.0));
  EXPECT_EQ(urp::evaluate(wing, line).violations.at("min_speed"), 0.0);
  line.set_position(line.slots() - 1, line.position(line.slots() - 2) + urp::Vec2(1.4, 0.0));
  EXPECT_NEAR(urp::evaluate(wing, line).violations.at("min_speed"), 0.1 / 25.0, 1e-9);
}

TEST(FixedWing, MinSpeedRowsAreTangentsExactAtTheCurrentPlanAndMatchFiniteDifferences) {
  // The paper scene at 5 s slots (N = 20), fixed ends; the line flies 1600 m / 21 moves = 76 m a move.
  const urp::Scenario s = fixed_wing(config_scenario("paper.yaml", {"slot_s=5"}), 10.0);
  urp::Plan plan = urp::initial_plan(s);
  plan.set_position(3, plan.position(3) + urp::Vec2(5.0, 7.0));  // not a straight line
  const urp::TrajectoryProblem trajectory(s, plan);
  const urp::nlp::Problem& p = trajectory.problem();
  const int first = block_row(p, "min_speed");
  ASSERT_GE(first, 0);
  // One row per move; at the current plan each reads |move| (km), its lower bound d (km).
  const urp::nlp::CompiledProblem c(p);
  std::vector<double> g(p.num_rows());
  c.constraints(p.start().data(), g.data());
  const std::vector<urp::Vec2> path = urp::flown_path(s, plan);
  ASSERT_EQ(static_cast<int>(path.size()) - 1, s.moves());
  for (int i = 0; i < s.moves(); ++i) {
    const double move_km = (path[i + 1] - path[i]).norm() / 1000.0;
    const urp::nlp::Row& row = p.rows()[first + i];
    const double fixed_part = row.lower - 10.0 * 5.0 / 1000.0;  // the fixed endpoints' share moved into the bound
    EXPECT_NEAR(g[first + i] - fixed_part, move_km, 1e-12) << "move " << i;
  }
  // Linear rows, so their derivatives are exact; checked with everything else of the subproblem.
  std::vector<double> x = p.start();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(0.002, 0.01);
  for (double& v : x) v += jitter(rng);
  check_derivatives(p, x);
  const urp::JointProblem joint(s, plan);
  ASSERT_GE(block_row(joint.problem(), "min_speed"), 0);
  std::vector<double> y = joint.problem().start();
  for (double& v : y) v += jitter(rng);
  check_derivatives(joint.problem(), y);
  // A rotary wing has no such rows.
  urp::Scenario rotary = s;
  rotary.vehicle.propulsion.kind = urp::PropulsionKind::kRotaryWing;
  EXPECT_LT(block_row(urp::TrajectoryProblem(rotary, plan).problem(), "min_speed"), 0);
}

TEST(FixedWing, KeepMovingRepairsHoversAndSlowLinesAndKeepsTheEndpoints) {
  const urp::Scenario free_wing = fixed_wing(uav_relay_planner_test::paper_free(60.0, 0.5));
  // The static hover (already a loiter: static_initial_plan repairs it), and a bare hover.
  for (const urp::Plan& start : {urp::static_initial_plan(free_wing, urp::Vec2(900.0, -50.0)),
                                 urp::keep_moving(free_wing, urp::hover_plan(free_wing.slots(), urp::Vec2(5.0, 5.0)))}) {
    const urp::Evaluation e = urp::evaluate(free_wing, start);
    for (const char* family : {"min_speed", "mobility", "start", "end"}) EXPECT_EQ(e.violations.at(family), 0.0) << family;
    EXPECT_GE(shortest_move_m(free_wing, start), 1.5);
  }
  // The loiter stays within a few metres of the hover point.
  const urp::Plan loiter = keep_moving(free_wing, urp::hover_plan(free_wing.slots(), urp::Vec2(5.0, 5.0)));
  for (int n = 0; n < loiter.slots(); ++n) EXPECT_LT((loiter.position(n) - urp::Vec2(5.0, 5.0)).norm(), 6.0) << n;
  // The ferry: loiters above Alice and Bob, the trip between them.
  const urp::FerryTimeline t = urp::best_ferry_timeline(free_wing);
  ASSERT_TRUE(t.fits());
  EXPECT_EQ(urp::evaluate(free_wing, urp::ferry_initial_plan(free_wing, t)).violations.at("min_speed"), 0.0);
  // Fixed ends too close for the straight line (30 m in 61, 63 or 3 moves of 0.5 s at >= 20 m/s):
  // straight moves, then a loop (or an out-and-back pair); the endpoints stay; a rotary wing's plan
  // is not touched.
  for (int slots_s : {30, 31, 1}) {
    urp::Scenario s = fixed_wing(config_scenario("paper.yaml", {"horizon_s=" + std::to_string(slots_s), "end=[230, -100]"}), 20.0);
    const urp::Plan line = urp::initial_plan(s);
    const urp::Plan moving = urp::keep_moving(s, line);
    const urp::Evaluation e = urp::evaluate(s, moving);
    for (const char* family : {"min_speed", "mobility", "start", "end"})
      EXPECT_EQ(e.violations.at(family), 0.0) << family << " at horizon " << slots_s;
    EXPECT_GE(shortest_move_m(s, moving), 10.0) << slots_s;
    EXPECT_EQ(moving.source_power_w, line.source_power_w);
    urp::Scenario rotary = s;
    rotary.vehicle.propulsion.kind = urp::PropulsionKind::kRotaryWing;
    EXPECT_EQ(urp::keep_moving(rotary, line).x_m, line.x_m);
  }
}

TEST(FixedWing, MinSpeedMustBeBelowMaxSpeedAndReachableUnderAnAccelerationLimit) {
  urp::Scenario s = fixed_wing(urp::Scenario{}, 50.0);
  try {
    urp::validate(s);
    FAIL() << "no error";
  } catch (const urp::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle.fixed_wing.min_speed_mps: must be below max_speed_mps"), std::string::npos)
        << e.what();
  }
  urp::Scenario rotary = s;
  rotary.vehicle.propulsion.kind = urp::PropulsionKind::kRotaryWing;
  EXPECT_NO_THROW(urp::validate(rotary));
  // quadrotor.yaml: 4 m/s^2, 0.5 s slots, at rest at both ends: 2 m/s after one slot, < 3 m/s.
  auto error_of = [](const std::vector<std::string>& overrides) {
    try {
      config_scenario("quadrotor.yaml", overrides);
    } catch (const urp::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of({"vehicle.propulsion=fixed_wing"}).find("vehicle.fixed_wing.min_speed_mps: a fixed wing cannot leave the fixed start at 0 m/s"),
            std::string::npos);
  EXPECT_NE(error_of({"vehicle.propulsion=fixed_wing", "vehicle.start_velocity_mps=[10, 0]"})
                .find("vehicle.end_at_rest: a fixed wing cannot stop at the fixed end"),
            std::string::npos);
  EXPECT_EQ(error_of({"vehicle.propulsion=fixed_wing", "vehicle.start_velocity_mps=[10, 0]", "vehicle.end_at_rest=false"}),
            "no error");
  EXPECT_EQ(error_of({"vehicle.propulsion=fixed_wing", "max_accel_mps2=6"}), "no error");  // 3 m/s after one slot
}

TEST(FixedWing, EveryModeOnThePaperSceneKeepsFlying) {
  // The paper scene at 2 s slots (N = 50) with a 20 m/s stall speed: faster than the straight
  // line's 1600 m / 102 s, so even the first start needs the repair.
  const urp::Scenario s = fixed_wing(config_scenario("paper.yaml", {"slot_s=2"}), 20.0);
  for (urp::PlanMode mode : {urp::PlanMode::kAlternating, urp::PlanMode::kTrajectory, urp::PlanMode::kPower,
                             urp::PlanMode::kStatic, urp::PlanMode::kFerry}) {
    const urp::Scenario judged = urp::scenario_for_mode(s, mode);
    const urp::SolveResult r = urp::plan_relay(s, urp::PlannerOptions{}, mode);
    expect_flying(judged, r, urp::to_string(mode));
    if (mode == urp::PlanMode::kAlternating || mode == urp::PlanMode::kStatic) {
      EXPECT_GT(r.evaluation.avg_secrecy_rate_bps_hz, 0.1) << urp::to_string(mode) << ": " << describe(r);
    }
  }
}

TEST(FixedWing, BestModeWithFreeEndsKeepsFlying) {
  // Free ends: the portfolio includes the static and ferry loiters.
  const urp::Scenario s = fixed_wing(uav_relay_planner_test::paper_free(60.0, 2.0), 10.0);
  const urp::SolveResult r = urp::plan_relay(s, urp::PlannerOptions{}, urp::PlanMode::kBest);
  expect_flying(s, r, "best");
  EXPECT_GT(r.evaluation.avg_secrecy_rate_bps_hz, 0.1) << describe(r);
}

TEST(FixedWing, SeededRandomScenariosGiveFeasiblePlansThatNeverStall) {
  urp::RandomScenarioOptions ro;
  ro.min_slots = 30;
  ro.max_slots = 50;
  for (unsigned seed : {1u, 2u, 3u, 4u}) {
    const urp::Scenario s = fixed_wing(urp::random_scenario(seed, ro), 8.0);
    const std::string what = "seed " + std::to_string(seed) + " (N = " + std::to_string(s.slots()) + ", " +
                             (s.start ? "fixed" : "free") + " endpoints)";
    expect_flying(s, urp::plan_relay(s, urp::PlannerOptions{}, urp::PlanMode::kAlternating), what + " ao");
    const urp::Scenario free = urp::free_endpoints(s);
    expect_flying(free, urp::plan_relay(s, urp::PlannerOptions{}, urp::PlanMode::kStatic), what + " static");
  }
}
