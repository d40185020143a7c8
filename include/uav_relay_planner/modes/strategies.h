// The strategies that improve a starting plan, each a SearchRunner of the mode table.
#pragma once

#include "uav_relay_planner/model/planner_options.h"
#include "uav_relay_planner/search/plan_search.h"
#include "uav_relay_planner/solve_result.h"

namespace uav_relay_planner {

// Improves a starting plan already recorded in `search` (PlanSearch::start).
using SearchRunner = SolveResult (*)(PlanSearch& search, const PlannerOptions& options);

// Paper Algorithm 1: a power (DC) step with the trajectory fixed, then a trajectory (SCP) step
// with the power fixed, until the relative gain falls below the tolerance.
SolveResult run_alternating(PlanSearch& search, const PlannerOptions& options);
// One stage alone, up to max_inner_iterations steps.
SolveResult run_trajectory_only(PlanSearch& search, const PlannerOptions& options);
SolveResult run_power_only(PlanSearch& search, const PlannerOptions& options);
// AO, then one joint NLP solve from its plan, kept only if feasible and better.
SolveResult run_joint(PlanSearch& search, const PlannerOptions& options);

}  // namespace uav_relay_planner
