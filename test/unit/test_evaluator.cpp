// The evaluator against values computed by hand on a 3-slot case.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "uav_relay_planner/evaluator.h"

namespace uav_relay_planner {
namespace {

// Alice (0,0), Bob (100,0), Eve (50,100) on the ground, H = 10 m, g0 = 100 (20 dB), N = 3.
// The UAV passes over Alice, the midpoint and Bob. Hand values:
//   slot 1: d_ar^2 = 100,  ps = 3 W          -> R_r = log2(1 + 3) = 2
//   slot 2: d_rd^2 = 2600, pr = 26 W         -> R_b = log2(1 + 1) = 1
//           d_re^2 = 10100                   -> R_e = log2(1 + 2600/10100)
//   slot 3: d_rd^2 = 100,  pr = 1 W          -> R_b = 1,  d_re^2 = 12600 -> R_e = log2(1 + 100/12600)
Scenario three_slot_scenario() {
  Scenario s;
  s.alice = Vec3(0, 0, 0);
  s.bob = Vec3(100, 0, 0);
  s.eves = {Vec3(50, 100, 0)};
  s.altitude_m = 10;
  s.horizon_s = 3;
  s.slot_s = 1;
  s.max_speed_mps = 100;
  s.start.reset();
  s.end.reset();
  s.source_power_dbm = 30;  // 1 W: N Ps = 3 W, used exactly
  s.relay_power_dbm = 40;   // 10 W: N Pr = 30 W
  s.ref_snr_db = 20;
  s.bandwidth_hz = 1e6;
  return s;
}

Plan three_slot_plan() {
  Plan p;
  p.x_m = {0, 50, 100};
  p.y_m = {0, 0, 0};
  p.source_power_w = {3, 0, 0};
  p.relay_power_w = {0, 26, 1};
  return p;
}

TEST(Evaluator, ThreeSlotRatesMatchHandValues) {
  const Evaluation ev = evaluate(three_slot_scenario(), three_slot_plan());
  EXPECT_NEAR(ev.rate_relay[0], 2.0, 1e-12);
  EXPECT_NEAR(ev.rate_relay[1], 0.0, 1e-12);
  EXPECT_NEAR(ev.rate_bob[1], 1.0, 1e-12);
  EXPECT_NEAR(ev.rate_bob[2], 1.0, 1e-12);
  const double eve1 = std::log2(1.0 + 2600.0 / 10100.0), eve2 = std::log2(1.0 + 100.0 / 12600.0);
  EXPECT_NEAR(ev.rate_eve[1], eve1, 1e-12);
  EXPECT_NEAR(ev.rate_eve[2], eve2, 1e-12);
  const double secrecy = 2.0 - eve1 - eve2;
  EXPECT_NEAR(ev.secrecy_rate_bits_per_hz, secrecy, 1e-12);
  EXPECT_NEAR(ev.avg_secrecy_rate_bps_hz, secrecy / 3.0, 1e-12);
  EXPECT_NEAR(ev.secrecy_bits, secrecy / 3.0 * 1e6 * 3.0, 1e-6);
  // Bob's causality is tight at n = 3 (2 bits out, 2 bits in) and the source budget is used exactly.
  EXPECT_TRUE(ev.feasible) << "worst: " << ev.violations.worst() << " = " << ev.max_violation;
  EXPECT_EQ(ev.max_violation, 0.0);
}

// Issue 20, item 9: the causality excess is scaled by what the relay has received so far, not by
// the whole mission's reception. The relay hovers midway, receives 1 bit/Hz in slots 0 and 1 and
// 10 in slots 2..8, and forwards 1 bit/Hz in slot 1 and 1 + 1e-5 in slot 2: 1e-5 over the 2 bits
// received by then (scaled 5e-6, infeasible), though only 1.4e-7 of the mission's 72 bits.
TEST(Evaluator, CausalityExcessIsScaledByTheReceptionSoFar) {
  Scenario s = three_slot_scenario();
  s.eves = {Vec3(0, 5000, 0)};  // far: her causality chain stays slack
  s.horizon_s = 10;
  s.ref_snr_db = 60;
  s.source_power_dbm = s.relay_power_dbm = 40;
  const double d2 = 50.0 * 50.0 + 10.0 * 10.0, g0 = s.ref_snr();
  auto power_for = [&](double rate_bps_hz) { return std::expm1(rate_bps_hz * std::log(2.0)) * d2 / g0; };
  Plan p;
  p.x_m.assign(10, 50.0);
  p.y_m.assign(10, 0.0);
  p.source_power_w.assign(10, power_for(10.0));
  p.source_power_w[0] = p.source_power_w[1] = power_for(1.0);
  p.source_power_w[9] = 0.0;
  p.relay_power_w.assign(10, 0.0);
  p.relay_power_w[1] = power_for(1.0);
  p.relay_power_w[2] = power_for(1.0 + 1e-5);
  const Evaluation ev = evaluate(s, p);
  EXPECT_NEAR(ev.violations.at("causality_bob"), 1e-5 / 2.0, 1e-9);
  EXPECT_FALSE(ev.feasible) << "worst: " << ev.violations.worst() << " = " << ev.max_violation;
  p.relay_power_w[2] = power_for(1.0 + 1e-7);  // 5e-8 of the reception so far: within the tolerance
  EXPECT_TRUE(evaluate(s, p).feasible);
}

TEST(Evaluator, ViolationsAreScaledByTheirConstraint) {
  const Scenario s = three_slot_scenario();
  Plan p = three_slot_plan();
  p.relay_power_w[2] = 2;  // R_b[3] = log2(3): Bob receives 1 + log2 3 > 2 bits relayed
  Evaluation ev = evaluate(s, p);
  EXPECT_FALSE(ev.feasible);
  EXPECT_NEAR(ev.violations.at("causality_bob"), (1.0 + std::log2(3.0) - 2.0) / 2.0, 1e-12)
      << "scaled by the reception so far (2 bits)";
  EXPECT_EQ(ev.violations.worst(), "causality_bob");

  Scenario slow = s;
  slow.max_speed_mps = 40;  // V = 40 m, the plan moves 50 m per slot
  ev = evaluate(slow, three_slot_plan());
  EXPECT_NEAR(ev.violations.at("mobility"), 0.25, 1e-12);

  p = three_slot_plan();
  p.source_power_w[0] = 3.3;  // 10 % over N Ps
  EXPECT_NEAR(evaluate(s, p).violations.at("source_budget"), 0.1, 1e-12);
  p = three_slot_plan();
  p.relay_power_w[0] = 0.5;  // the relay has nothing to send in slot 1
  EXPECT_NEAR(evaluate(s, p).violations.at("nonnegativity"), 0.05, 1e-12);

  Scenario fixed = s;
  fixed.start = Vec2(-200, 0);  // 200 m from q[1], V = 100 m
  fixed.end = Vec2(100, 150);   // 150 m from q[N]
  ev = evaluate(fixed, three_slot_plan());
  EXPECT_NEAR(ev.violations.at("start"), 1.0, 1e-12);
  EXPECT_NEAR(ev.violations.at("end"), 0.5, 1e-12);
}

TEST(Evaluator, WrongShapeIsAnInputError) {
  const Scenario s = three_slot_scenario();
  Plan p = three_slot_plan();
  p.x_m.pop_back();
  EXPECT_THROW(evaluate(s, p), InputError);
  EXPECT_THROW(validate(s, p), InputError);
}

// A solver may hand the evaluator a NaN (a failed solve): that is a plan like any other, judged
// infeasible with the field named, not an exception the search has to catch.
TEST(Evaluator, ANonFinitePlanIsInfeasibleWithTheFieldNamed) {
  const Scenario s = three_slot_scenario();
  Plan p = three_slot_plan();
  p.relay_power_w[1] = std::nan("");
  const Evaluation e = evaluate(s, p);
  EXPECT_FALSE(e.feasible) << "a plan with a NaN power must not be feasible";
  EXPECT_EQ(e.non_finite, "plan.relay_power_w[1]");
  EXPECT_NE(e.infeasibility().find("relay_power_w[1]"), std::string::npos) << e.infeasibility();
  EXPECT_TRUE(std::isinf(e.max_violation)) << "max_violation " << e.max_violation;
  EXPECT_EQ(e.secrecy_rate_bits_per_hz, 0.0) << "nothing is computed from a non-finite plan";
  ASSERT_EQ(e.rate_bob.size(), 3u);

  p = three_slot_plan();
  p.x_m[2] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(evaluate(s, p).non_finite, "plan.x_m[2]");
  EXPECT_TRUE(evaluate(s, three_slot_plan()).non_finite.empty()) << "a finite plan names no field";
}

// At the edges (a user's plan file, a warm start, an old plan to replan) a non-finite value is
// bad input: validate() says which field and which rule.
TEST(Evaluator, ValidateRejectsANonFinitePlanNamingTheField) {
  const Scenario s = three_slot_scenario();
  EXPECT_NO_THROW(validate(s, three_slot_plan()));
  Plan p = three_slot_plan();
  p.relay_power_w[1] = std::nan("");
  try {
    validate(s, p);
    FAIL() << "NaN power accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("plan.relay_power_w[1]: must be finite"), std::string::npos) << e.what();
  }
}

TEST(Evaluator, ASecondEveNeverRaisesTheRate) {
  const Scenario one = three_slot_scenario();
  Scenario two = one;
  two.eves.push_back(Vec3(80, -20, 0));
  Scenario same = one;
  same.eves.push_back(one.eves[0]);
  Plan p = three_slot_plan();
  for (int trial = 0; trial < 50; ++trial) {
    p.y_m = {std::sin(trial) * 40.0, std::cos(trial) * 30.0, std::sin(2.0 * trial) * 20.0};
    const double base = evaluate(one, p).secrecy_rate_bits_per_hz;
    EXPECT_LE(evaluate(two, p).secrecy_rate_bits_per_hz, base + 1e-12) << "trial " << trial;
    EXPECT_DOUBLE_EQ(evaluate(same, p).secrecy_rate_bits_per_hz, base) << "trial " << trial;
  }
}

}  // namespace
}  // namespace uav_relay_planner
