// Objective secrecy_energy_efficiency (modes/energy_efficiency.h): Dinkelbach on secret bits per
// Hz per joule of propulsion energy. The objective key and its refusals, the priced trajectory
// subproblem (exact at the current plan, derivatives), the Dinkelbach iteration (monotone, every
// iterate feasible), and a seeded property: the SEE plan's bits/J is at least the best-rate plan's
// and every hover plan's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "../support/derivative_check.h"
#include "../support/scenarios.h"
#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/io/output_io.h"
#include "uav_relay_planner/io/scenario_io.h"
#include "uav_relay_planner/modes/energy_efficiency.h"
#include "uav_relay_planner/modes/strategies.h"
#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/problems/trajectory_problem.h"
#include "uav_relay_planner/starts/baseline_plans.h"
#include "uav_relay_planner/starts/initial_plan.h"

namespace urp = uav_relay_planner;

namespace {

using uav_relay_planner_test::config_scenario;

std::string input_error(const std::vector<std::string>& overrides) {
  try {
    config_scenario("quadrotor.yaml", overrides);
  } catch (const urp::InputError& e) {
    return e.what();
  }
  return "";
}

// The quadrotor scene (config/quadrotor.yaml) on 50 slots of 2.4 s, no acceleration limit (fast).
urp::Scenario small_quadrotor() {
  return config_scenario("quadrotor.yaml", {"slot_s=2.4", "max_accel_mps2=null"});
}

double bits_per_joule(const urp::Evaluation& e) { return e.guaranteed_secrecy_bits_per_hz_per_joule; }

// A quadrotor-like random scene: 15 m/s, Alice-Bob 400..1200 m, 1-2 eves, 40..60 slots, a horizon
// of 1.2..2.5 times the flight, fixed endpoints on even seeds and free ones on odd seeds.
urp::Scenario quadrotor_scenario(unsigned seed) {
  std::mt19937 rng(seed);
  auto uniform = [&rng](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  urp::Scenario s;
  s.max_speed_mps = 15.0;
  const double distance = uniform(400.0, 1200.0), bearing = uniform(-M_PI, M_PI);
  const urp::Vec2 axis(std::cos(bearing), std::sin(bearing)), normal(-axis.y(), axis.x());
  s.alice = urp::Vec3::Zero();
  s.bob = urp::Vec3(distance * axis.x(), distance * axis.y(), 0.0);
  s.eves.clear();
  const int eves = std::uniform_int_distribution<int>(1, 2)(rng);
  for (int k = 0; k < eves; ++k) {
    const urp::Vec2 e = uniform(0.0, 1.0) * distance * axis + uniform(-0.5, 0.5) * distance * normal;
    s.eves.emplace_back(e.x(), e.y(), 0.0);
  }
  const int slots = std::uniform_int_distribution<int>(40, 60)(rng);
  s.horizon_s = std::round(uniform(1.2, 2.5) * distance / s.max_speed_mps);
  s.slot_s = s.horizon_s / slots;
  s.source_power_dbm = uniform(0.0, 20.0);
  s.relay_power_dbm = uniform(0.0, 20.0);
  if (seed % 2 == 0) {
    s.start = urp::Vec2(0.1 * distance * normal);
    s.end = urp::Vec2(distance * axis + 0.1 * distance * normal);
  } else {
    s.start.reset();
    s.end.reset();
  }
  urp::validate(s);
  return s;
}

}  // namespace

TEST(EnergyEfficiencyInput, TheObjectiveKeyParsesAndBadValuesAreInputErrorsNamingIt) {
  EXPECT_EQ(config_scenario("quadrotor.yaml").objective, urp::Objective::kSecrecyRate);
  EXPECT_EQ(config_scenario("quadrotor.yaml", {"objective=secrecy_energy_efficiency"}).objective,
            urp::Objective::kSecrecyEnergyEfficiency);
  EXPECT_EQ(config_scenario("quadrotor.yaml", {"objective=secrecy_rate"}).objective, urp::Objective::kSecrecyRate);
  for (const std::vector<std::string>& bad : {std::vector<std::string>{"objective=bits_per_joule"}, {"objective=3"},
                                              {"objective=[secrecy_rate]"}, {"objective=null"}}) {
    const std::string what = input_error(bad);
    EXPECT_NE(what.find("objective: must be secrecy_rate or secrecy_energy_efficiency"), std::string::npos)
        << bad[0] << ": " << what;
  }
  // quadrotor.yaml leaves the start at rest under 4 m/s^2, which a fixed wing cannot (min_speed.cpp).
  const std::string fixed_wing = input_error({"objective=secrecy_energy_efficiency", "vehicle.propulsion=fixed_wing", "max_accel_mps2=null"});
  EXPECT_NE(fixed_wing.find("objective: secrecy_energy_efficiency is supported for vehicle.propulsion rotary_wing"),
            std::string::npos)
      << fixed_wing;
  EXPECT_EQ(input_error({"objective=secrecy_rate", "vehicle.propulsion=fixed_wing", "max_accel_mps2=null"}), "");
  urp::Scenario s = small_quadrotor();
  s.objective = urp::Objective::kSecrecyEnergyEfficiency;
  try {
    urp::plan_relay(s, urp::PlannerOptions{}, urp::PlanMode::kFerry);
    FAIL() << "mode ferry planned a secrecy_energy_efficiency objective";
  } catch (const urp::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("objective: secrecy_energy_efficiency is not defined for mode ferry"),
              std::string::npos)
        << e.what();
  }
}

TEST(EnergyEfficiencyTerms, ThePricedTrajectoryObjectiveIsExactAtTheCurrentPlanAndMatchesFiniteDifferences) {
  const urp::Scenario s = small_quadrotor();
  const urp::Plan line = urp::initial_plan(s);
  const urp::Evaluation e = urp::evaluate(s, line);
  const double price = 0.01;  // per J, in PlanSearch's units (rate summed over the slots)
  const urp::TrajectoryProblem plain(s, line), priced(s, line, price);
  // At the start (the current plan, slacks at the exact induced factor) the priced objective is the
  // plain one minus price / N times the energy less its constant hover-profile term M dt P0.
  const urp::RotaryWingParams& rw = s.vehicle.propulsion.rotary_wing;
  const double constant = s.moves() * s.slot_s * rw.blade_profile_power_w();
  const double gap = plain.problem().objective_value(plain.problem().start()) -
                     priced.problem().objective_value(priced.problem().start());
  EXPECT_NEAR(gap, price / s.slots() * (e.propulsion_energy_j - constant), 1e-9 * price * e.propulsion_energy_j);
  EXPECT_EQ(priced.problem().num_variables(), plain.problem().num_variables() + s.moves());
  EXPECT_EQ(priced.problem().num_rows(), plain.problem().num_rows() + s.moves());
  // The slack rows hold (with equality) at the start: pricing adds no violation there.
  EXPECT_LE(priced.problem().max_violation(priced.problem().start()),
            plain.problem().max_violation(plain.problem().start()) + 1e-9);
  // A fixed wing cannot be priced (validate() refuses the objective first; the problem too).
  urp::Scenario wing = s;
  wing.vehicle.propulsion.kind = urp::PropulsionKind::kFixedWing;
  EXPECT_THROW(urp::TrajectoryProblem(wing, line, price), urp::InputError);
  // Derivatives, on a coarse plan so the dense check stays small.
  urp::Scenario coarse = s;
  coarse.slot_s = 10.0;
  const urp::TrajectoryProblem small(coarse, urp::initial_plan(coarse), price);
  std::vector<double> x = small.problem().start();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(0.002, 0.01);
  for (double& v : x) v += jitter(rng);
  uav_relay_planner_test::check_derivatives(small.problem(), x);
}

TEST(EnergyEfficiencyDinkelbach, BitsPerJouleNeverDecreasesAndEveryIterateIsFeasible) {
  const urp::Scenario s = small_quadrotor();
  const urp::PlannerOptions options;
  const urp::SolveResult rate = urp::plan_relay(s, options, urp::PlanMode::kAlternating);
  ASSERT_TRUE(rate.success()) << rate.message;
  const urp::DinkelbachResult d = urp::maximise_energy_efficiency(s, options, &urp::run_alternating, rate.plan);
  ASSERT_TRUE(d.result.success()) << d.result.message;
  ASSERT_GE(d.steps.size(), 2u) << "no Dinkelbach step was accepted: " << d.result.message;
  EXPECT_EQ(d.steps.front().bits_per_hz_per_joule, bits_per_joule(rate.evaluation));
  for (size_t k = 0; k < d.steps.size(); ++k) {
    const urp::DinkelbachStep& step = d.steps[k];
    const urp::Evaluation e = urp::evaluate(s, step.plan);  // the judge, again
    EXPECT_TRUE(e.feasible) << "iterate " << k << ": " << e.violations.worst() << " " << e.max_violation;
    EXPECT_EQ(bits_per_joule(e), step.bits_per_hz_per_joule) << "iterate " << k;
    if (k == 0) continue;
    EXPECT_GT(step.bits_per_hz_per_joule, d.steps[k - 1].bits_per_hz_per_joule) << "iterate " << k;
    EXPECT_EQ(step.price, d.steps[k - 1].bits_per_hz_per_joule) << "iterate " << k << " priced at the last q";
    EXPECT_GE(step.gain_bits_per_hz, 0.0) << "iterate " << k << ": S - q E < 0";
  }
  EXPECT_EQ(d.result.evaluation.guaranteed_secrecy_bits_per_hz_per_joule, d.steps.back().bits_per_hz_per_joule);
  // The rate-optimal plan is not the efficient one here: the efficient plan flies for less energy.
  EXPECT_LT(d.result.evaluation.propulsion_energy_j, rate.evaluation.propulsion_energy_j);
  // plan_relay with the objective gives the same kind of plan and reports the objective.
  urp::Scenario see = s;
  see.objective = urp::Objective::kSecrecyEnergyEfficiency;
  urp::PlannerOptions keep = options;
  keep.keep_iterate_plans = true;
  const urp::SolveResult planned = urp::plan_relay(see, keep, urp::PlanMode::kAlternating);
  ASSERT_TRUE(planned.success()) << planned.message;
  // Its history: the rate run's rows, then one "dinkelbach" row per accepted step, numbered on.
  ASSERT_FALSE(planned.history.empty());
  EXPECT_EQ(planned.history.back().stage, "dinkelbach");
  EXPECT_EQ(planned.iterate_plans.size(), planned.history.size());
  for (size_t i = 1; i < planned.history.size(); ++i)
    EXPECT_GE(planned.history[i].outer, planned.history[i - 1].outer) << "history row " << i;
  EXPECT_EQ(planned.iterate_plans.back().x_m, planned.plan.x_m);
  EXPECT_GE(bits_per_joule(planned.evaluation), bits_per_joule(rate.evaluation) * (1.0 - 1e-9)) << planned.message;
  EXPECT_NE(planned.message.find("Dinkelbach"), std::string::npos) << planned.message;
  const std::string summary = urp::format_summary_json(see, planned, "ao", {});
  EXPECT_NE(summary.find("\"objective\": \"secrecy_energy_efficiency\""), std::string::npos) << summary;
}

TEST(EnergyEfficiencyDinkelbach, PowerAndStaticModesKeepTheirPlansTheEnergyDoesNotDependOnThePowers) {
  urp::Scenario s = small_quadrotor();
  const urp::PlannerOptions options;
  const urp::SolveResult power = urp::plan_relay(s, options, urp::PlanMode::kPower);
  urp::Scenario see = s;
  see.objective = urp::Objective::kSecrecyEnergyEfficiency;
  const urp::SolveResult see_power = urp::plan_relay(see, options, urp::PlanMode::kPower);
  ASSERT_TRUE(see_power.success()) << see_power.message;
  EXPECT_EQ(see_power.plan.x_m, power.plan.x_m);
  EXPECT_NEAR(see_power.evaluation.propulsion_energy_j, power.evaluation.propulsion_energy_j, 1e-9);
  EXPECT_GE(bits_per_joule(see_power.evaluation), bits_per_joule(power.evaluation) * (1.0 - 1e-9));
  const urp::SolveResult hover = urp::plan_relay(s, options, urp::PlanMode::kStatic);
  const urp::SolveResult see_hover = urp::plan_relay(see, options, urp::PlanMode::kStatic);
  ASSERT_TRUE(see_hover.success()) << see_hover.message;
  EXPECT_EQ(see_hover.plan.x_m, hover.plan.x_m);
  EXPECT_EQ(bits_per_joule(see_hover.evaluation), bits_per_joule(hover.evaluation));
}

TEST(EnergyEfficiencyProperty, TheSeePlanBeatsTheBestRatePlanAndEveryHoverPlanPerJouleOnSeededScenarios) {
  urp::PlannerOptions options;
  options.max_outer_iterations = 10;
  int checked = 0, hover_checked = 0, strictly_better = 0;
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const urp::Scenario s = quadrotor_scenario(seed);
    const std::string where = "seed " + std::to_string(seed) + " (N " + std::to_string(s.slots()) + ", " +
                              (s.start ? "fixed" : "free") + " endpoints)";
    const urp::SolveResult rate = urp::plan_relay(s, options, urp::PlanMode::kBest);
    if (!rate.success()) continue;
    urp::Scenario see_scenario = s;
    see_scenario.objective = urp::Objective::kSecrecyEnergyEfficiency;
    const urp::SolveResult see = urp::plan_relay(see_scenario, options, urp::PlanMode::kBest);
    ASSERT_TRUE(see.success()) << where << ": " << see.message;
    ++checked;
    const double q = bits_per_joule(see.evaluation);
    EXPECT_TRUE(urp::evaluate(s, see.plan).feasible) << where;
    EXPECT_GE(q, bits_per_joule(rate.evaluation) * (1.0 - 1e-9))
        << where << ": SEE " << q << " < best-rate " << bits_per_joule(rate.evaluation) << " bits/Hz per J; "
        << see.message;
    if (q > bits_per_joule(rate.evaluation) * (1.0 + 1e-6)) ++strictly_better;
    if (s.start) continue;  // a hover plan cannot start and end at fixed endpoints
    // Hover plans: the static baseline's point, and points along Alice-Bob and above each eve,
    // each with its DC powers (mode power from the hover plan).
    std::vector<urp::Vec2> points{urp::find_static_point(s).point};
    for (double f : {0.0, 0.25, 0.5, 0.75, 1.0}) points.push_back(f * s.bob.head<2>() + (1.0 - f) * s.alice.head<2>());
    for (const urp::Vec3& e : s.eves) points.push_back(e.head<2>());
    for (const urp::Vec2& p : points) {
      const urp::SolveResult h = urp::plan_relay_from(s, options, urp::PlanMode::kPower, urp::static_initial_plan(s, p));
      if (!h.success()) continue;
      ++hover_checked;
      EXPECT_GE(q, bits_per_joule(h.evaluation) * (1.0 - 1e-9))
          << where << ": SEE " << q << " < hover at (" << p.x() << ", " << p.y() << ") " << bits_per_joule(h.evaluation);
    }
  }
  EXPECT_GE(checked, 5) << "too few seeded scenarios planned";
  EXPECT_GE(hover_checked, 10) << "too few hover plans compared";
  EXPECT_GE(strictly_better, 1) << "Dinkelbach never improved on a best-rate plan";
}
