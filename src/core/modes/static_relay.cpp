// Static relaying (paper Sec. V-B benchmark): the UAV hovers at one point for the whole horizon.
// The point maximises the closed-form static secrecy rate (starts/baseline_plans.h); the reported
// plan comes from the DC power stage at that point, so its numbers are the package's like every
// other mode.
#include <cstdio>

#include "uav_relay_planner/modes/baselines.h"
#include "uav_relay_planner/starts/baseline_plans.h"
#include "power_stage.h"

namespace uav_relay_planner {

SolveResult plan_static(const Scenario& scenario, const PlannerOptions& options, const ProgressCallback& progress) {
  return plan_static(scenario, options, RunContext(options, progress));
}

SolveResult plan_static(const Scenario& scenario, const PlannerOptions& options, const RunContext& run) {
  // The static relay ignores the scenario's start and end points, as in the paper: it is planned
  // and evaluated on a copy with free endpoints.
  const Scenario free_scenario = free_endpoints(scenario);
  validate(free_scenario);
  validate(options);
  const StaticPoint sp = find_static_point(free_scenario);
  char what[200];
  std::snprintf(what, sizeof what, "static point (%.2f, %.2f) m, closed-form rate %.6g bits/s/Hz%s",
                sp.point.x(), sp.point.y(), sp.avg_secrecy_rate_bps_hz,
                sp.avg_secrecy_rate_bps_hz > 0.0 ? "" : " (no point gives a positive secrecy rate)");
  return detail::run_power_stage(free_scenario, options, run, static_initial_plan(free_scenario, sp.point),
                                 PowerMask{}, what);
}

}  // namespace uav_relay_planner
