#include "uav_relay_planner/modes/strategies.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace uav_relay_planner {

namespace {

SolveResult run_single_stage(PlanSearch& search, Subproblem stage, const PlannerOptions& options) {
  const StepOutcome outcome = search.run_stage(stage, 1, options.max_inner_iterations);
  return search.finish(outcome, outcome == StepOutcome::kImproved);
}

}  // namespace

SolveResult run_trajectory_only(PlanSearch& search, const PlannerOptions& options) {
  return run_single_stage(search, Subproblem::kTrajectory, options);
}

SolveResult run_power_only(PlanSearch& search, const PlannerOptions& options) {
  return run_single_stage(search, Subproblem::kPower, options);
}

// Paper Algorithm 1: power with the trajectory fixed, then trajectory with the power fixed.
SolveResult run_alternating(PlanSearch& search, const PlannerOptions& options) {
  StepOutcome outcome = StepOutcome::kStalled;
  for (int outer = 1; outer <= options.max_outer_iterations; ++outer) {
    const double before = search.current_value(), scale = search.gain_scale();
    const bool was_feasible = search.current_feasible();
    outcome = search.run_stage(Subproblem::kPower, outer, options.inner_iterations_per_outer);
    if (outcome == StepOutcome::kStopped || outcome == StepOutcome::kFailed) break;
    outcome = search.run_stage(Subproblem::kTrajectory, outer, options.inner_iterations_per_outer);
    if (outcome == StepOutcome::kStopped || outcome == StepOutcome::kFailed) break;
    const double gain = search.current_value() - before;
    if (was_feasible && search.current_feasible() && gain <= options.relative_tolerance * scale) {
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
  search.step(Subproblem::kJoint, outer, 1);
  const double gain = search.current_rate() - ao_rate;
  char note[160];
  std::snprintf(note, sizeof note, "; joint NLP %s: %+.4g %% over AO (%.6g -> %.6g bits/Hz)",
                gain > 0.0 ? "improved" : "kept the AO plan", 100.0 * gain / std::max(std::abs(ao_rate), 1e-12), ao_rate,
                search.current_rate());
  return search.finish(ao.status, ao.message + note);
}

}  // namespace uav_relay_planner
