// Private to the baseline modes (not installed): the DC power stage both of them end with.
#pragma once

#include <string>

#include "uav_relay_planner/model/planner_options.h"
#include "uav_relay_planner/problems/power_problem.h"
#include "uav_relay_planner/search/run_context.h"
#include "uav_relay_planner/solve_result.h"

namespace uav_relay_planner {
namespace detail {

// Shared by both baselines: DC power stage (PlanSearch, up to max_inner_iterations steps, with
// `mask`) from `initial` on `free_scenario` (which must outlive the call), the outcome mapped to a
// status as in plan_relay's power mode; the message is "<what>; <status detail>".
SolveResult run_power_stage(const Scenario& free_scenario, const PlannerOptions& options,
                            const RunContext& run, const Plan& initial, const PowerMask& mask,
                            const std::string& what);

}  // namespace detail
}  // namespace uav_relay_planner
