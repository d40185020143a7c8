// Seeded property test: whatever the scenario, the flight reference of a feasible plan never asks
// more of the vehicle than the plan does, and a vehicle that tracks it in still air realizes the
// reference's secrecy. Scenarios: campaign/metamorphic.h's random_scenario() (random nodes, 1 to 3
// eves, budgets, fixed or free endpoints) with a random acceleration limit and yaw policy.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "uav_relay_planner/campaign/metamorphic.h"
#include "uav_relay_planner/flight/reference.h"
#include "uav_relay_planner/flight/vehicle_sim.h"
#include "uav_relay_planner/planner.h"

namespace urp = uav_relay_planner;

TEST(FlightProperties, TheReferenceKeepsThePlansLimitsOnSeededScenarios) {
  int flown = 0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    urp::RandomScenarioOptions ro;
    ro.min_slots = 30;
    ro.max_slots = 60;
    urp::Scenario s = urp::random_scenario(seed, ro);
    std::mt19937 rng(seed * 7919u);
    s.max_accel_mps2 = std::uniform_real_distribution<double>(1.0, 10.0)(rng);
    s.vehicle.yaw_policy = static_cast<urp::YawPolicy>(seed % 3);
    s.vehicle.max_yaw_rate_radps = std::uniform_real_distribution<double>(0.2, 2.0)(rng);
    urp::PlannerOptions o;
    o.max_outer_iterations = 4;
    urp::SolveResult r;
    try {
      r = urp::plan_relay(s, o, urp::PlanMode::kAlternating);
    } catch (const urp::InputError&) {
      continue;  // a random limit the fixed endpoints cannot meet
    }
    if (!r.success()) continue;
    ++flown;
    const std::string where = "seed " + std::to_string(seed) + " (N " + std::to_string(s.slots()) + ", A " +
                              std::to_string(*s.max_accel_mps2) + ", " + (s.start ? "fixed" : "free") + " endpoints)";
    const urp::FlightReference ref(s, r.plan);
    const auto samples = urp::sample_reference(s, ref);
    const urp::ReferenceReport rep = urp::report_reference(s, r.plan, ref, samples, r.evaluation.avg_secrecy_rate_bps_hz);
    const double a = *s.max_accel_mps2;
    EXPECT_LE(rep.worst_accel_mps2, a * (1.0 + 2e-6)) << where;
    EXPECT_LE(rep.worst_speed_mps, s.max_speed_mps * (1.0 + 2e-6)) << where;
    EXPECT_LE(rep.worst_yaw_rate_radps, s.vehicle.max_yaw_rate_radps + 1e-9) << where;
    EXPECT_LE(rep.max_deviation_m, a * (1.0 + 2e-6) * s.slot_s * s.slot_s / 8.0 + 1e-9) << where;
    if (s.start) {
      EXPECT_EQ(rep.start_speed_mps, 0.0) << where << ": a fixed start is left at rest";
    }
    if (s.end) {
      EXPECT_LE(samples.back().velocity_mps.norm(), 1e-9) << where << ": a fixed end is reached at rest";
    }
    for (const auto& x : samples) {
      ASSERT_LE(x.velocity_mps.norm(), s.max_speed_mps * (1.0 + 2e-6)) << where << " at " << x.t_s;
      ASSERT_LE(x.accel_mps2.norm(), a * (1.0 + 2e-6)) << where << " at " << x.t_s;
    }
    // Still air, on the reference from the start: the vehicle flies the reference, so what it
    // realizes is the reference's secrecy (causality on the realized rates may only take away).
    const urp::FlightResult f = urp::fly(s, r.plan);
    const double reference_bits = urp::reference_secrecy(s, r.plan, ref).secrecy_rate_bits_per_hz * s.slot_s;
    // The reference uses up to the whole limit, so the loop's corrections are clipped there: a few
    // centimetres (2.3 cm on seed 4 in Release; 20 cm with the sanitizer build's different plan
    // at 9.8 m/s^2 and 50 m/s), never a real departure.
    EXPECT_LE(f.max_tracking_error_m, 0.5) << where;
    EXPECT_NEAR(f.realized_secrecy_bits_per_hz, reference_bits, 1e-3 * std::max(1.0, std::abs(reference_bits))) << where;
  }
  EXPECT_GE(flown, 5) << "too few seeded scenarios gave a feasible plan to fly";
}
