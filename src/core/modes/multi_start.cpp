#include "uav_relay_planner/modes/multi_start.h"

#include <string>
#include <utility>
#include <vector>

#include "uav_relay_planner/search/plan_search.h"
#include "uav_relay_planner/starts/initial_path.h"
#include "uav_relay_planner/starts/initial_plan.h"

namespace uav_relay_planner {
namespace {

// No starting plan exists (e.g. no obstacle-free path): nothing to return but the reason.
// The plan stays empty (no slots).
SolveResult no_plan_result(const std::string& reason) {
  SolveResult r;
  r.status = SolveStatus::kInfeasible;
  r.message = reason;
  return r;
}

SolveResult stopped_before_a_plan(const RunClock& clock, const std::string& reason) {
  SolveResult r = no_plan_result(reason);
  r.status = clock.cancelled() ? SolveStatus::kCancelled : SolveStatus::kTimeLimit;
  r.message = (clock.cancelled() ? "cancelled" : "time limit reached") + std::string(" before a starting plan existed (") +
              reason + ")";
  return r;
}

}  // namespace

SolveResult improve_plan(const Scenario& scenario, const PlannerOptions& options, SearchRunner improve,
                         const Plan& initial, const ProgressCallback& progress) {
  PlanSearch search(scenario, options, progress);
  search.start(initial);  // evaluate() checks the plan's shape
  return improve(search, options);
}

SolveResult plan_from_starts(const Scenario& scenario, const PlannerOptions& options, SearchRunner improve,
                             const ProgressCallback& progress, const RunClock& clock) {
  // With free endpoints AO depends strongly on where it starts: try several, keep the best.
  const int wanted = options.starts > 0 ? options.starts : (!scenario.start && !scenario.end ? 2 : 1);
  std::string no_start;
  const StopCondition stop = [&clock] { return clock.should_stop(); };
  const std::vector<Plan> starts = scenario.has_airspace_limits()
                                       ? obstacle_free_start_plans(scenario, options.initial_path, wanted, no_start,
                                                                   nullptr, stop)
                                       : multi_start_plans(scenario, wanted);
  if (starts.empty()) return clock.should_stop() ? stopped_before_a_plan(clock, no_start) : no_plan_result(no_start);
  if (starts.size() == 1) return improve_plan(scenario, clock.remaining(options), improve, starts.front(), progress);
  SolveResult best;
  size_t best_index = 0, tried = 0;
  for (size_t i = 0; i < starts.size(); ++i) {
    if (tried > 0 && clock.should_stop()) break;
    SolveResult r = improve_plan(scenario, clock.remaining(options), improve, starts[i], progress);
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
  return best;
}

}  // namespace uav_relay_planner
