// The one entry point the CLI and the ROS nodes call: scenario + options + mode -> SolveResult.
#pragma once

#include <functional>
#include <string>

#include "uav_relay_planner/model/planner_options.h"
#include "uav_relay_planner/model/scenario.h"
#include "uav_relay_planner/modes/mode_table.h"
#include "uav_relay_planner/search/run_context.h"
#include "uav_relay_planner/solve_result.h"

namespace uav_relay_planner {

// The scenario a mode's plan is planned and evaluated on: a mode that ignores_endpoints (the
// paper's baselines, static and ferry) has both free; every other mode's is `scenario` itself.
// Outputs that describe a plan's scenario (files, messages) must use this one.
Scenario scenario_for_mode(const Scenario& scenario, PlanMode mode);

// Validates the scenario and options (InputError), then plans. With no-fly zones or a flight area
// the starting plans come from obstacle_free_start_plans (OMPL); when no path exists the result
// has status kInfeasible and a message naming the cause. Never returns an infeasible plan
// as success(): on solver trouble the best feasible iterate is returned with its status.
SolveResult plan_relay(const Scenario& scenario, const PlannerOptions& options, PlanMode mode,
                       const ProgressCallback& progress = {});
// The same as a part of `run`, whose clock (options.time_limit_s from the run's start),
// cancellation and progress callback it shares: replan() plans several candidates in one run.
SolveResult plan_relay(const Scenario& scenario, const PlannerOptions& options, PlanMode mode, const RunContext& run);

// The same from a given starting plan (e.g. a warm start); InputError if its shape is wrong.
SolveResult plan_relay_from(const Scenario& scenario, const PlannerOptions& options, PlanMode mode,
                            const Plan& initial, const ProgressCallback& progress = {});
SolveResult plan_relay_from(const Scenario& scenario, const PlannerOptions& options, PlanMode mode,
                            const Plan& initial, const RunContext& run);

}  // namespace uav_relay_planner
