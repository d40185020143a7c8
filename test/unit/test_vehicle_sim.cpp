// The simulated vehicle (flight/vehicle_sim.h): it tracks a flyable plan's reference, wind costs
// tracking, seeds repeat, the realized chains stay causal, and the limits hold.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/flight/reference.h"
#include "uav_relay_planner/flight/vehicle_sim.h"
#include "uav_relay_planner/io/scenario_io.h"
#include "uav_relay_planner/planner.h"

namespace urp = uav_relay_planner;

namespace {

// The paper's scene with a quadrotor's limits (config/quadrotor.yaml's 15 m/s, 4 m/s^2, 120 s).
urp::Scenario quadrotor_scene() {
  urp::Scenario s;
  urp::PlannerOptions o;
  urp::load_scenario_file(std::string(UAV_RELAY_PLANNER_SOURCE_DIR) + "/config/paper.yaml", s, o,
                          {"max_speed_mps=15", "max_accel_mps2=4", "horizon_s=120"});
  return s;
}

// One feasible AO plan, made once for every test (a few outer iterations: fast, and feasibility
// is all the simulator needs).
const urp::Plan& quadrotor_plan() {
  static const urp::Plan plan = [] {
    urp::PlannerOptions o;
    o.max_outer_iterations = 4;
    const urp::SolveResult r = urp::plan_relay(quadrotor_scene(), o, urp::PlanMode::kAlternating);
    EXPECT_TRUE(r.evaluation.feasible) << r.evaluation.violations.worst();
    return r.plan;
  }();
  return plan;
}

urp::FlightOptions windy(std::uint32_t seed) {
  urp::FlightOptions o;
  o.wind.mean_mps = urp::Vec2(5.0, 0.0);
  o.wind.gust_mps = 2.0;
  o.wind.seed = seed;
  return o;
}

bool same_samples(const urp::FlightResult& a, const urp::FlightResult& b) {
  if (a.samples.size() != b.samples.size()) return false;
  for (size_t i = 0; i < a.samples.size(); ++i)
    if (a.samples[i].position_m != b.samples[i].position_m || a.samples[i].velocity_mps != b.samples[i].velocity_mps)
      return false;
  return true;
}

}  // namespace

TEST(VehicleSim, NoWindPerfectStartTracksAndRealizesThePlan) {
  const urp::Scenario s = quadrotor_scene();
  const urp::FlightResult r = urp::fly(s, quadrotor_plan());
  EXPECT_LT(r.max_tracking_error_m, 1e-6);
  EXPECT_GT(r.planned_secrecy_bits_per_hz, 0.0);
  EXPECT_GE(r.realized_ratio, 0.995);
  // Planned as the evaluator sums it, in bits/Hz.
  EXPECT_DOUBLE_EQ(r.planned_secrecy_bits_per_hz, urp::evaluate(s, quadrotor_plan()).secrecy_rate_bits_per_hz * s.slot_s);
  // Samples from 0 to the reference's end, one per step.
  const urp::FlightReference ref(s, quadrotor_plan());
  EXPECT_DOUBLE_EQ(r.samples.front().t_s, 0.0);
  EXPECT_NEAR(r.samples.back().t_s, ref.duration_s(), 1e-9);
  EXPECT_NEAR(r.samples[1].t_s - r.samples[0].t_s, r.step_s, 1e-12);
  EXPECT_EQ(r.realized.rate_relay.size(), static_cast<size_t>(s.slots()));
}

TEST(VehicleSim, OffsetStartConvergesWithMargin) {
  // The plan cruises at the speed limit after accelerating at the acceleration limit, so a
  // vehicle with no margin above them can never catch up a lag; give it some.
  urp::Scenario s = quadrotor_scene();
  s.max_speed_mps = 20.0;
  s.max_accel_mps2 = 6.0;
  urp::FlightOptions o;
  o.start_offset_m = urp::Vec2(5.0, -3.0);
  const urp::FlightResult r = urp::fly(s, quadrotor_plan(), o);
  EXPECT_NEAR(r.samples.front().tracking_error_m, std::hypot(5.0, 3.0), 1e-9);
  // A critically damped 1.5 rad/s loop: well under 1 % of the offset after 10 s.
  const size_t at_10s = static_cast<size_t>(std::lround(10.0 / r.step_s));
  EXPECT_LT(r.samples[at_10s].tracking_error_m, 0.01 * std::hypot(5.0, 3.0));
}

TEST(VehicleSim, WindMakesTheTrackingErrorGrow) {
  const urp::Scenario s = quadrotor_scene();
  const urp::FlightResult calm = urp::fly(s, quadrotor_plan());
  urp::FlightOptions steady;
  steady.wind.mean_mps = urp::Vec2(5.0, 0.0);
  const urp::FlightResult breeze = urp::fly(s, quadrotor_plan(), steady);
  const urp::FlightResult gusty = urp::fly(s, quadrotor_plan(), windy(1));
  EXPECT_GT(breeze.mean_tracking_error_m, 0.1);
  EXPECT_GT(breeze.mean_tracking_error_m, 1e3 * calm.mean_tracking_error_m);
  EXPECT_GT(gusty.max_tracking_error_m, breeze.max_tracking_error_m * 0.5);
  EXPECT_GT(gusty.max_tracking_error_m, 0.5);
}

TEST(VehicleSim, SameSeedSameFlightOtherSeedAnother) {
  const urp::Scenario s = quadrotor_scene();
  urp::FlightOptions a = windy(7), c = windy(8);
  a.wind.position_noise_m = 0.3;
  c.wind.position_noise_m = 0.3;
  const urp::FlightResult r1 = urp::fly(s, quadrotor_plan(), a);
  const urp::FlightResult r2 = urp::fly(s, quadrotor_plan(), a);
  const urp::FlightResult r3 = urp::fly(s, quadrotor_plan(), c);
  EXPECT_TRUE(same_samples(r1, r2));
  EXPECT_EQ(r1.realized_secrecy_bits_per_hz, r2.realized_secrecy_bits_per_hz);
  EXPECT_FALSE(same_samples(r1, r3));
  EXPECT_NE(r1.realized_secrecy_bits_per_hz, r3.realized_secrecy_bits_per_hz);
}

TEST(VehicleSim, RealizedDeliveryNeverExceedsReception) {
  const urp::Scenario s = quadrotor_scene();
  for (std::uint32_t seed : {1u, 2u}) {
    const urp::FlightResult r = urp::fly(s, quadrotor_plan(), windy(seed));
    const urp::RealizedInformation& ri = r.realized;
    double received_before = 0.0, delivered = 0.0;
    std::vector<double> learnt(ri.learnt_eve.size(), 0.0);
    for (size_t n = 0; n < ri.rate_relay.size(); ++n) {
      delivered += ri.delivered_bob[n];
      EXPECT_LE(delivered, received_before + 1e-12) << "slot " << n;
      EXPECT_LE(ri.delivered_bob[n], ri.rate_bob[n] + 1e-15);
      for (size_t k = 0; k < learnt.size(); ++k) {
        learnt[k] += ri.learnt_eve[k][n];
        EXPECT_LE(learnt[k], received_before + 1e-12) << "eve " << k << " slot " << n;
      }
      received_before += ri.rate_relay[n];
    }
    EXPECT_EQ(ri.delivered_bob[0], 0.0);  // a fresh mission's relay is silent in slot 0
  }
}

TEST(VehicleSim, CausalChainsClipAndCarryAResumedState) {
  urp::Scenario s = quadrotor_scene();
  s.horizon_s = 2.0;  // N = 4
  s.slot_s = 0.5;
  // Bob asks for more than the relay ever got; eve for more than it could overhear.
  const std::vector<double> rr{1.0, 1.0, 0.0, 0.0}, rb{5.0, 0.5, 2.0, 2.0};
  const std::vector<std::vector<double>> re{{9.0, 0.2, 9.0, 9.0}};
  const urp::RealizedInformation fresh = urp::causal_information(s, rr, rb, re);
  EXPECT_EQ(fresh.delivered_bob, (std::vector<double>{0.0, 0.5, 1.5, 0.0}));
  EXPECT_EQ(fresh.learnt_eve[0], (std::vector<double>{0.0, 0.2, 1.8, 0.0}));
  EXPECT_DOUBLE_EQ(fresh.delivered_total, 2.0);
  EXPECT_DOUBLE_EQ(fresh.shortfall_total, (2.0 - 1.5) + 2.0);  // slot 0 is silent, not short
  EXPECT_DOUBLE_EQ(fresh.secrecy_rate_sum, (0.5 - 0.2) + (1.5 - 1.8));
  EXPECT_DOUBLE_EQ(fresh.secrecy_bits_per_hz, fresh.secrecy_rate_sum * 0.5);

  // Resumed: the relay carries 3 bits/Hz of buffer (of 4 received; eve has heard 1) and may send at once.
  urp::InitialState st;
  st.relay_buffer_bits_per_hz = 3.0;
  st.relay_received_bits_per_hz = 4.0;
  st.eve_information_bits_per_hz = {1.0};
  s.initial_state = st;
  const urp::RealizedInformation resumed = urp::causal_information(s, rr, rb, re);
  EXPECT_DOUBLE_EQ(resumed.delivered_bob[0], 3.0);
  EXPECT_DOUBLE_EQ(resumed.learnt_eve[0][0], 3.0);  // 4 received, 1 already heard
}

TEST(VehicleSim, SaturationLimitsHold) {
  urp::Scenario s = quadrotor_scene();
  s.max_accel_mps2 = 1.0;  // a vehicle weaker than the plan's 4 m/s^2
  const urp::FlightResult r = urp::fly(s, quadrotor_plan(), windy(3));
  EXPECT_DOUBLE_EQ(r.accel_limit_mps2, 1.0);
  EXPECT_GT(r.worst_demanded_accel_mps2, 1.0);  // the limit was exercised
  EXPECT_LE(r.worst_commanded_accel_mps2, 1.0 + 1e-9);
  for (const urp::FlightSample& f : r.samples) {
    EXPECT_LE(f.commanded_accel_mps2.norm(), 1.0 + 1e-9);
    EXPECT_LE(f.velocity_mps.head<2>().norm(), s.max_speed_mps + 1e-9);
  }
  EXPECT_GT(r.saturated_fraction, 0.0);
  // Without max_accel_mps2 the tracking default applies.
  s.max_accel_mps2.reset();
  EXPECT_DOUBLE_EQ(urp::fly(s, quadrotor_plan()).accel_limit_mps2, urp::TrackingParams{}.default_max_accel_mps2);
}

TEST(VehicleSim, StepApiMatchesTheBatchFlight) {
  // A node's timer at 50 Hz (sub-stepped to 100 Hz inside) flies the same as fly() at 100 Hz.
  const urp::Scenario s = quadrotor_scene();
  const urp::Plan& plan = quadrotor_plan();
  const urp::FlightReference ref(s, plan);
  urp::VehicleSim sim(s, ref);
  urp::RealizedLinks links(s, plan, ref);
  const double dt = 0.02;
  const int steps = static_cast<int>(std::ceil(ref.duration_s() / dt - 1e-9));
  for (int i = 0; i < steps; ++i) {
    const urp::Vec3 p0 = sim.state().position_m;
    const urp::VehicleState& st = sim.step(dt, i * dt);
    links.add(i * dt, p0, (i + 1) * dt, st.position_m);
    EXPECT_NEAR(st.t_s, (i + 1) * dt, 1e-12);
  }
  const urp::FlightResult batch = urp::fly(s, plan);
  EXPECT_LT(sim.state().tracking_error_m, 1e-6);
  EXPECT_NEAR(links.result().secrecy_bits_per_hz, batch.realized_secrecy_bits_per_hz,
              1e-4 * batch.planned_secrecy_bits_per_hz);
  EXPECT_THROW(sim.step(0.0, 1.0), urp::InputError);
  EXPECT_THROW(sim.step(-0.1, 1.0), urp::InputError);
}

TEST(VehicleSim, BadParametersNameTheField) {
  urp::FlightOptions o;
  o.wind.gust_mps = -1.0;
  try {
    urp::fly(quadrotor_scene(), quadrotor_plan(), o);
    FAIL() << "negative gust accepted";
  } catch (const urp::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("wind.gust_mps"), std::string::npos) << e.what();
  }
  urp::TrackingParams t;
  t.bandwidth_radps = 0.0;
  EXPECT_THROW(urp::validate(t), urp::InputError);
  urp::Plan short_plan = quadrotor_plan();
  short_plan.x_m.pop_back();
  EXPECT_THROW(urp::fly(quadrotor_scene(), short_plan), urp::InputError);
}

TEST(VehicleSim, FlownCsvHasTheHeaderAndOneRowPerSample) {
  std::vector<urp::FlightSample> samples(3);
  samples[1].t_s = 0.01;
  samples[2].t_s = 0.02;
  const std::string csv = urp::format_flown_csv(samples);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t_s,x_m,y_m,z_m,vx_mps,vy_mps,tracking_error_m");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
}

TEST(VehicleSim, TheFlightsEnergyIsThePlansInStillAirAndAHeadwindCostsMore) {
  // The propulsion model (model/propulsion.h) at the airspeed: in still air the reference's
  // speeds are the plan's moves blended, so the flown energy is close to the plan's move-by-move
  // energy; flying into a 5 m/s headwind takes more.
  const urp::Scenario s = quadrotor_scene();
  const urp::FlightResult calm = urp::fly(s, quadrotor_plan());
  ASSERT_GT(calm.planned_energy_j, 0.0);
  EXPECT_NEAR(calm.energy_used_j, calm.planned_energy_j, 0.05 * calm.planned_energy_j);
  urp::FlightOptions head;
  head.wind.mean_mps = urp::Vec2(-5.0, 0.0);  // the mission flies +x
  const urp::FlightResult windy_flight = urp::fly(s, quadrotor_plan(), head);
  EXPECT_GT(windy_flight.energy_used_j, calm.energy_used_j)
      << "headwind " << windy_flight.energy_used_j << " J, still air " << calm.energy_used_j << " J";
}
