// The starting plans and closed forms of the paper's two benchmarks (Sec. V-B, Fig. 3): static
// relaying and data ferrying ([WZMA]). The modes that run them are in modes/baselines.h.
//
// Both ignore the scenario's start and end points, as the paper does: they plan and are evaluated
// on a copy of the scenario with free endpoints (`free_endpoints`). Their plans are ordinary plans,
// powers come from the same DC power stage (PlanSearch) as every other mode, and the reported
// evaluation is `evaluate()` on the free-endpoint copy.
//
// Closed forms used to choose the point / the split. With the UAV position fixed over a run of
// slots the channel gains are constant, and in rate variables (x = log2(1 + b p)) the power
// problem is convex: the secrecy rate x - log2(1 + e (2^x - 1) / b) is concave in x when b > e,
// the power budgets are convex in x, and information causality is linear in the rates. Averaging
// any feasible schedule over its active slots therefore stays feasible and does not lower the
// rate, so a uniform schedule is optimal:
// - static relay at q: source and relay each spread their budget over their N-1 active slots, the
//   relay forwards x = min(log2(1 + a s), log2(1 + b s)) per slot (s = N/(N-1) budgets, a, b, e
//   the per-budget SNRs of Alice, Bob and the strongest Eve at q); Rs = (N-1) phi(x);
// - data ferrying with n1 receive slots above Alice and n2 transmit slots above Bob: everything is
//   received before anything is sent, so only the total matters:
//   x = min(log2(1 + b N/n2), n1 log2(1 + a N/n1) / n2); Rs = n2 phi(x).
// Rs = 0 when b <= e (the relay then stays silent).
#pragma once

#include <string>

#include "uav_relay_planner/model/plan.h"
#include "uav_relay_planner/variables/variable_sets.h"
#include "uav_relay_planner/model/scenario.h"

namespace uav_relay_planner {

// The scenario with start and end reset (free): the baselines ignore fixed endpoints.
Scenario free_endpoints(const Scenario& scenario);

// ----- static relay -------------------------------------------------------------------------

// Optimal average secrecy rate [bits/s/Hz] of a UAV hovering at `point` for all N slots, in closed
// form (see above). Cheap (O(K)); used as the search score.
double static_secrecy_rate(const Scenario& scenario, const Vec2& point);

struct StaticPoint {
  Vec2 point{0.0, 0.0};
  double avg_secrecy_rate_bps_hz = 0.0;  // closed form at `point`
  int evaluations = 0;                   // score evaluations spent
};

// Maximises static_secrecy_rate over the plane: a coarse grid over the bounding box of Alice, Bob
// and the eavesdroppers (expanded by max(H, 10 % of its diagonal)), then a local grid refinement
// around the best point, shrinking until the spacing is below 1 mm.
StaticPoint find_static_point(const Scenario& scenario);

// Hover at `point` for all slots, each budget spread evenly (set_equal_power). May break Eve
// causality; the power stage restores feasibility by scaling the relay power.
Plan static_initial_plan(const Scenario& scenario, const Vec2& point);

// ----- data ferrying ------------------------------------------------------------------------

// Hover above Alice receiving (slots [0, receive_slots)), fly straight to Bob at Vmax with nothing
// sent or received (transit_slots slots strictly between the two hover points, i.e. trip_moves - 1
// of them), hover above Bob transmitting (the last transmit_slots slots).
struct FerryTimeline {
  int slots = 0;           // N
  int trip_moves = 0;      // ceil(|bob - alice| / V), or with max_accel_mps2 the moves of the
                           // speed ramp up and down: slot-to-slot moves from Alice to Bob
  int receive_slots = 0;   // n1 >= 1
  int transit_slots = 0;   // max(trip_moves - 1, 0)
  int transmit_slots = 0;  // n2 = N - n1 - transit_slots >= 1
  int first_transmit_slot() const { return receive_slots + transit_slots; }
  bool fits() const { return receive_slots >= 1 && transmit_slots >= 1; }
};

// Moves needed for the trip (ceil(|bob - alice| / V), horizontal distance).
int ferry_trip_moves(const Scenario& scenario);

// Largest number of receive slots that leaves one transmit slot: N - max(moves - 1, 0) - 1
// (< 1 when the horizon is too short for the trip).
int ferry_max_receive_slots(const Scenario& scenario);
FerryTimeline ferry_timeline(const Scenario& scenario, int receive_slots);

// Optimal average secrecy rate of a ferry timeline in closed form (see above); 0 if it does not fit.
double ferry_secrecy_rate(const Scenario& scenario, const FerryTimeline& timeline);

// The split n1 maximising ferry_secrecy_rate (a full scan: the score is O(1) per split).
// Returns a timeline that does not fit when the horizon is too short.
FerryTimeline best_ferry_timeline(const Scenario& scenario);

// Positions of the timeline (transit points evenly spaced, each move <= V) with each budget spread
// evenly over its phase (source over the receive slots, relay over the transmit slots).
Plan ferry_initial_plan(const Scenario& scenario, const FerryTimeline& timeline);
// Source may send only above Alice, the relay only above Bob.
PowerMask ferry_power_mask(const FerryTimeline& timeline);

namespace detail {
// Secrecy rate of one slot in which Bob receives x bits/s/Hz at per-budget SNRs b (Bob) and e
// (strongest Eve): x - log2(1 + (e/b)(2^x - 1)), 0 when b <= e or x <= 0.
double slot_secrecy(double x, double bob_snr, double eve_snr);
}  // namespace detail

}  // namespace uav_relay_planner
