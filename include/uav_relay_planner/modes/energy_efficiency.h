// Objective secrecy_energy_efficiency (model/objective.h): the most secret bits per Hz per joule of
// propulsion energy, q(x) = S(x) / E(x), S = avg_guaranteed_secrecy_rate_bps_hz * horizon_s
// [bits/Hz], E = propulsion_energy_j [J] (Evaluation::guaranteed_secrecy_bits_per_hz_per_joule).
//
// Dinkelbach's method, with the package's own steps inside. From a feasible plan x_0, q_0 = q(x_0);
// step k maximises F_k(x) = S(x) - q_k E(x) by the mode's search (AO for ao, joint and best; one
// stage for trajectory and power) with the energy priced (PlanSearch::set_energy_price): the power
// step is unchanged (E does not depend on the powers) and the trajectory SCP's objective gets
// -q_k times the convex upper bound of E that the battery budget uses (families/energy_bound.h),
// exact at the current plan. Every bound is global and exact at the current plan, so each accepted
// SCP/DC step raises the true F_k, and F_k(x_k) = 0; the search keeps a candidate only if the
// evaluator finds it feasible and F_k not lower. Hence F_k(x_{k+1}) >= 0, i.e. q(x_{k+1}) >= q_k:
// bits/J never decreases and every iterate is feasible (the same evaluator judges every plan).
// Stops when F_k(x_{k+1}) <= relative_tolerance * S(x_{k+1}) (Dinkelbach's optimality test:
// max F_q = 0 at the best ratio), after max_outer_iterations steps, or on the time limit.
//
// Why Dinkelbach and not a ratio in the SCP: S - q E keeps each step's subproblem the existing
// convex one plus convex energy terms, so the monotone-by-construction argument carries over
// unchanged; a ratio objective would be neither concave nor exact at the current plan.
//
// Starts: the mode's best-rate plan and, in mode best with both endpoints free, the static
// relay's hover plan (every hover plan costs the same (N-1) slot_s P(0) J, so the best-rate
// hover point is the best hover plan per joule too); the best bits/J is kept, so the result is
// never below either. Modes: static is one hover plan, the best of all hover plans per joule for
// the reason above, so its plan stands; ferry is refused (InputError naming objective): its route
// and speeds are the baseline's definition, not something to optimise. Rotary wing only.
#pragma once

#include <vector>

#include "uav_relay_planner/model/planner_options.h"
#include "uav_relay_planner/model/scenario.h"
#include "uav_relay_planner/modes/mode_table.h"
#include "uav_relay_planner/modes/strategies.h"
#include "uav_relay_planner/search/run_context.h"
#include "uav_relay_planner/solve_result.h"

namespace uav_relay_planner {

// One Dinkelbach iterate (row 0 = the start).
struct DinkelbachStep {
  double price = 0.0;                  // q_k the step maximised S - q_k E with [bits/Hz per J]
  double bits_per_hz_per_joule = 0.0;  // q(x) of the iterate, evaluated
  double gain_bits_per_hz = 0.0;       // F_k(x_{k+1}) = S - q_k E at the iterate [bits/Hz], >= 0
  bool feasible = false;
  Plan plan;
};

struct DinkelbachResult {
  SolveResult result;                  // the last iterate (the best: q never decreases)
  std::vector<DinkelbachStep> steps;
};

// Dinkelbach from `start` with `runner` as each step's search. A start the evaluator finds
// infeasible is returned as it is (no step: nothing to be monotone from).
DinkelbachResult maximise_energy_efficiency(const Scenario& scenario, const PlannerOptions& options,
                                            SearchRunner runner, const Plan& start,
                                            const ProgressCallback& progress = {});
// The same as a part of `run` (its clock and cancellation stop the steps).
DinkelbachResult maximise_energy_efficiency(const Scenario& scenario, const PlannerOptions& options,
                                            SearchRunner runner, const Plan& start, const RunContext& run);

// Throws InputError naming objective when `mode` cannot honour it (ferry, see above).
void validate_objective_mode(Objective objective, PlanMode mode);

// The secrecy_energy_efficiency result of `mode` given its best-rate result `rate` on `scenario`
// (the mode's own, scenario_for_mode()): Dinkelbach from it (and the hover plan, see above), the
// best bits/J kept; the message says what each start gave. Throws InputError for mode ferry.
// `run` is the planning run that computed `rate`: its clock covers both.
SolveResult plan_energy_efficient(const Scenario& scenario, const PlannerOptions& options, PlanMode mode,
                                  const SolveResult& rate, const RunContext& run);

}  // namespace uav_relay_planner
