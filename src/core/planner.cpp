#include "uav_relay_planner/planner.h"

#include <chrono>
#include <cstdio>

#include "uav_relay_planner/modes/mode_table.h"
#include "uav_relay_planner/starts/baseline_plans.h"
#include "uav_relay_planner/starts/initial_path.h"
#include "uav_relay_planner/starts/initial_plan.h"
#include "uav_relay_planner/search/plan_search.h"

namespace uav_relay_planner {

Scenario scenario_for_mode(const Scenario& scenario, PlanMode mode) {
  return mode_info(mode).ignores_endpoints ? free_endpoints(scenario) : scenario;
}

namespace {

// No starting plan exists (e.g. no obstacle-free path): nothing to return but the reason.
// The plan stays empty (no slots).
SolveResult no_plan_result(const std::string& reason) {
  SolveResult r;
  r.status = SolveStatus::kInfeasible;
  r.message = reason;
  return r;
}

}  // namespace

SolveResult plan_relay(const Scenario& scenario, const PlannerOptions& options, PlanMode mode,
                       const ProgressCallback& progress) {
  validate(scenario);
  validate(options);
  const ModeInfo& info = mode_info(mode);
  if (!info.takes_initial_plan()) return info.plan(scenario, options, progress);
  // With free endpoints AO depends strongly on where it starts: try several, keep the best.
  const int wanted = options.starts > 0 ? options.starts : (!scenario.start && !scenario.end ? 2 : 1);
  std::string no_start;
  const std::vector<Plan> starts = scenario.has_airspace_limits()
                                       ? obstacle_free_start_plans(scenario, options.initial_path, wanted, no_start)
                                       : multi_start_plans(scenario, wanted);
  if (starts.empty()) return no_plan_result(no_start);
  if (starts.size() == 1) return plan_relay_from(scenario, options, mode, starts.front(), progress);
  const auto began = std::chrono::steady_clock::now();
  SolveResult best;
  size_t best_index = 0, tried = 0;
  for (size_t i = 0; i < starts.size(); ++i) {
    PlannerOptions remaining = options;
    if (options.time_limit_s > 0.0) {
      remaining.time_limit_s = options.time_limit_s - std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
      if (remaining.time_limit_s <= 0.0) break;
    }
    SolveResult r = plan_relay_from(scenario, remaining, mode, starts[i], progress);
    ++tried;
    const bool better = r.success() && (!best.success() || r.evaluation.secrecy_rate_bits_per_hz >
                                                               best.evaluation.secrecy_rate_bits_per_hz);
    if (tried == 1 || better) {
      best = std::move(r);
      best_index = i;
    }
    if (best.status == SolveStatus::kCancelled) break;
  }
  best.message += "; best of " + std::to_string(tried) + " starts (start " + std::to_string(best_index + 1) + ")";
  best.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  return best;
}

SolveResult plan_relay_from(const Scenario& scenario, const PlannerOptions& options, PlanMode mode,
                            const Plan& initial, const ProgressCallback& progress) {
  validate(scenario);
  validate(options);
  PlanSearch search(scenario, options, progress);
  search.start(initial);  // evaluate() checks the plan's shape
  const ModeInfo& info = mode_info(mode);
  if (!info.takes_initial_plan())
    throw InputError("mode: " + to_string(mode) + " plans its own trajectory and takes no initial plan");
  return info.improve(search, options);
}

}  // namespace uav_relay_planner
