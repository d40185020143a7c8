// Propulsion models (model/propulsion.h) against the papers' numbers, their derivatives, the energy
// of a plan in the evaluator and the output files, and the vehicle keys. Core library only.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/io/output_io.h"
#include "uav_relay_planner/io/plan_csv.h"
#include "uav_relay_planner/io/scenario_io.h"
#include "uav_relay_planner/model/propulsion.h"
#include "uav_relay_planner/solve_result.h"

namespace urp = uav_relay_planner;

namespace {

// Zeng, Xu, Zhang 2019 eq. (12) with Table I, written out here independently of the library.
double paper_rotary_power_w(double v) {
  const double W = 20, rho = 1.225, R = 0.4, A = 0.503, Omega = 300, s = 0.05, d0 = 0.6, delta = 0.012, k = 0.1;
  const double P0 = delta / 8 * rho * s * A * std::pow(Omega * R, 3);
  const double Pi = (1 + k) * std::pow(W, 1.5) / std::sqrt(2 * rho * A);
  const double v0 = std::sqrt(W / (2 * rho * A)), U = Omega * R;
  return P0 * (1 + 3 * v * v / (U * U)) +
         Pi * std::sqrt(std::sqrt(1 + std::pow(v, 4) / (4 * std::pow(v0, 4))) - v * v / (2 * v0 * v0)) +
         0.5 * d0 * rho * s * A * v * v * v;
}

// A 4-slot scene (slot_s 0.5) with both endpoints fixed: 5 moves.
const char* kScene =
    "alice: [0, 0, 0]\nbob: [2000, 0, 0]\neves: [[1000, 100, 0]]\nhorizon_s: 2\nslot_s: 0.5\n"
    "start: [0, 0]\nend: [30, 0]\nbandwidth_hz: 1.0e+6\n";

urp::Scenario scene(const std::vector<std::string>& overrides = {}) {
  urp::Scenario s;
  urp::PlannerOptions o;
  urp::load_scenario_string(kScene, s, o, overrides);
  return s;
}

std::string error_of(const std::vector<std::string>& overrides) {
  try {
    scene(overrides);
  } catch (const urp::InputError& e) {
    return e.what();
  }
  return "no error";
}

// Slots at x = 0, 5, 5, 20 (y = 0): moves 0, 5, 0, 15 and 10 m to the end at 30: speeds 0, 10, 0, 30, 20 m/s.
urp::Plan hand_plan() {
  urp::Plan p;
  p.x_m = {0, 5, 5, 20};
  p.y_m = {0, 0, 0, 0};
  p.source_power_w = {0.01, 0.01, 0.01, 0};
  p.relay_power_w = {0, 0.01, 0.01, 0.01};
  return p;
}

}  // namespace

TEST(Propulsion, RotaryWingReproducesZengXuZhangTableI) {
  const urp::RotaryWingParams p;
  EXPECT_NEAR(p.blade_profile_power_w(), 79.86, 0.005);
  EXPECT_NEAR(p.induced_power_w(), 88.63, 0.005);
  EXPECT_NEAR(p.hover_induced_velocity_mps(), 4.03, 0.005);
  EXPECT_DOUBLE_EQ(p.tip_speed_mps(), 120.0);
  const urp::PropulsionModel m;  // the default: rotary wing
  EXPECT_EQ(m.kind, urp::PropulsionKind::kRotaryWing);
  EXPECT_NEAR(m.hover_power_w(), 168.5, 0.05);
  EXPECT_NEAR(m.hover_power_w(), p.blade_profile_power_w() + p.induced_power_w(), 1e-9);
  for (double v : {0.0, 1.0, 4.0, 10.0, 18.3, 30.0, 50.0, 100.0})
    EXPECT_NEAR(m.power_w(v), paper_rotary_power_w(v), 1e-9 * paper_rotary_power_w(v)) << v;
  const double v_min_power = m.min_power_speed_mps();
  EXPECT_NEAR(v_min_power, 10.2, 0.05);
  EXPECT_NEAR(m.power_w(v_min_power), 126.0, 0.1);
  EXPECT_NEAR(m.dpower_dspeed(v_min_power), 0.0, 1e-6);
  const double v_max_range = m.max_range_speed_mps();
  EXPECT_NEAR(v_max_range, 18.3, 0.05);
  // At the most-range speed P / V is stationary: P'(V) = P(V) / V (the tangent through the origin).
  EXPECT_NEAR(m.dpower_dspeed(v_max_range), m.power_w(v_max_range) / v_max_range, 1e-6);
  EXPECT_NEAR(m.power_w(50.0), 1284.0, 0.5);  // the "about 1.3 kW" at 50 m/s
}

TEST(Propulsion, FixedWingOptimaAreTheAnalyticSpeeds) {
  urp::PropulsionModel m;
  m.kind = urp::PropulsionKind::kFixedWing;
  const double c1 = 9.26e-4, c2 = 2250.0;
  EXPECT_NEAR(m.min_power_speed_mps(), std::pow(c2 / (3 * c1), 0.25), 1e-6);  // 30.0 m/s
  EXPECT_NEAR(m.max_range_speed_mps(), std::pow(c2 / c1, 0.25), 1e-6);        // 39.5 m/s
  EXPECT_NEAR(m.power_w(30.0), c1 * 27000.0 + c2 / 30.0, 1e-9);
  EXPECT_EQ(m.hover_power_w(), std::numeric_limits<double>::infinity());
  EXPECT_EQ(m.slowest_speed_mps(), 3.0);
}

TEST(Propulsion, DerivativesMatchCentralDifferences) {
  urp::PropulsionModel rotary, fixed;
  fixed.kind = urp::PropulsionKind::kFixedWing;
  rotary.rotary_wing.weight_n = 35.0;  // away from the defaults, too
  for (const urp::PropulsionModel& model : {urp::PropulsionModel{}, rotary, fixed}) {
    for (double v : {0.05, 0.5, 3.0, 4.03, 10.2, 18.3, 30.0, 50.0, 100.0}) {
      const double h = 1e-5 * std::max(1.0, v);
      const double fd = (model.power_w(v + h) - model.power_w(v - h)) / (2 * h);
      EXPECT_NEAR(model.dpower_dspeed(v), fd, 1e-6 * std::max(1.0, std::abs(fd)))
          << urp::propulsion_name(model.kind) << " at " << v << " m/s";
    }
  }
  EXPECT_EQ(urp::PropulsionModel{}.dpower_dspeed(0.0), 0.0);  // hover is a stationary point
}

TEST(Propulsion, PlanEnergyIsEveryMoveAtItsSpeedOverTheFlownPath) {
  const urp::Scenario s = scene();
  const urp::Plan plan = hand_plan();
  const urp::Evaluation e = urp::evaluate(s, plan);
  const std::vector<double> speeds = {0, 10, 0, 30, 20};  // start, 4 slots, end
  ASSERT_EQ(e.move_power_w.size(), speeds.size());
  ASSERT_EQ(static_cast<int>(e.move_power_w.size()), s.moves());
  double energy = 0.0, peak = 0.0;
  for (size_t i = 0; i < speeds.size(); ++i) {
    const double p = paper_rotary_power_w(speeds[i]);
    EXPECT_NEAR(e.move_power_w[i], p, 1e-9 * p) << i;
    energy += p * 0.5;
    peak = std::max(peak, p);
  }
  EXPECT_NEAR(e.propulsion_energy_j, energy, 1e-9 * energy);
  EXPECT_NEAR(e.mean_propulsion_power_w, energy / 2.5, 1e-9 * energy);
  EXPECT_NEAR(e.peak_propulsion_power_w, peak, 1e-9 * peak);
  EXPECT_NEAR(e.secrecy_bits_per_hz_per_joule, e.avg_secrecy_rate_bps_hz * 2.0 / energy, 1e-12);
  EXPECT_TRUE(e.propulsion_note.empty());

  // A free start: the first slot has no move into it, so 4 moves.
  urp::Scenario free_start = s;
  free_start.start.reset();
  const urp::Evaluation f = urp::evaluate(free_start, plan);
  ASSERT_EQ(f.move_power_w.size(), 4u);
  EXPECT_NEAR(f.propulsion_energy_j, energy - 0.5 * paper_rotary_power_w(0), 1e-9 * energy);
}

TEST(Propulsion, EnergyChangesNoJudgementButAFixedWingsMinimumSpeed) {
  // Reporting only without a budget: another model leaves every rate and violation as it was,
  // except that a fixed wing must not fly slower than min_speed_mps (families/min_speed.cpp).
  const urp::Plan plan = hand_plan();
  const urp::Evaluation a = urp::evaluate(scene(), plan);
  const urp::Evaluation b = urp::evaluate(scene({"vehicle.propulsion=fixed_wing", "vehicle.rotary_wing.weight_n=50"}), plan);
  const urp::Evaluation c = urp::evaluate(scene({"vehicle.rotary_wing.weight_n=50"}), plan);
  EXPECT_EQ(a.secrecy_rate_bits_per_hz, b.secrecy_rate_bits_per_hz);
  EXPECT_EQ(a.max_violation, c.max_violation);
  EXPECT_EQ(a.feasible, c.feasible);
  const int min_speed = urp::family_index("min_speed");
  for (size_t i = 0; i < a.violations.size(); ++i) {
    if (static_cast<int>(i) != min_speed) EXPECT_EQ(a.violations[i], b.violations[i]);
    EXPECT_EQ(a.violations[i], c.violations[i]);
  }
  EXPECT_EQ(a.violations.at("min_speed"), 0.0);
  EXPECT_NEAR(b.violations.at("min_speed"), 1.5 / 25.0, 1e-12);  // the hovering moves: (3 m/s * 0.5 s) / V
  EXPECT_FALSE(b.feasible);
}

TEST(Propulsion, AFixedWingCannotHoverSoItsEnergyIsUndefined) {
  const urp::Scenario s = scene({"vehicle.propulsion=fixed_wing"});
  const urp::Evaluation e = urp::evaluate(s, hand_plan());
  EXPECT_TRUE(std::isnan(e.propulsion_energy_j));
  EXPECT_TRUE(std::isnan(e.mean_propulsion_power_w));
  EXPECT_NE(e.propulsion_note.find("fixed wing cannot hover: move 1 at 0 m/s"), std::string::npos) << e.propulsion_note;
  EXPECT_NE(e.propulsion_note.find("vehicle.fixed_wing.min_speed_mps 3 m/s"), std::string::npos) << e.propulsion_note;
  EXPECT_NEAR(e.move_power_w[1], 9.26e-4 * 1000 + 2250.0 / 10, 1e-9);  // the flyable moves keep their power
  urp::SolveResult r;
  r.plan = hand_plan();
  r.evaluation = e;
  const std::string json = urp::format_summary_json(s, r, "ao", {});
  for (const char* key : {"\"propulsion\": \"fixed_wing\"", "\"propulsion_energy_j\": null", "\"hover_power_w\": null",
                          "\"secrecy_bits_per_joule\": null", "\"propulsion_note\": \"fixed wing cannot hover"})
    EXPECT_NE(json.find(key), std::string::npos) << key << " in\n" << json;

  // Flown fast enough everywhere it has an energy.
  urp::Plan moving = hand_plan();
  moving.x_m = {5, 10, 15, 20};  // 10 m/s, then 20 m/s to the end at 30
  const urp::Evaluation m = urp::evaluate(s, moving);
  EXPECT_TRUE(m.propulsion_note.empty()) << m.propulsion_note;
  EXPECT_NEAR(m.propulsion_energy_j, 0.5 * (4 * (9.26e-4 * 1000 + 2250.0 / 10) + 9.26e-4 * 8000 + 2250.0 / 20), 1e-9);
}

TEST(Propulsion, PlanCsvAndSummaryCarryTheEnergy) {
  const urp::Scenario s = scene();
  urp::SolveResult r;
  r.plan = hand_plan();
  r.evaluation = urp::evaluate(s, r.plan);
  const std::string csv = urp::format_plan_csv(s, r);
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "n,t_s,x_m,y_m,z_m,source_power_w,relay_power_w,rate_relay,rate_bob,rate_eve,propulsion_power_w");
  // Each row's last cell is the power of the move into its point: from the fixed start for slot 1.
  const std::vector<double> into = {0, 10, 0, 30};
  for (int n = 0; n < 4; ++n) {
    ASSERT_TRUE(std::getline(in, line));
    const double p = std::stod(line.substr(line.rfind(',') + 1));
    EXPECT_NEAR(p, paper_rotary_power_w(into[n]), 1e-9 * p) << line;
  }
  const std::string json = urp::format_summary_json(s, r, "ao", {});
  for (const char* key : {"\"propulsion\": \"rotary_wing\"", "\"propulsion_energy_j\": ", "\"mean_propulsion_power_w\": ",
                          "\"peak_propulsion_power_w\": ", "\"hover_power_w\": 168.48", "\"secrecy_bits_per_hz_per_joule\": ",
                          "\"secrecy_bits_per_joule\": ", "\"propulsion_note\": \"\""})
    EXPECT_NE(json.find(key), std::string::npos) << key << " in\n" << json;
  EXPECT_EQ(json.find("\"secrecy_bits_per_joule\": null"), std::string::npos) << json;

  // A free start's first row has an empty power cell; the reader takes files with and without the column.
  urp::Scenario free_start = s;
  free_start.start.reset();
  r.evaluation = urp::evaluate(free_start, r.plan);
  const std::string free_csv = urp::format_plan_csv(free_start, r);
  const std::string row1 = free_csv.substr(free_csv.find('\n') + 1, free_csv.find('\n', free_csv.find('\n') + 1) - free_csv.find('\n') - 1);
  EXPECT_EQ(row1.back(), ',') << row1;
  const urp::Plan back = urp::parse_plan_csv(free_csv, "plan.csv", s.slot_s);
  const urp::Plan old = urp::parse_plan_csv(
      "n,t_s,x_m,y_m,z_m,source_power_w,relay_power_w,rate_relay,rate_bob,rate_eve\n"
      "1,0.25,0,0,100,0.01,0,1,1,1\n2,0.75,5,0,100,0.01,0.01,1,1,1\n3,1.25,5,0,100,0.01,0.01,1,1,1\n"
      "4,1.75,20,0,100,0,0.01,1,1,1\n",
      "old.csv", s.slot_s);
  EXPECT_EQ(back.x_m, r.plan.x_m);
  EXPECT_EQ(back.relay_power_w, r.plan.relay_power_w);
  EXPECT_EQ(old.x_m, r.plan.x_m);
  EXPECT_EQ(old.source_power_w, r.plan.source_power_w);
}

TEST(Propulsion, VehicleKeysAreReadAndBadValuesNamed) {
  const urp::Scenario d = scene();
  EXPECT_EQ(d.vehicle.propulsion, urp::PropulsionModel{});
  const urp::Scenario s = scene({"vehicle.propulsion=fixed_wing", "vehicle.rotary_wing.weight_n=30",
                                 "vehicle.rotary_wing.rotor_solidity=0.07", "vehicle.fixed_wing.c1_kg_per_m=0.001",
                                 "vehicle.fixed_wing.c2_kg_m3_per_s4=3000", "vehicle.fixed_wing.min_speed_mps=12"});
  EXPECT_EQ(s.vehicle.propulsion.kind, urp::PropulsionKind::kFixedWing);
  EXPECT_EQ(s.vehicle.propulsion.rotary_wing.weight_n, 30.0);
  EXPECT_EQ(s.vehicle.propulsion.rotary_wing.rotor_solidity, 0.07);
  EXPECT_EQ(s.vehicle.propulsion.fixed_wing.c1_kg_per_m, 0.001);
  EXPECT_EQ(s.vehicle.propulsion.fixed_wing.c2_kg_m3_per_s4, 3000.0);
  EXPECT_EQ(s.vehicle.propulsion.fixed_wing.min_speed_mps, 12.0);
  EXPECT_FALSE(s.vehicle == d.vehicle);
  // rosparam's YAML quotes strings: a quoted name is accepted.
  EXPECT_EQ(scene({"vehicle.propulsion=\"fixed_wing\""}).vehicle.propulsion.kind, urp::PropulsionKind::kFixedWing);
  {
    urp::Scenario q;
    urp::PlannerOptions o;
    urp::load_scenario_string(std::string(kScene) + "vehicle:\n  propulsion: 'rotary_wing'\n  rotary_wing: {air_density_kg_m3: 1.0}\n", q, o);
    EXPECT_EQ(q.vehicle.propulsion.rotary_wing.air_density_kg_m3, 1.0);
  }
  auto expect_error = [](const std::vector<std::string>& overrides, const std::string& text) {
    const std::string what = error_of(overrides);
    EXPECT_NE(what.find(text), std::string::npos) << overrides[0] << ": " << what;
  };
  expect_error({"vehicle.propulsion=jet"}, "vehicle.propulsion: must be rotary_wing or fixed_wing (got 'jet')");
  expect_error({"vehicle.propulsion=[1]"}, "vehicle.propulsion: must be rotary_wing or fixed_wing");
  expect_error({"vehicle.rotary_wing.air_density_kg_m3=0"}, "vehicle.rotary_wing.air_density_kg_m3: must be a finite number in (0, 10] kg/m^3 (got 0)");
  expect_error({"vehicle.rotary_wing.weight_n=-20"}, "vehicle.rotary_wing.weight_n: must be");
  expect_error({"vehicle.rotary_wing.rotor_solidity=2"}, "vehicle.rotary_wing.rotor_solidity: must be");
  expect_error({"vehicle.rotary_wing.blade_angular_velocity_radps=.nan"}, "vehicle.rotary_wing.blade_angular_velocity_radps: must be");
  expect_error({"vehicle.rotary_wing.weight_n=\"20\""}, "vehicle.rotary_wing.weight_n: must be a number");
  expect_error({"vehicle.rotary_wing.mass_kg=2"}, "vehicle.rotary_wing.mass_kg: unknown key");
  expect_error({"vehicle.rotary_wing=3"}, "vehicle.rotary_wing: must be a mapping");
  expect_error({"vehicle.fixed_wing.c1_kg_per_m=0"}, "vehicle.fixed_wing.c1_kg_per_m: must be");
  expect_error({"vehicle.fixed_wing.c2_kg_m3_per_s4=-1"}, "vehicle.fixed_wing.c2_kg_m3_per_s4: must be");
  expect_error({"vehicle.fixed_wing.min_speed_mps=0"}, "vehicle.fixed_wing.min_speed_mps: must be");
}
