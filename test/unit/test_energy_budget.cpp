// The battery budget (families/energy.cpp): max_energy_j - energy_reserve_j bounds the propulsion
// energy of the flown path. Derivatives of the new NLP terms and rows, exactness of the rows at the
// current plan, the least mission energy, and plans under budgets.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "../support/derivative_check.h"
#include "../support/scenarios.h"
#include "uav_relay_planner/campaign/metamorphic.h"
#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/io/output_io.h"
#include "uav_relay_planner/io/plan_csv.h"
#include "uav_relay_planner/io/scenario_io.h"
#include "uav_relay_planner/model/format.h"
#include "uav_relay_planner/model/propulsion.h"
#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/problems/joint_problem.h"
#include "uav_relay_planner/problems/trajectory_problem.h"
#include "uav_relay_planner/starts/initial_plan.h"
#include "uav_relay_planner/starts/least_energy.h"

namespace urp = uav_relay_planner;

namespace {

using uav_relay_planner_test::config_scenario;

// Recomputed here from the plan's positions, not through the family: sum of P(d / dt) dt over
// start, q[0..N-1], end.
double energy_of(const urp::Scenario& s, const urp::Plan& p) {
  std::vector<urp::Vec2> path;
  if (s.start) path.push_back(*s.start);
  for (int n = 0; n < p.slots(); ++n) path.emplace_back(p.x_m[n], p.y_m[n]);
  if (s.end) path.push_back(*s.end);
  double e = 0.0;
  for (size_t i = 0; i + 1 < path.size(); ++i) e += s.vehicle.propulsion.power_w((path[i + 1] - path[i]).norm() / s.slot_s) * s.slot_s;
  return e;
}

using uav_relay_planner_test::check_derivatives;
using uav_relay_planner_test::block_row;

}  // namespace

TEST(EnergyBudgetTerms, InvSqAndTheCubedMovesMatchFiniteDifferences) {
  // Points far apart, close together and (nearly) on top of each other: |d|^3 is C2 at 0.
  for (const std::vector<double>& at : {std::vector<double>{0.9, 0.3, 0.8, 0.1, 0.7}, {0.31, 0.3, 0.12, 0.1, 0.2},
                                        {0.5, 0.5 + 1e-9, 0.2, 0.2, 1.3}}) {
    urp::nlp::Problem p;
    p.add_variables("v", 5, -urp::nlp::kInf, urp::nlp::kInf, 0.3);
    p.add_objective(urp::nlp::diff_cube(0, 1, 2, 3, -0.8));
    urp::nlp::Row row;
    row.terms.push_back(urp::nlp::diff_cube(0, 1, 2, 3, 1.7));
    row.terms.push_back(urp::nlp::dist_cube(1, 3, 0.6, 0.25, -0.1));
    row.terms.push_back(urp::nlp::inv_sq(4, 0.4));
    row.upper = 1.0;
    p.add_row(row);
    urp::nlp::Row other;
    other.terms.push_back(urp::nlp::dist_cube(0, 2, 2.0, 0.9, 0.1));
    other.terms.push_back(urp::nlp::inv_sq(4, -1.5));
    other.upper = 3.0;
    p.add_row(other);
    check_derivatives(p, at);
  }
}

TEST(EnergyBudgetTerms, TrajectoryAndJointSubproblemsWithTheBudgetMatchFiniteDifferences) {
  urp::Scenario s;
  s.slot_s = 10.0;
  const urp::Plan line = urp::initial_plan(s);
  s.max_energy_j = 1.05 * energy_of(s, line);
  const urp::TrajectoryProblem trajectory(s, line);
  ASSERT_GE(block_row(trajectory.problem(), "energy.budget"), 0);
  std::vector<double> x = trajectory.problem().start();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(0.002, 0.01);
  for (double& v : x) v += jitter(rng);
  check_derivatives(trajectory.problem(), x);
  const urp::JointProblem joint(s, line);
  ASSERT_GE(block_row(joint.problem(), "energy.budget"), 0);
  std::vector<double> y = joint.problem().start();
  for (double& v : y) v += jitter(rng);
  check_derivatives(joint.problem(), y);
}

TEST(EnergyBudgetRows, AreExactAtTheCurrentPlanAndOnlyThereWithABudget) {
  // The rows at the current plan, with the slacks at their start: the energy row reads E / usable
  // (the exact energy), every slack row holds with equality, nothing is violated.
  urp::Scenario s = config_scenario("quadrotor.yaml", {"horizon_s=120", "slot_s=2", "max_accel_mps2=null"});
  const urp::Plan plan = urp::initial_plan(s);
  const double energy = energy_of(s, plan);
  s.max_energy_j = energy * 1.2;
  s.energy_reserve_j = energy * 0.2 - 1.0;  // usable = E + 1 J
  const urp::TrajectoryProblem problem(s, plan);
  const urp::nlp::Problem& p = problem.problem();
  const std::vector<double> rows = p.row_values(p.start());
  const int budget = block_row(p, "energy.budget");
  ASSERT_GE(budget, 0);
  const urp::RotaryWingParams& rw = s.vehicle.propulsion.rotary_wing;
  const double constant = s.moves() * rw.blade_profile_power_w() * s.slot_s / s.usable_energy_j();
  EXPECT_NEAR(rows[budget] + constant, energy / s.usable_energy_j(), 1e-12);
  const int slack = block_row(p, "energy.induced");
  for (int j = 0; j < s.moves(); ++j) EXPECT_NEAR(rows[slack + j], p.rows()[slack + j].upper, 1e-9) << "move " << j;
  EXPECT_LE(rows[budget], p.rows()[budget].upper);  // E <= usable: the current plan is feasible for the rows
  EXPECT_GE(rows[budget], p.rows()[budget].upper - 2.0 / s.usable_energy_j());
  // No budget: not one variable or row more.
  urp::Scenario none = s;
  none.max_energy_j.reset();
  none.energy_reserve_j.reset();
  const urp::TrajectoryProblem plain(none, plan);
  EXPECT_EQ(plain.problem().num_variables() + s.moves(), p.num_variables());
  EXPECT_EQ(plain.problem().num_rows() + s.moves() + 1, p.num_rows());
  EXPECT_EQ(block_row(plain.problem(), "energy.budget"), -1);
}

TEST(EnergyBudgetInput, ABudgetBelowTheLeastEnergyIsAnInputErrorNamingIt) {
  const urp::Scenario q = config_scenario("quadrotor.yaml");
  const urp::LeastEnergy least = urp::least_mission_energy(q);
  // 1600 m in 241 moves of 0.5 s: 13.28 m/s, above the least-power speed 10.2 m/s.
  EXPECT_NEAR(least.speed_mps, 1600.0 / (241 * 0.5), 1e-9);
  EXPECT_NEAR(least.energy_j, 241 * 0.5 * q.vehicle.propulsion.power_w(least.speed_mps), 1e-6);
  EXPECT_TRUE(least.convex_above_least_power);
  // The straight line at constant speed flies exactly the floor (no acceleration limit).
  urp::Scenario free_accel = q;
  free_accel.max_accel_mps2.reset();
  EXPECT_NEAR(energy_of(free_accel, urp::initial_plan(free_accel)), least.energy_j, 1e-6 * least.energy_j);
  try {
    config_scenario("quadrotor.yaml", {"max_energy_j=12000"});
    FAIL() << "no InputError";
  } catch (const urp::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("max_energy_j"), std::string::npos) << what;
    EXPECT_NE(what.find("12000 J is below the least energy"), std::string::npos) << what;
    EXPECT_NE(what.find(urp::format_number(least.energy_j) + " J"), std::string::npos) << what;
  }
  EXPECT_THROW(config_scenario("quadrotor.yaml", {"max_energy_j=20000", "energy_reserve_j=6000"}), urp::InputError);
  EXPECT_THROW(config_scenario("quadrotor.yaml", {"energy_reserve_j=100"}), urp::InputError);
  EXPECT_THROW(config_scenario("quadrotor.yaml", {"max_energy_j=-1"}), urp::InputError);
  EXPECT_THROW(config_scenario("quadrotor.yaml", {"max_energy_j=20000", "energy_reserve_j=20000"}), urp::InputError);
  EXPECT_THROW(config_scenario("quadrotor.yaml", {"max_energy_j=20000", "vehicle.propulsion=fixed_wing"}), urp::InputError);
  EXPECT_NO_THROW(config_scenario("quadrotor.yaml", {"max_energy_j=20000", "energy_reserve_j=1000"}));
  // Below the least-power speed (a long horizon) the floor is M dt P(V*): looping beats hovering.
  const urp::Scenario slow = config_scenario("quadrotor.yaml", {"horizon_s=300", "max_accel_mps2=null"});
  const urp::LeastEnergy floor = urp::least_mission_energy(slow);
  EXPECT_NEAR(floor.speed_mps, slow.vehicle.propulsion.min_power_speed_mps(), 1e-9);
  std::optional<urp::Plan> detour = urp::least_energy_plan(slow);
  ASSERT_TRUE(detour);
  EXPECT_LE(energy_of(slow, *detour), 1.001 * floor.energy_j);  // the corner's one short move
  EXPECT_GE(energy_of(slow, *detour), floor.energy_j * (1.0 - 1e-12));
}

TEST(EnergyBudget, OnTheQuadrotorABudgetBetweenTheLeastAndTheUnconstrainedEnergyIsMet) {
  urp::Scenario s = config_scenario("quadrotor.yaml");
  const urp::PlannerOptions options;
  const urp::SolveResult free_run = urp::plan_relay(s, options, urp::PlanMode::kBest);
  ASSERT_TRUE(free_run.success());
  const double unconstrained = energy_of(s, free_run.plan);
  EXPECT_NEAR(unconstrained, free_run.evaluation.propulsion_energy_j, 1e-6 * unconstrained);
  // 80 % of it is below the least energy here (15.8 kJ of 16.6 kJ: a 15 m/s quadrotor draws
  // 126-168 W at any speed it may fly), so the budget is midway between the ramped line's energy
  // (the least-energy start under the 4 m/s^2 limit) and the unconstrained plan's.
  EXPECT_THROW(config_scenario("quadrotor.yaml", {"max_energy_j=" + std::to_string(0.8 * unconstrained)}), urp::InputError);
  const double line = energy_of(s, *urp::ramped_line_plan(s));
  s.max_energy_j = 0.5 * (line + unconstrained);
  const urp::SolveResult budgeted = urp::plan_relay(s, options, urp::PlanMode::kBest);
  ASSERT_TRUE(budgeted.success()) << budgeted.message;
  EXPECT_LE(energy_of(s, budgeted.plan), *s.max_energy_j * (1.0 + 1e-6));
  EXPECT_LE(budgeted.evaluation.avg_secrecy_rate_bps_hz, free_run.evaluation.avg_secrecy_rate_bps_hz + 1e-9);
  EXPECT_GT(budgeted.evaluation.avg_secrecy_rate_bps_hz, 0.0);
  // At or above the unconstrained energy: the unconstrained plan (the rows are inactive; equal to
  // solver round-off), and bit for bit once no plan could exceed the budget (no rows at all).
  s.max_energy_j = unconstrained * (1.0 + 1e-9);
  const urp::SolveResult at = urp::plan_relay(s, options, urp::PlanMode::kBest);
  ASSERT_TRUE(at.success());
  EXPECT_NEAR(at.evaluation.avg_secrecy_rate_bps_hz, free_run.evaluation.avg_secrecy_rate_bps_hz, 1e-7);
  s.max_energy_j = 1e9;
  const urp::SolveResult above = urp::plan_relay(s, options, urp::PlanMode::kBest);
  EXPECT_EQ(above.plan.x_m, free_run.plan.x_m);
  EXPECT_EQ(above.evaluation.avg_secrecy_rate_bps_hz, free_run.evaluation.avg_secrecy_rate_bps_hz);
}

TEST(EnergyBudget, OnThePaperSceneEightyPercentOfTheUnconstrainedEnergyIsMet) {
  // The paper's 50 m/s relay: its best plan flies 97 of 201 moves at 50 m/s (about 1.3 kW), so
  // 80 % is far above the floor (paper scene with 1 s slots to stay fast).
  urp::Scenario s = config_scenario("paper.yaml", {"slot_s=1"});
  const urp::PlannerOptions options;
  const urp::SolveResult free_run = urp::plan_relay(s, options, urp::PlanMode::kBest);
  ASSERT_TRUE(free_run.success());
  s.max_energy_j = 0.8 * energy_of(s, free_run.plan);
  const urp::SolveResult budgeted = urp::plan_relay(s, options, urp::PlanMode::kBest);
  ASSERT_TRUE(budgeted.success()) << budgeted.message;
  EXPECT_LE(energy_of(s, budgeted.plan), *s.max_energy_j * (1.0 + 1e-6));
  EXPECT_LE(budgeted.evaluation.avg_secrecy_rate_bps_hz, free_run.evaluation.avg_secrecy_rate_bps_hz + 1e-9);
  EXPECT_GT(budgeted.evaluation.avg_secrecy_rate_bps_hz, 0.5 * free_run.evaluation.avg_secrecy_rate_bps_hz);
}

TEST(EnergyBudgetProperty, SecrecyIsNonDecreasingInTheBudgetOnSeededScenarios) {
  // A sweep up the budgets, each run of `ao` from its usual starts and once more from the plan of
  // the budget below (feasible there, so the energy rows keep it feasible and the SCP monotone);
  // the better is kept. Independent runs alone are not monotone: AO ends in different local optima
  // with and without binding rows (measured here: up to 0.2 % relative, notes in the README).
  urp::RandomScenarioOptions random;
  random.min_slots = 30;
  random.max_slots = 50;
  urp::PlannerOptions options;
  options.max_outer_iterations = 6;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const urp::Scenario s = urp::random_scenario(seed, random);
    const urp::SolveResult free_run = urp::plan_relay(s, options, urp::PlanMode::kAlternating);
    if (!free_run.success()) continue;
    const double unconstrained = energy_of(s, free_run.plan);
    const double least = urp::least_mission_energy(s).energy_j;
    double previous = -1.0;
    std::optional<urp::Plan> below;
    for (double f : {0.25, 0.5, 0.75, 1.0, 1.2}) {
      urp::Scenario b = s;
      b.max_energy_j = least + f * (unconstrained - least);
      urp::SolveResult r = urp::plan_relay(b, options, urp::PlanMode::kAlternating);
      if (below) {
        const urp::SolveResult warm = urp::plan_relay_from(b, options, urp::PlanMode::kAlternating, *below);
        if (warm.success() && (!r.success() || warm.evaluation.avg_secrecy_rate_bps_hz > r.evaluation.avg_secrecy_rate_bps_hz))
          r = warm;
      }
      const double rate = r.success() ? r.evaluation.avg_secrecy_rate_bps_hz : 0.0;
      if (r.success()) {
        // As a user checks it: from the plan.csv the planner writes, the moves' energy recomputed.
        const urp::Plan written = urp::parse_plan_csv(urp::format_plan_csv(b, r), "plan.csv", b.slot_s);
        EXPECT_LE(energy_of(b, written), *b.max_energy_j * (1.0 + 1e-6)) << "seed " << seed << " f " << f;
        below = r.plan;
      }
      EXPECT_GE(rate, previous - 1e-9) << "seed " << seed << " budget " << *b.max_energy_j << " J (f " << f << ")";
      previous = std::max(previous, rate);
    }
  }
}
