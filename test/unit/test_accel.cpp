// The acceleration limit (families/accel.cpp): |q[n+1] - 2 q[n] + q[n-1]| / slot_s^2 <= A over the
// flown path, the fixed start and end included.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/io/scenario_io.h"
#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/starts/baseline_plans.h"
#include "uav_relay_planner/starts/initial_path.h"
#include "uav_relay_planner/starts/initial_plan.h"

namespace urp = uav_relay_planner;

namespace {

urp::Scenario config_file(const std::string& name, std::vector<std::string> overrides = {},
                          urp::PlannerOptions* options = nullptr) {
  urp::Scenario s;
  urp::PlannerOptions o;
  urp::load_scenario_file(std::string(UAV_RELAY_PLANNER_SOURCE_DIR) + "/config/" + name, s, o, overrides);
  if (options) *options = o;
  return s;
}

urp::Scenario paper(std::vector<std::string> overrides = {}) { return config_file("paper.yaml", overrides); }

// Recomputed here from the positions, independently of the family: the worst second difference
// of start, q[0..N-1], end [m/s^2], with the start entered at the vehicle profile's start velocity
// (a point one slot before it) and a fixed end held one slot when the profile stops there.
double worst_second_difference(const urp::Scenario& s, const urp::Plan& p) {
  std::vector<urp::Vec2> path;
  if (s.start) path.push_back(*s.start - s.vehicle.start_velocity_mps * s.slot_s);
  if (s.start) path.push_back(*s.start);
  for (int n = 0; n < p.slots(); ++n) path.emplace_back(p.x_m[n], p.y_m[n]);
  if (s.end) path.push_back(*s.end);
  if (s.end && s.vehicle.end_at_rest) path.push_back(*s.end);
  double worst = 0.0;
  for (size_t i = 1; i + 1 < path.size(); ++i)
    worst = std::max(worst, (path[i + 1] - 2.0 * path[i] + path[i - 1]).norm() / (s.slot_s * s.slot_s));
  return worst;
}

}  // namespace

TEST(AccelLimit, HoldsOnEveryIterateOfAo) {
  const urp::Scenario s = paper({"max_accel_mps2=5"});
  urp::PlannerOptions o;
  o.keep_iterate_plans = true;
  const urp::SolveResult r = urp::plan_relay(s, o, urp::PlanMode::kAlternating);
  ASSERT_TRUE(r.success()) << r.message;
  ASSERT_EQ(r.iterate_plans.size(), r.history.size());
  for (size_t i = 0; i < r.iterate_plans.size(); ++i) {
    EXPECT_LE(worst_second_difference(s, r.iterate_plans[i]), 5.0 * (1.0 + urp::kFeasibilityTolerance))
        << "iterate " << i << " (" << r.history[i].stage << ") breaks the 5 m/s^2 limit";
  }
  EXPECT_LE(worst_second_difference(s, r.plan), 5.0 * (1.0 + urp::kFeasibilityTolerance));
  EXPECT_NEAR(r.evaluation.measures[urp::family_index("accel")], worst_second_difference(s, r.plan), 1e-9);
  // The limit binds: the unconstrained plan brakes harder than that.
  const urp::SolveResult free = urp::plan_relay(paper(), urp::PlannerOptions{}, urp::PlanMode::kAlternating);
  EXPECT_GT(worst_second_difference(s, free.plan), 5.0) << "the limit should change the paper's AO plan";
  EXPECT_LE(r.evaluation.avg_secrecy_rate_bps_hz, free.evaluation.avg_secrecy_rate_bps_hz + 1e-9);
}

TEST(AccelLimit, AbsentLimitGivesExactlyTodaysPlan) {
  // No limit: no accel rows and no accel violation, so the plan is the one planned without the
  // family (the paper's AO rate, the same bits as before it existed: README "Results").
  const urp::Scenario s = paper();
  ASSERT_FALSE(s.max_accel_mps2);
  const urp::SolveResult r = urp::plan_relay(s, urp::PlannerOptions{}, urp::PlanMode::kAlternating);
  ASSERT_TRUE(r.success());
  EXPECT_NEAR(r.evaluation.avg_secrecy_rate_bps_hz, 2.161636431418886, 1e-15);
  EXPECT_EQ(r.evaluation.violations.at("accel"), 0.0);
  // A limit the plan never reaches changes the subproblems but not the answer's feasibility.
  const urp::Evaluation e = urp::evaluate(paper({"max_accel_mps2=1e6"}), r.plan);
  EXPECT_TRUE(e.feasible);
}

TEST(AccelLimit, NearZeroGivesTheConstantVelocityStraightLine) {
  // Entered and left at the line's own velocity (the vehicle profile), a zero second difference
  // is the straight line from start to end at constant speed; nothing else is feasible.
  urp::Scenario s = paper({"max_accel_mps2=1e-9", "vehicle.end_at_rest=false"});
  s.vehicle.start_velocity_mps = (*s.end - *s.start) / (s.moves() * s.slot_s);
  const urp::SolveResult r = urp::plan_relay(s, urp::PlannerOptions{}, urp::PlanMode::kAlternating);
  ASSERT_TRUE(r.success()) << r.message;
  const urp::Plan line = urp::straight_line_trajectory(s);
  double farthest = 0.0;
  for (int n = 0; n < r.plan.slots(); ++n) farthest = std::max(farthest, (r.plan.position(n) - line.position(n)).norm());
  EXPECT_LT(farthest, 1e-6) << "a plan under a ~0 acceleration limit left the constant-velocity line";
  EXPECT_LE(worst_second_difference(s, r.plan), 1e-9 * (1.0 + urp::kFeasibilityTolerance));
  EXPECT_GT(r.evaluation.avg_secrecy_rate_bps_hz, 0.0) << "the powers are still optimised on the line";
}

TEST(AccelLimit, TheFerryRampsInsteadOfJumpingToFullSpeed) {
  const urp::Scenario s = urp::free_endpoints(paper({"max_accel_mps2=5"}));
  const urp::FerryTimeline t = urp::best_ferry_timeline(s);
  ASSERT_TRUE(t.fits());
  const urp::Plan p = urp::ferry_initial_plan(s, t);
  EXPECT_LE(worst_second_difference(s, p), 5.0 * (1.0 + 1e-9));
  EXPECT_GT(t.trip_moves, urp::ferry_trip_moves(urp::free_endpoints(paper()))) << "ramping takes longer";
  const urp::SolveResult r = urp::plan_relay(paper({"max_accel_mps2=5"}), urp::PlannerOptions{}, urp::PlanMode::kFerry);
  EXPECT_TRUE(r.success()) << r.message;
  EXPECT_LE(worst_second_difference(s, r.plan), 5.0 * (1.0 + 1e-9));
}

// config/paper_obstacles.yaml with a 5 m/s^2 limit. The OMPL path's corners are slots; flown at
// full speed they turn by up to 2 V per slot (~100 m/s^2), so AO started infeasible and returned
// "infeasible". The start now slows to a / 2 per move into each corner (speed_profile.h).
TEST(AccelLimit, AroundNoFlyZonesTheStartSlowsIntoEachCornerAndAoIsFeasible) {
  urp::PlannerOptions o;
  const urp::Scenario s = config_file("paper_obstacles.yaml", {"max_accel_mps2=5"}, &o);
  std::string failure;
  std::vector<urp::Vec2> path;
  const std::vector<urp::Plan> starts = urp::obstacle_free_start_plans(s, o.initial_path, 1, failure, &path);
  ASSERT_FALSE(starts.empty()) << failure;
  ASSERT_GT(path.size(), 2u) << "the zones should make the path turn";
  EXPECT_LE(worst_second_difference(s, starts[0]), 5.0 * (1.0 + 1e-9)) << "the starting plan breaks the limit";
  const urp::Evaluation start = urp::evaluate(s, starts[0]);
  EXPECT_EQ(start.no_fly_violation_m, 0.0);
  EXPECT_LE(start.violations.at("mobility"), urp::kFeasibilityTolerance);

  const urp::SolveResult r = urp::plan_relay(s, o, urp::PlanMode::kAlternating);
  ASSERT_TRUE(r.success()) << r.message;
  const urp::Evaluation e = urp::evaluate(s, r.plan);
  EXPECT_TRUE(e.feasible) << e.violations.worst();
  EXPECT_EQ(e.no_fly_violation_m, 0.0);
  EXPECT_LE(worst_second_difference(s, r.plan), 5.0 * (1.0 + urp::kFeasibilityTolerance));
  EXPECT_GT(e.avg_secrecy_rate_bps_hz, 0.0);
}

TEST(AccelLimit, NegativeOrNonFiniteLimitIsAnInputErrorNamingTheField) {
  for (const char* bad : {"-1", "0", ".nan", ".inf", "-.inf"}) {
    try {
      paper({std::string("max_accel_mps2=") + bad});
      ADD_FAILURE() << "max_accel_mps2=" << bad << " was accepted";
    } catch (const urp::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("max_accel_mps2: must be a finite number > 0"), std::string::npos)
          << bad << ": " << e.what();
    }
  }
  EXPECT_FALSE(paper({"max_accel_mps2=null"}).max_accel_mps2);
  EXPECT_EQ(*paper({"max_accel_mps2=5"}).max_accel_mps2, 5.0);
}
