// Closing the loop (resume.h): a vehicle blown off its plan gets the rest of the mission planned
// from where it really is, with what its relay really holds, and the segment passes the evaluator
// from that state.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/flight/reference.h"
#include "uav_relay_planner/flight/vehicle_sim.h"
#include "uav_relay_planner/io/scenario_io.h"
#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/flight/resume.h"
#include "uav_relay_planner/replan/splice.h"

namespace uav_relay_planner {
namespace {

// The quadrotor profile on the paper's scene at 1 s slots (N = 120, quick).
Scenario quadrotor(PlannerOptions& options) {
  Scenario s;
  load_scenario_file(std::string(UAV_RELAY_PLANNER_SOURCE_DIR) + "/config/quadrotor.yaml", s, options, {"slot_s=1"});
  options.max_outer_iterations = 6;
  return s;
}

// A vehicle flying `plan`'s reference in wind from t = 0 to t_s, with the realized information.
struct Flown {
  VehicleState state;
  RealizedInformation realized;
};
Flown fly_until(const Scenario& s, const Plan& plan, const FlightReference& ref, const WindParams& wind, double t_s,
                double push_at_s = -1.0, const Vec2& push_m = Vec2::Zero()) {
  VehicleSim sim(s, ref, TrackingParams{}, wind);
  RealizedLinks links(s, plan, ref);
  const double h = 0.01;
  for (double t = 0.0; t < t_s - 1e-9; t += h) {
    const Vec3 p0 = sim.state().position_m;
    const double dt = std::min(h, t_s - t);
    sim.step(dt, t);
    if (push_at_s >= t && push_at_s < t + dt) {  // a hard gust: thrown sideways, velocity kept
      const VehicleState v = sim.state();
      sim.reset(t + dt, v.position_m + Vec3(push_m.x(), push_m.y(), 0.0), v.velocity_mps);
    }
    links.add(t, p0, t + dt, sim.state().position_m);
  }
  return {sim.state(), links.result()};
}

// A vehicle exactly on `ref` at t_s, as the predictor sees it: the fix for the segment after
// the `kept` slots.
VehicleFix fix_on_reference(const Scenario& s, const Plan& plan, const FlightReference& ref, int kept, double t_s) {
  return predict_fix(s, plan, ref, kept, t_s, ref.position(t_s).head<2>(), ref.velocity(t_s).head<2>(),
                     planned_information_at(s, plan, ref, t_s));
}

// The plan flown to 45 s in a 6 m/s wind from the north, thrown 150 m south at 30 s. Claims: the
// segment starts where the vehicle is at the splice, covers the rest of the mission's slots, carries the
// realized information (the plan's, shifted by what the flight gained or lost), and passes the
// evaluator from that state, with a reference that starts at the vehicle.
TEST(Resume, AVehicleThrownOffItsPlanGetsASegmentFromWhereItIs) {
  PlannerOptions options;
  const Scenario s = quadrotor(options);
  const SolveResult old = plan_relay(s, options, PlanMode::kAlternating);
  ASSERT_TRUE(old.success()) << old.message;
  const FlightReference ref(s, old.plan);
  WindParams wind;
  wind.mean_mps = Vec2(0.0, -6.0);  // from the north, away from every node
  const double now_s = 40.0;
  const int kept = slots_over_at(s, ref, now_s + 5.0);
  const double start_s = segment_start_s(ref, kept);
  ASSERT_GE(start_s, now_s + 5.0 - 1e-9);
  ASSERT_LT(start_s, now_s + 5.0 + s.slot_s);

  // The fix at the segment start itself (the simulator can fly there; a planner predicts it).
  const Flown at_start = fly_until(s, old.plan, ref, wind, start_s, 30.0, Vec2(0.0, -150.0));
  VehicleFix fix;
  fix.position_m = at_start.state.position_m.head<2>();
  fix.velocity_mps = at_start.state.velocity_mps.head<2>();
  fix.realized = information_so_far(at_start.realized);
  fix.planned = planned_information_at(s, old.plan, ref, start_s);
  const double off_m = (fix.position_m - ref.position(start_s).head<2>()).norm();
  ASSERT_GT(off_m, 20.0) << "the push should leave the vehicle well off its plan";
  // Thrown back and slowed by the climb back to its track, it is 60-70 m behind its plan: nearer
  // Alice, it has received more than planned (and will reach Bob later).
  const double received_shift = fix.realized->received - fix.planned->received;
  EXPECT_GT(std::abs(received_shift), 0.1) << "the flight should change what the relay received";

  const ResumeResult r = resume_from_vehicle(s, old.plan, kept, fix, options, PlanMode::kAlternating);
  ASSERT_TRUE(r.plan.success()) << r.plan.message;
  EXPECT_EQ(r.segment.slots(), s.slots() - kept - 1);
  EXPECT_EQ(r.kept_slots, kept + 1);
  EXPECT_TRUE(r.segment.start && (*r.segment.start - fix.start_m(s.slot_s)).norm() < 1e-12);
  const Evaluation ev = evaluate(r.segment, r.plan.plan);
  EXPECT_TRUE(ev.feasible) << "worst: " << ev.violations.worst();
  EXPECT_LE((r.plan.plan.position(0) - fix.start_m(s.slot_s)).norm(), s.step_m() * (1.0 + 1e-6))
      << "the segment's first move starts at the vehicle";
  const InitialState& carried = *r.segment.initial_state;
  const InitialState planned = state_after(s, old.plan, kept);
  EXPECT_NEAR(carried.relay_received_bits_per_hz, planned.relay_received_bits_per_hz + received_shift, 1e-9)
      << "the segment carries what the relay really received, not the plan's";
  for (size_t k = 0; k < s.eves.size(); ++k)
    EXPECT_NEAR(carried.eve_information_bits_per_hz[k],
                planned.eve_information_bits_per_hz[k] + fix.realized->eve[k] - fix.planned->eve[k], 1e-9)
        << "eve " << k;
  EXPECT_NEAR(carried.elapsed_s, (kept + 1) * s.slot_s, 1e-9);
  EXPECT_NEAR(r.segment.mission_slots(), s.slots(), 1e-9) << "the segment ends when the mission does";
  EXPECT_GT(ev.secrecy_rate_bits_per_hz, 0.0);
  // Its flight reference starts at the vehicle, at the vehicle's velocity.
  const FlightReference seg_ref(r.segment, r.plan.plan);
  EXPECT_LT((seg_ref.position(0.0).head<2>() - fix.position_m).norm(), 1e-9);
  EXPECT_LT((seg_ref.velocity(0.0).head<2>() - fix.velocity_mps).norm(), 1e-6);
  EXPECT_LE(seg_ref.worst_accel_mps2(), *s.max_accel_mps2 * (1.0 + 1e-6));
}

// The predictor: with no tracking error the fix is the reference itself and the information is
// the plan's; a steady offset carries to the splice unchanged, a growing one grows on.
TEST(Resume, ThePredictedFixKeepsTheTrackingOffset) {
  PlannerOptions options;
  const Scenario s = quadrotor(options);
  const SolveResult old = plan_relay(s, options, PlanMode::kAlternating);
  ASSERT_TRUE(old.success()) << old.message;
  const FlightReference ref(s, old.plan);
  const int kept = slots_over_at(s, ref, 50.0);
  const InformationSoFar planned_now = planned_information_at(s, old.plan, ref, 47.0);
  const Vec2 offset(3.0, -4.0);
  const VehicleFix fix = predict_fix(s, old.plan, ref, kept, 47.0, ref.position(47.0).head<2>() + offset,
                                     ref.velocity(47.0).head<2>(), planned_now);
  const double at_s = segment_start_s(ref, kept);
  EXPECT_LT((fix.position_m - ref.position(at_s).head<2>() - offset).norm(), 1e-9);
  EXPECT_LT((fix.velocity_mps - ref.velocity(at_s).head<2>()).norm(), 1e-9);
  const Vec2 lag(-1.0, 0.5);  // falling behind at 1.1 m/s
  const VehicleFix drifting = predict_fix(s, old.plan, ref, kept, 47.0, ref.position(47.0).head<2>() + offset,
                                          ref.velocity(47.0).head<2>() + lag, planned_now);
  EXPECT_LT((drifting.position_m - ref.position(at_s).head<2>() - offset - lag * (at_s - 47.0)).norm(), 1e-9);
  const InitialState carried = carried_state(s, old.plan, kept, fix);
  const InitialState planned = state_after(s, old.plan, kept);
  EXPECT_NEAR(carried.relay_received_bits_per_hz, planned.relay_received_bits_per_hz, 1e-9)
      << "realized = planned now carries the plan's information";
  EXPECT_NEAR(carried.relay_buffer_bits_per_hz, planned.relay_buffer_bits_per_hz, 1e-9);
  EXPECT_NEAR(carried.elapsed_s, planned.elapsed_s + s.slot_s, 1e-9);
}

// A segment is a mission of its own: replanning it (splice.h) counts its carried state on.
TEST(Resume, ReplanningASegmentCountsItsCarriedState) {
  PlannerOptions options;
  const Scenario s = quadrotor(options);
  const SolveResult old = plan_relay(s, options, PlanMode::kAlternating);
  ASSERT_TRUE(old.success()) << old.message;
  const FlightReference ref(s, old.plan);
  const int kept = slots_over_at(s, ref, 30.0);
  const VehicleFix fix = fix_on_reference(s, old.plan, ref, kept, 30.0);
  const ResumeResult r = resume_from_vehicle(s, old.plan, kept, fix, options, PlanMode::kAlternating);
  ASSERT_TRUE(r.plan.success()) << r.plan.message;
  const InitialState& base = *r.segment.initial_state;
  const InitialState after = state_after(r.segment, r.plan.plan, 10);
  EXPECT_NEAR(after.elapsed_s, base.elapsed_s + 10 * s.slot_s, 1e-9);
  EXPECT_GT(after.relay_received_bits_per_hz, base.relay_received_bits_per_hz);
  EXPECT_NEAR(after.source_energy_j - base.source_energy_j,
              [&] {
                double e = 0.0;
                for (int n = 0; n < 10; ++n) e += r.plan.plan.source_power_w[n] * s.slot_s;
                return e;
              }(),
              1e-12);
  double moves_j = 0.0;  // the segment's first 10 moves, from its fixed start
  for (int k = 0; k < 10; ++k) moves_j += evaluate(r.segment, r.plan.plan).move_power_w[k] * s.slot_s;
  EXPECT_NEAR(after.propulsion_energy_j - base.propulsion_energy_j, moves_j, 1e-6);
  const ReplanResult again = replan(r.segment, r.plan.plan, 10, options, PlanMode::kAlternating);
  EXPECT_TRUE(again.mission.success()) << again.mission.message;
}

// A battery budget is per mission: the segment gets what the flown part left of it.
TEST(Resume, ASegmentKeepsTheMissionWithinItsBatteryBudget) {
  PlannerOptions options;
  Scenario s = quadrotor(options);
  const SolveResult free_run = plan_relay(s, options, PlanMode::kAlternating);
  ASSERT_TRUE(free_run.success()) << free_run.message;
  s.max_energy_j = 0.99 * free_run.evaluation.propulsion_energy_j;
  const SolveResult old = plan_relay(s, options, PlanMode::kAlternating);
  ASSERT_TRUE(old.success()) << old.message;
  const FlightReference ref(s, old.plan);
  const int kept = slots_over_at(s, ref, 40.0);
  const VehicleFix fix = predict_fix(s, old.plan, ref, kept, 40.0, ref.position(40.0).head<2>() + Vec2(0.0, -30.0),
                                     ref.velocity(40.0).head<2>(), planned_information_at(s, old.plan, ref, 40.0));
  const ResumeResult r = resume_from_vehicle(s, old.plan, kept, fix, options, PlanMode::kAlternating);
  ASSERT_TRUE(r.plan.success()) << r.plan.message;
  const double used_j = r.segment.initial_state->propulsion_energy_j;
  EXPECT_GT(used_j, 0.0);
  EXPECT_NEAR(r.segment.usable_energy_j(), *s.max_energy_j - used_j, 1e-9);
  EXPECT_LE(used_j + r.plan.evaluation.propulsion_energy_j, *s.max_energy_j * (1.0 + 1e-6))
      << "flown " << used_j << " J + the segment's " << r.plan.evaluation.propulsion_energy_j << " J";
}

TEST(Resume, ASplicePastTheLastSegmentSlotsIsRefusedNamingTheField) {
  PlannerOptions options;
  const Scenario s = quadrotor(options);
  const SolveResult old = plan_relay(s, options, PlanMode::kAlternating);
  ASSERT_TRUE(old.success()) << old.message;
  const FlightReference ref(s, old.plan);
  try {
    slots_over_at(s, ref, ref.duration_s(), "replan splice");
    FAIL() << "a splice at the end of the mission leaves no segment";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("replan splice"), std::string::npos) << e.what();
  }
}

// Issue 20 (leftover): an impossible vehicle state is reported as what it is made of (here the
// vehicle's velocity), with the carried key only in brackets: a closed-loop user never wrote an
// initial_state.
TEST(Resume, AnImpossibleVehicleStateIsNamedForTheVehicleNotForAKey) {
  PlannerOptions options;
  const Scenario s = quadrotor(options);
  const SolveResult old = plan_relay(s, options, PlanMode::kAlternating);
  ASSERT_TRUE(old.success()) << old.message;
  const FlightReference ref(s, old.plan);
  const int kept = slots_over_at(s, ref, 30.0);
  VehicleFix fix = fix_on_reference(s, old.plan, ref, kept, 30.0);
  fix.velocity_mps = Vec2(4.0 * s.max_speed_mps, 0.0);  // faster than the vehicle can fly
  try {
    segment_scenario(s, old.plan, kept, fix);
    ADD_FAILURE() << "a vehicle at four times its top speed was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "the vehicle's state at the splice") << e.what();
    EXPECT_EQ(e.rule().rfind("the vehicle's velocity: speed", 0), 0u) << e.what();
    EXPECT_NE(e.rule().find("(carried state initial_state.velocity_mps)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace uav_relay_planner
