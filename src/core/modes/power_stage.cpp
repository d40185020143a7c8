#include "power_stage.h"

#include "uav_relay_planner/search/plan_search.h"

namespace uav_relay_planner {
namespace detail {

SolveResult run_power_stage(const Scenario& free_scenario, const PlannerOptions& options,
                            const RunContext& run, const Plan& initial, const PowerMask& mask,
                            const std::string& what) {
  PlanSearch search(free_scenario, options, run);
  search.set_power_mask(mask);
  search.start(initial);
  const StepOutcome outcome = search.run_stage(Subproblem::kPower, 1, options.max_inner_iterations);
  return search.finish(outcome, outcome == StepOutcome::kImproved, what);
}

}  // namespace detail
}  // namespace uav_relay_planner
