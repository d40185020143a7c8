// Running an improving strategy (a SearchRunner: AO, one stage, joint) from its usual starting
// plans: the straight line and the multi-start shapes, or OMPL's obstacle-free paths when the
// scenario has no-fly zones or a flight area; the best feasible result is kept. The facade
// (plan_relay) and the portfolio of mode best (best_plan.h) both run strategies through here.
#pragma once

#include "uav_relay_planner/model/planner_options.h"
#include "uav_relay_planner/model/scenario.h"
#include "uav_relay_planner/modes/strategies.h"
#include "uav_relay_planner/search/run_context.h"
#include "uav_relay_planner/solve_result.h"

namespace uav_relay_planner {

// The scenario and options are validated by the caller. With no starting plan (no obstacle-free
// path) the result has no plan, status kInfeasible (or kCancelled / kTimeLimit when the clock
// stopped path planning) and the reason as its message. Every start is a part of `run`.
SolveResult plan_from_starts(const Scenario& scenario, const PlannerOptions& options, SearchRunner improve,
                             const RunContext& run);

// `improve` from `initial` alone, as a part of `run` (InputError for a plan of the wrong shape or
// with a non-finite value: PlanSearch::start).
SolveResult improve_plan(const Scenario& scenario, const PlannerOptions& options, SearchRunner improve,
                         const Plan& initial, const RunContext& run);

}  // namespace uav_relay_planner
