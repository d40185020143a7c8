// Closing the loop: the rest of a mission planned again from where the vehicle actually is.
//
// splice.h replans from the *plan's* state at the splice, so the new plan joins the old one with
// no jump and the whole mission is one plan. When the vehicle has drifted off its plan (wind, a
// tracking error of tens of metres) or its relay holds less than planned (a buffer shortfall),
// that state is wrong: the rest must start from the vehicle's position, velocity and information.
// Such a plan cannot be joined to the kept slots without a jump, so it is a mission *segment* of
// its own: a scenario whose fixed start is the vehicle at the splice, whose InitialState carries
// what was flown (elapsed time, spent energy, the information the relay and each eve actually
// hold), and whose horizon is what is left of the mission. The evaluator checks the segment whole
// from that state (mobility from the vehicle's position and velocity, both causality chains from
// the carried information, the mission's average budgets), so it is as checked as any plan.
//
// The slot clock: with the flight reference's windows (flight/reference.h), mission slots
// 0 .. kept-1 are over at the splice; the segment's first move (from the fix to its slot 0) takes
// mission slot `kept`'s window, which sends nothing, and its slots are the mission's kept+1 .. N-1,
// so it ends when the mission would. ROS-free.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "uav_relay_planner/flight/reference.h"
#include "uav_relay_planner/flight/vehicle_sim.h"
#include "uav_relay_planner/model/plan.h"
#include "uav_relay_planner/model/scenario.h"
#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/solve_result.h"

namespace uav_relay_planner {

// Information accumulated along a flight up to some time, in the core's rate-sum unit (sums of
// per-slot rates; times slot_s for bits/Hz).
struct InformationSoFar {
  double received = 0.0;       // Alice -> relay
  double delivered = 0.0;      // relay -> Bob, what the relay could forward
  std::vector<double> eve;     // per eve, what she overheard (nominal position)
};

// What the plan expects by mission time t_s on `reference`'s clock: the information a vehicle
// exactly on the reference realizes (RealizedLinks along the curve, 20 steps a slot), so the
// difference to a real flight is what its tracking cost.
InformationSoFar planned_information_at(const Scenario& mission, const Plan& plan, const FlightReference& reference,
                                        double t_s);

// What a flight realized so far (RealizedLinks::result()), in that unit.
InformationSoFar information_so_far(const RealizedInformation& realized);

// The vehicle at the splice: where it is and what its relay holds.
struct VehicleFix {
  Vec2 position_m = Vec2::Zero();    // horizontal position at the segment's start [m]
  Vec2 velocity_mps = Vec2::Zero();  // ground velocity there [m/s]
  // The segment's fixed start, position + velocity * slot_s / 2: a reference leaving a start at
  // velocity v is there half a slot later (flight/reference.h), so the segment's reference is at
  // position_m with velocity_mps at its t = 0, where the vehicle is.
  Vec2 start_m(double slot_s) const { return position_m + 0.5 * slot_s * velocity_mps; }
  // The information the relay and the eves really got so far, and what the plan expected by the
  // same time (both at one instant, e.g. from relay_sim's RelayState); their differences are
  // carried to the splice. Empty = as planned.
  std::optional<InformationSoFar> realized, planned;
};

// The segment starts at the first window boundary at or after flight-clock time splice_s (the
// reference's windows, 1e-9 of a slot tolerance); returns `kept`, the mission slots over there.
// Throws InputError naming `field` unless at least one slot is over and at least two remain for
// the segment (N - kept - 1 >= 2).
int slots_over_at(const Scenario& mission, const FlightReference& reference, double splice_s,
                  const std::string& field = "splice_s");
// Flight-clock time at which mission slot `kept`'s window begins: the segment's t = 0.
double segment_start_s(const FlightReference& reference, int kept);

// The carried state at the splice: the plan's (state_after(mission, plan, kept)), shifted by the
// realized - planned differences of `fix` (a relay that received less than planned carries less;
// an eve that heard more carries more), elapsed = (kept + 1) slots (the fix's move included, which
// spends no power), velocity = fix.velocity_mps.
InitialState carried_state(const Scenario& mission, const Plan& plan, int kept, const VehicleFix& fix);

// The fix at the segment's start (flight-clock time segment_start_s(reference, kept)) from the
// vehicle's state now (t_now_s <= that start): the tracking error e = p - p_ref and its rate
// e' = v - v_ref extrapolated to first order over the lead (p = p_ref(start) + e + e' lead,
// v = v_ref(start) + e', clipped to max_speed_mps): a vehicle falling behind in a turn keeps
// falling behind for a while, one pushed aside keeps its offset. Short leads predict best. The
// realized information is the one now; the planned one is taken at the same instant.
VehicleFix predict_fix(const Scenario& mission, const Plan& plan, const FlightReference& reference, int kept,
                       double t_now_s, const Vec2& position_now_m, const Vec2& velocity_now_mps,
                       const InformationSoFar& realized_now);

// The segment as a scenario: start = fix.start_m(slot_s), horizon (N - kept - 1) slots, the carried
// state, no climb; every other field the mission's. Throws InputError when the fix is off the map
// (not finite, in a no-fly zone, cannot reach the end in time).
Scenario segment_scenario(const Scenario& mission, const Plan& plan, int kept, const VehicleFix& fix);

// Least relative gain over keeping the old plan for which a segment is flown: its first window
// sends nothing and its start is a prediction, so a segment promising about as much is not worth
// the switch (in a 9 m/s wind the lagging quadrotor's segments promised 0.1-0.2 % more and
// realized 0.7 % less than keeping: scripts/closed_loop_table).
constexpr double kMinSegmentGain = 0.01;

struct ResumeResult {
  Scenario segment;        // the scenario it was planned and evaluated on
  SolveResult plan;        // the segment's plan (slots kept+1 .. N-1 of the mission)
  int kept_slots = 0;      // mission slots flown (or given up) before the segment's first slot: kept + 1
  std::string chosen;      // "warm" (from the old plan's remaining slots) or "fresh"
  // Keeping the old plan instead: its slots kept .. N-1 (slot kept, which the segment's first
  // move spends silent, included) flown with the vehicle's offset at the fix (fix - the old
  // reference there), which shrinks each slot by the room the plan's speed leaves under
  // max_speed_mps (a vehicle catching up); guaranteed secrecy on the mission's nodes [bits/Hz].
  // A local solve from an off-plan state can land below it, so a segment is flown only when it
  // promises more (worth_switching).
  double keep_secrecy_bits_per_hz = 0.0;
  double segment_secrecy_bits_per_hz = 0.0;  // the segment's guaranteed secrecy [bits/Hz]
  // A feasible segment promising kMinSegmentGain more than keeping the old plan.
  bool worth_switching() const {
    return plan.success() &&
           segment_secrecy_bits_per_hz > keep_secrecy_bits_per_hz + kMinSegmentGain * std::abs(keep_secrecy_bits_per_hz);
  }
};

// Plans the segment: `mode` warm-started from the old plan's slots kept+1 .. N-1 and fresh
// (plan_relay), the feasible one with the higher guaranteed secrecy rate returned, and rates
// keeping the old plan (keep_secrecy_bits_per_hz). Modes that
// ignore the start (static, ferry) are refused, as in replan().
ResumeResult resume_from_vehicle(const Scenario& mission, const Plan& old_plan, int kept, const VehicleFix& fix,
                                 const PlannerOptions& options, PlanMode mode, const ProgressCallback& progress = {});

}  // namespace uav_relay_planner
