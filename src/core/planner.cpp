#include "uav_relay_planner/planner.h"

#include "uav_relay_planner/modes/mode_table.h"
#include "uav_relay_planner/modes/multi_start.h"
#include "uav_relay_planner/search/run_clock.h"
#include "uav_relay_planner/starts/baseline_plans.h"

namespace uav_relay_planner {

Scenario scenario_for_mode(const Scenario& scenario, PlanMode mode) {
  return mode_info(mode).ignores_endpoints ? free_endpoints(scenario) : scenario;
}

SolveResult plan_relay(const Scenario& scenario, const PlannerOptions& options, PlanMode mode,
                       const ProgressCallback& progress) {
  validate(scenario_for_mode(scenario, mode));  // static and ferry ignore the endpoints
  validate(options);
  const RunClock clock(options);
  const ModeInfo& info = mode_info(mode);
  SolveResult result = info.takes_initial_plan() ? plan_from_starts(scenario, options, info.improve, progress, clock)
                                                 : info.plan(scenario, options, progress);
  result.solve_time_s = clock.elapsed_s();  // the whole run, path planning included
  return result;
}

SolveResult plan_relay_from(const Scenario& scenario, const PlannerOptions& options, PlanMode mode,
                            const Plan& initial, const ProgressCallback& progress) {
  validate(scenario);
  validate(options);
  const ModeInfo& info = mode_info(mode);
  if (info.plan_from) return info.plan_from(scenario, options, progress, &initial);
  if (!info.takes_initial_plan())
    throw InputError("mode: " + to_string(mode) + " plans its own trajectory and takes no initial plan");
  return improve_plan(scenario, options, info.improve, initial, progress);
}

}  // namespace uav_relay_planner
