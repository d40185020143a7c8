#include "uav_relay_planner/planner.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "uav_relay_planner/baselines.h"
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


// The scenario with every eve exactly at its estimate.
Scenario nominal_scenario(const Scenario& scenario) {
  Scenario nominal = scenario;
  nominal.eve_uncertainty_m.clear();
  return nominal;
}

PlannerOptions with_remaining_time(const PlannerOptions& options, double used_s) {
  PlannerOptions remaining = options;
  if (options.time_limit_s > 0.0) remaining.time_limit_s = std::max(1e-3, options.time_limit_s - used_s);
  return remaining;
}

SolveResult plan_nominal_starts(const Scenario& scenario, const PlannerOptions& options, PlanMode mode,
                                const ProgressCallback& progress);

// Robust planning (some eve has an uncertainty disk): plan for the nominal eves first, then let
// the same mode maximise the guaranteed rate from that plan. The search keeps a candidate only if
// it is feasible and not worse, so the result is never below the nominal plan's guarantee; the
// optimiser sees one worst-case term per eve and slot (no sampling of the disks).
SolveResult plan_robust(const Scenario& scenario, const PlannerOptions& options, PlanMode mode,
                        const ProgressCallback& progress) {
  const auto began = std::chrono::steady_clock::now();
  auto used_s = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count(); };
  const SolveResult nominal = plan_nominal_starts(nominal_scenario(scenario), options, mode, progress);
  if (nominal.plan.slots() == 0 || nominal.status == SolveStatus::kCancelled) return nominal;
  const Evaluation nominal_guarantee = evaluate(scenario, nominal.plan);
  SolveResult robust = plan_relay_from(scenario, with_remaining_time(options, used_s()), mode, nominal.plan, progress);
  const bool robust_better = robust.success() || !nominal_guarantee.feasible;
  SolveResult best = robust_better ? std::move(robust) : nominal;
  if (!robust_better) {
    best.evaluation = nominal_guarantee;
    best.message += "; robust search found no feasible plan, nominal plan kept";
  }
  char note[200];
  std::snprintf(note, sizeof note, "; robust: nominal plan guarantees %.6g bps/Hz (nominal rate %.6g), kept plan %.6g",
                nominal_guarantee.avg_guaranteed_secrecy_rate_bps_hz, nominal.evaluation.avg_secrecy_rate_bps_hz,
                best.evaluation.avg_guaranteed_secrecy_rate_bps_hz);
  best.message += note;
  best.ipopt_iterations += robust_better ? nominal.ipopt_iterations : 0;
  best.solve_time_s = used_s();
  return best;
}

}  // namespace

SolveResult plan_relay(const Scenario& scenario, const PlannerOptions& options, PlanMode mode,
                       const ProgressCallback& progress) {
  validate(scenario);
  validate(options);
  if (scenario.has_eve_uncertainty() && mode != PlanMode::kStatic && mode != PlanMode::kFerry)
    return plan_robust(scenario, options, mode, progress);
  return plan_nominal_starts(scenario, options, mode, progress);
}

namespace {

// Every mode's own starting plans, best kept (the scenario is validated).
SolveResult plan_nominal_starts(const Scenario& scenario, const PlannerOptions& options, PlanMode mode,
                                const ProgressCallback& progress) {
  if (mode == PlanMode::kStatic) return plan_static(scenario, options, progress);
  if (mode == PlanMode::kFerry) return plan_ferry(scenario, options, progress);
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
    const bool better = r.success() && (!best.success() || r.evaluation.guaranteed_secrecy_rate_bits_per_hz >
                                                               best.evaluation.guaranteed_secrecy_rate_bits_per_hz);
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

}  // namespace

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
    case PlanMode::kStatic:
    case PlanMode::kFerry: throw InputError("mode: " + to_string(mode) + " plans its own trajectory and takes no initial plan");
  }
  return run_alternating(search, options);
}

}  // namespace uav_relay_planner
