#include "uav_relay_planner/planner.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "uav_relay_planner/baselines.h"
#include "uav_relay_planner/best_plan.h"
#include "uav_relay_planner/initial_plan.h"
#include "uav_relay_planner/plan_search.h"

namespace uav_relay_planner {

std::string to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::kConverged: return "converged";
    case SolveStatus::kMaxIterations: return "max_iterations";
    case SolveStatus::kTimeLimit: return "time_limit";
    case SolveStatus::kSolverFailure: return "solver_failure";
    case SolveStatus::kCancelled: return "cancelled";
    case SolveStatus::kInfeasible: return "infeasible";
  }
  return "unknown";
}

Scenario scenario_for_mode(const Scenario& scenario, PlanMode mode) {
  return mode == PlanMode::kStatic || mode == PlanMode::kFerry ? free_endpoints(scenario) : scenario;
}

namespace {

SolveResult run_single_stage(PlanSearch& search, Stage stage, const PlannerOptions& options) {
  const StepOutcome outcome = search.run_stage(stage, 1, options.max_inner_iterations);
  return search.finish(outcome, outcome == StepOutcome::kImproved);
}

// Paper Algorithm 1: power with the trajectory fixed, then trajectory with the power fixed.
SolveResult run_alternating(PlanSearch& search, const PlannerOptions& options) {
  StepOutcome outcome = StepOutcome::kStalled;
  for (int outer = 1; outer <= options.max_outer_iterations; ++outer) {
    const double before = search.current_rate();
    const bool was_feasible = search.current_feasible();
    outcome = search.run_stage(Stage::kPower, outer, options.inner_iterations_per_outer);
    if (outcome == StepOutcome::kStopped || outcome == StepOutcome::kFailed) break;
    outcome = search.run_stage(Stage::kTrajectory, outer, options.inner_iterations_per_outer);
    if (outcome == StepOutcome::kStopped || outcome == StepOutcome::kFailed) break;
    const double gain = search.current_rate() - before;
    if (was_feasible && search.current_feasible() &&
        gain <= options.relative_tolerance * std::max(std::abs(before), 1e-9)) {
      return search.finish(StepOutcome::kStalled, false);
    }
    if (outer == options.max_outer_iterations) return search.finish(StepOutcome::kStalled, true);
  }
  return search.finish(outcome, false);
}

// AO, then one joint NLP solve from its plan, kept only if feasible and better (PlanSearch).
SolveResult run_joint(PlanSearch& search, const PlannerOptions& options) {
  SolveResult ao = run_alternating(search, options);
  if (!ao.success() || search.out_of_time()) return ao;
  const double ao_rate = search.current_rate();
  const int outer = ao.iterations + 1;
  search.step(Stage::kJoint, outer, 1);
  const double gain = search.current_rate() - ao_rate;
  char note[160];
  std::snprintf(note, sizeof note, "; joint NLP %s: %+.4g %% over AO (%.6g -> %.6g bits/Hz)",
                gain > 0.0 ? "improved" : "kept the AO plan", 100.0 * gain / std::max(std::abs(ao_rate), 1e-12), ao_rate,
                search.current_rate());
  return search.finish(ao.status, ao.message + note);
}

// No starting plan exists (e.g. no obstacle-free path): nothing to return but the reason.
// The plan stays empty (no slots).
SolveResult no_plan_result(const std::string& reason) {
  SolveResult r;
  r.status = SolveStatus::kInfeasible;
  r.message = reason;
  return r;
}

// The run's clock: solver.time_limit_s counts from plan_relay()'s start and covers every phase.
class RunClock {
 public:
  explicit RunClock(const PlannerOptions& options) : options_(options), began_(std::chrono::steady_clock::now()) {}
  double elapsed_s() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - began_).count(); }
  bool cancelled() const { return options_.stop_requested && options_.stop_requested(); }
  bool expired() const { return options_.time_limit_s > 0.0 && elapsed_s() >= options_.time_limit_s; }
  bool should_stop() const { return cancelled() || expired(); }
  // The options for the next phase: the time left (never 0, which would mean no limit).
  PlannerOptions remaining(const PlannerOptions& options) const {
    PlannerOptions o = options;
    if (o.time_limit_s > 0.0) o.time_limit_s = std::max(1e-9, options_.time_limit_s - elapsed_s());
    return o;
  }

 private:
  const PlannerOptions& options_;
  std::chrono::steady_clock::time_point began_;
};

SolveResult stopped_before_a_plan(const RunClock& clock, const std::string& reason) {
  SolveResult r = no_plan_result(reason);
  r.status = clock.cancelled() ? SolveStatus::kCancelled : SolveStatus::kTimeLimit;
  r.message = (clock.cancelled() ? "cancelled" : "time limit reached") + std::string(" before a starting plan existed (") +
              reason + ")";
  return r;
}

SolveResult plan_timed(const Scenario& scenario, const PlannerOptions& options, PlanMode mode,
                       const ProgressCallback& progress, const RunClock& clock) {
  if (mode == PlanMode::kStatic) return plan_static(scenario, options, progress);
  if (mode == PlanMode::kFerry) return plan_ferry(scenario, options, progress);
  if (mode == PlanMode::kBest) return plan_best(scenario, options, progress);
  // With free endpoints AO depends strongly on where it starts: try several, keep the best.
  const int wanted = options.starts > 0 ? options.starts : (!scenario.start && !scenario.end ? 2 : 1);
  std::string no_start;
  const StopCondition stop = [&clock] { return clock.should_stop(); };
  const std::vector<Plan> starts = scenario.has_airspace_limits()
                                       ? obstacle_free_start_plans(scenario, options.initial_path, wanted, no_start,
                                                                   nullptr, stop)
                                       : multi_start_plans(scenario, wanted);
  if (starts.empty()) return clock.should_stop() ? stopped_before_a_plan(clock, no_start) : no_plan_result(no_start);
  if (starts.size() == 1) return plan_relay_from(scenario, clock.remaining(options), mode, starts.front(), progress);
  SolveResult best;
  size_t best_index = 0, tried = 0;
  for (size_t i = 0; i < starts.size(); ++i) {
    if (tried > 0 && clock.should_stop()) break;
    SolveResult r = plan_relay_from(scenario, clock.remaining(options), mode, starts[i], progress);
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

}  // namespace

SolveResult plan_relay(const Scenario& scenario, const PlannerOptions& options, PlanMode mode,
                       const ProgressCallback& progress) {
  validate(scenario_for_mode(scenario, mode));  // static and ferry ignore the endpoints
  validate(options);
  const RunClock clock(options);
  SolveResult result = plan_timed(scenario, options, mode, progress, clock);
  result.solve_time_s = clock.elapsed_s();  // the whole run, path planning included
  return result;
}

SolveResult plan_relay_from(const Scenario& scenario, const PlannerOptions& options, PlanMode mode,
                            const Plan& initial, const ProgressCallback& progress) {
  validate(scenario);
  validate(options);
  PlanSearch search(scenario, options, progress);
  search.start(initial);  // evaluate() checks the plan's shape
  switch (mode) {
    case PlanMode::kTrajectory: return run_single_stage(search, Stage::kTrajectory, options);
    case PlanMode::kPower: return run_single_stage(search, Stage::kPower, options);
    case PlanMode::kAlternating: break;
    case PlanMode::kJoint: return run_joint(search, options);
    case PlanMode::kBest: return plan_best(scenario, options, progress, &initial);
    case PlanMode::kStatic:
    case PlanMode::kFerry: throw InputError("mode: " + to_string(mode) + " plans its own trajectory and takes no initial plan");
  }
  return run_alternating(search, options);
}

}  // namespace uav_relay_planner
