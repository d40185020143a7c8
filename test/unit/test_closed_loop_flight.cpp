// The closed loop in the core (flight/closed_loop.h): the rules of planner_node's loop, flown by
// the simulated vehicle without ROS.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "uav_relay_planner/flight/closed_loop.h"
#include "uav_relay_planner/flight/resume.h"
#include "uav_relay_planner/io/scenario_io.h"
#include "uav_relay_planner/planner.h"

namespace uav_relay_planner {
namespace {

Scenario quadrotor(PlannerOptions& options, const std::vector<std::string>& overrides = {"slot_s=1"}) {
  Scenario s;
  load_scenario_file(std::string(UAV_RELAY_PLANNER_SOURCE_DIR) + "/config/quadrotor.yaml", s, options, overrides);
  options.max_outer_iterations = 6;
  return s;
}

// With the loop open (both thresholds 0) it is fly(), sample for sample.
TEST(ClosedLoopFlight, OpenIsFly) {
  PlannerOptions options;
  const Scenario s = quadrotor(options);
  const SolveResult r = plan_relay(s, options, PlanMode::kAlternating);
  ASSERT_TRUE(r.success()) << r.message;
  FlightOptions fo;
  fo.wind.mean_mps = Vec2(3.0, -4.0);
  fo.wind.gust_mps = 1.5;
  fo.wind.seed = 7;
  ClosedLoopOptions open;
  open.tracking_error_m = 0.0;
  open.shortfall_bits_per_hz = 0.0;
  const ClosedLoopFlight loop = fly_closed_loop(s, r.plan, fo, open);
  const FlightResult plain = fly(s, r.plan, fo);
  EXPECT_TRUE(loop.events.empty());
  ASSERT_EQ(loop.flight.samples.size(), plain.samples.size());
  EXPECT_LT((loop.flight.samples.back().position_m - plain.samples.back().position_m).norm(), 1e-9);
  EXPECT_NEAR(loop.flight.realized_secrecy_bits_per_hz, plain.realized_secrecy_bits_per_hz, 1e-9);
  EXPECT_NEAR(loop.flight.energy_used_j, plain.energy_used_j, 1e-6);
  EXPECT_NEAR(loop.flight.max_tracking_error_m, plain.max_tracking_error_m, 1e-12);
}

void print_events(const ClosedLoopFlight& f) {
  for (const ClosedLoopEvent& e : f.events)
    std::printf("[ closed loop ] t %.1f s: %s -> %s at %.1f s (slot %d; segment %.3f vs keeping %.3f bits/Hz)\n", e.t_s,
                e.reason.c_str(), e.published ? "segment" : "kept", e.segment_start_s, e.first_slot,
                e.segment_secrecy_bits_per_hz, e.keep_secrecy_bits_per_hz);
}

// An upset: 40 s into the mission the vehicle is thrown 150 m south (a gust front, an avoidance
// manoeuvre), in a light wind. The plan cruises at the speed limit, so the open loop cannot catch
// up and flies the rest of the mission far from its plan. Claims: the loop plans a segment from
// where the vehicle is and flies it; the vehicle then stays near what it flies; and it realizes
// more secrecy than the open loop, by the planner's own rating of the two (segment vs keeping).
TEST(ClosedLoopFlight, AfterAnUpsetTheSegmentRealizesMoreThanTheOpenLoop) {
  PlannerOptions options;
  const Scenario s = quadrotor(options);
  const SolveResult r = plan_relay(s, options, PlanMode::kAlternating);
  ASSERT_TRUE(r.success()) << r.message;
  FlightOptions fo;
  fo.wind.mean_mps = Vec2(3.0, -3.0);
  fo.wind.gust_mps = 1.0;
  fo.wind.seed = 2;
  fo.upset_at_s = 40.0;
  fo.upset_m = Vec2(0.0, -150.0);
  ClosedLoopOptions loop;
  loop.planner = options;
  const FlightResult open = fly(s, r.plan, fo);
  const ClosedLoopFlight closed = fly_closed_loop(s, r.plan, fo, loop);
  print_events(closed);
  std::printf("[ closed loop ] upset: open realizes %.3f of %.3f bits/Hz (%.4f, mean error %.1f m); closed %.3f "
              "(%.4f, mean error %.1f m), %d segment(s)\n",
              open.realized_secrecy_bits_per_hz, open.planned_secrecy_bits_per_hz, open.realized_ratio,
              open.mean_tracking_error_m, closed.flight.realized_secrecy_bits_per_hz, closed.flight.realized_ratio,
              closed.flight.mean_tracking_error_m, closed.segments_flown);
  ASSERT_EQ(closed.segments_flown, 1);
  ASSERT_FALSE(closed.events.empty());
  EXPECT_GT(closed.events[0].segment_secrecy_bits_per_hz, closed.events[0].keep_secrecy_bits_per_hz);
  EXPECT_LT(closed.flight.mean_tracking_error_m, 0.5 * open.mean_tracking_error_m);
  EXPECT_GT(closed.flight.realized_secrecy_bits_per_hz, open.realized_secrecy_bits_per_hz * 1.05)
      << "the segment should win back most of what the upset costs the open loop";
}

// A strong steady wind (9 m/s from the north, gusts 2 m/s) makes the vehicle lag in turns by
// 10-40 m, and it catches up when the plan slows. Whether a segment from the lagging vehicle beats
// keeping the plan is close; claims: every trigger is decided by the planner's rating of the two
// (a segment is flown exactly when it promises kMinSegmentGain more), and with none flown the
// flight is fly()'s.
TEST(ClosedLoopFlight, ALagIsDecidedByThePlannersRating) {
  PlannerOptions options;
  const Scenario s = quadrotor(options);
  const SolveResult r = plan_relay(s, options, PlanMode::kAlternating);
  ASSERT_TRUE(r.success()) << r.message;
  FlightOptions fo;
  fo.wind.mean_mps = Vec2(0.0, -9.0);
  fo.wind.gust_mps = 2.0;
  fo.wind.seed = 2;
  ClosedLoopOptions loop;
  loop.tracking_error_m = 10.0;
  loop.holdoff_s = 10.0;
  loop.planner = options;
  const FlightResult open = fly(s, r.plan, fo);
  const ClosedLoopFlight closed = fly_closed_loop(s, r.plan, fo, loop);
  print_events(closed);
  ASSERT_GT(open.max_tracking_error_m, loop.tracking_error_m) << "the wind should push the vehicle off its plan";
  EXPECT_FALSE(closed.events.empty());
  for (const ClosedLoopEvent& e : closed.events) {
    const bool better = e.segment_secrecy_bits_per_hz >
                        e.keep_secrecy_bits_per_hz + kMinSegmentGain * std::abs(e.keep_secrecy_bits_per_hz);
    EXPECT_EQ(e.published, better) << "t " << e.t_s << ": " << e.message;
  }
  std::printf("[ closed loop ] lag: open realizes %.3f bits/Hz (%.4f), closed %.3f (%.4f), %d segment(s)\n",
              open.realized_secrecy_bits_per_hz, open.realized_ratio, closed.flight.realized_secrecy_bits_per_hz,
              closed.flight.realized_ratio, closed.segments_flown);
  if (closed.segments_flown == 0) {
    EXPECT_NEAR(closed.flight.realized_secrecy_bits_per_hz, open.realized_secrecy_bits_per_hz, 1e-9);
  }
}

TEST(ClosedLoopFlight, BadOptionsNameTheField) {
  ClosedLoopOptions o;
  o.lead_time_s = -1.0;
  try {
    validate(o);
    FAIL() << "a negative lead time must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("closed_loop.lead_time_s"), std::string::npos) << e.what();
  }
  o = ClosedLoopOptions();
  o.mode = PlanMode::kStatic;
  EXPECT_THROW(validate(o), InputError);
}

}  // namespace
}  // namespace uav_relay_planner
