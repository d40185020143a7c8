// The paper's two benchmarks as modes (Sec. V-B, Fig. 3): static relaying and data ferrying.
// Their starting plans and closed forms live in starts/baseline_plans.h; here each one runs the
// DC power stage (PlanSearch) on the free-endpoint copy of the scenario.
#pragma once

#include "uav_relay_planner/model/planner_options.h"
#include "uav_relay_planner/model/scenario.h"
#include "uav_relay_planner/search/run_context.h"
#include "uav_relay_planner/solve_result.h"

namespace uav_relay_planner {

// Finds the point, then runs the DC power stage there. SolveResult.message starts with
// "static point (x, y) m". Validates the scenario and options (InputError).
SolveResult plan_static(const Scenario& scenario, const PlannerOptions& options,
                        const ProgressCallback& progress = {});
// The same as a part of `run` (a portfolio member, a mode of plan_relay()).
SolveResult plan_static(const Scenario& scenario, const PlannerOptions& options, const RunContext& run);

// Chooses the split, then runs the DC power stage with the ferry mask. A horizon too short for the
// trip gives a zero-power plan (rate 0, feasible, status converged) whose message starts with
// "horizon too short for data ferrying: trip needs X s". Validates the inputs (InputError).
SolveResult plan_ferry(const Scenario& scenario, const PlannerOptions& options,
                       const ProgressCallback& progress = {});
SolveResult plan_ferry(const Scenario& scenario, const PlannerOptions& options, const RunContext& run);

}  // namespace uav_relay_planner
