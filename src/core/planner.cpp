#include "uav_relay_planner/planner.h"

#include <cstdio>

#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/modes/energy_efficiency.h"
#include "uav_relay_planner/modes/mode_table.h"
#include "uav_relay_planner/modes/multi_start.h"
#include "uav_relay_planner/search/run_context.h"
#include "uav_relay_planner/starts/baseline_plans.h"

namespace uav_relay_planner {

Scenario scenario_for_mode(const Scenario& scenario, PlanMode mode) {
  return mode_info(mode).ignores_endpoints ? free_endpoints(scenario) : scenario;
}

namespace {

// One run of the mode on the scenario as given (its own starting plans).
SolveResult plan_mode(const Scenario& scenario, const PlannerOptions& options, const ModeInfo& info,
                      const RunContext& run) {
  return info.takes_initial_plan() ? plan_from_starts(scenario, options, info.improve, run)
                                   : info.plan(scenario, options, run);
}

// The scenario with every eve exactly at its estimate.
Scenario nominal_scenario(const Scenario& scenario) {
  Scenario nominal = scenario;
  nominal.eve_uncertainty_m.clear();
  return nominal;
}

// Robust planning (some eve has an uncertainty disk): the mode's own starting plans, planned on
// the disks (every subproblem maximises the guaranteed rate: one worst-case term per eve and
// slot, no sampling of the disks), and the nominal plan (the eves at their estimates) judged on
// the disks. As in mode best, the better feasible candidate is kept, so the robust plan never
// guarantees less than the nominal plan.
SolveResult plan_robust(const Scenario& scenario, const PlannerOptions& options, const ModeInfo& info,
                        const RunContext& run) {
  SolveResult robust = plan_mode(scenario, options, info, run);
  if (run.should_stop()) return robust;
  SolveResult nominal = plan_mode(nominal_scenario(scenario), options, info, run);
  if (nominal.plan.slots() == scenario.slots()) nominal.evaluation = evaluate(scenario, nominal.plan);
  const bool nominal_better =
      nominal.success() && (!robust.success() || nominal.evaluation.guaranteed_secrecy_rate_bits_per_hz >
                                                     robust.evaluation.guaranteed_secrecy_rate_bits_per_hz);
  char note[200];
  std::snprintf(note, sizeof note, "; robust: %s kept (guarantees: robust %.6g, nominal plan %.6g bps/Hz)",
                nominal_better ? "the nominal plan" : "the robust plan", robust.evaluation.avg_guaranteed_secrecy_rate_bps_hz,
                nominal.evaluation.avg_guaranteed_secrecy_rate_bps_hz);
  SolveResult& best = nominal_better ? nominal : robust;
  best.ipopt_iterations = robust.ipopt_iterations + nominal.ipopt_iterations;
  best.message += note;
  return best;
}

// The run with every iterate reported naming who computed it: the mode, unless a member of
// best's portfolio named itself.
RunContext named_by_mode(const RunContext& run, PlanMode mode) {
  const ProgressCallback& progress = run.progress();
  if (!progress) return run;
  return run.with_progress([progress, name = to_string(mode)](const IterateRecord& rec) {
    if (!rec.member.empty()) return progress(rec);
    IterateRecord row = rec;
    row.member = name;
    return progress(row);
  });
}

}  // namespace

SolveResult plan_relay(const Scenario& scenario, const PlannerOptions& options, PlanMode mode,
                       const ProgressCallback& progress) {
  return plan_relay(scenario, options, mode, RunContext(options, progress));
}

SolveResult plan_relay(const Scenario& scenario, const PlannerOptions& options, PlanMode mode, const RunContext& run) {
  // The baselines plan their own route and ignore the start: from a mission under way they would
  // jump away from where the UAV is.
  if (scenario.initial_state) require_plans_from_start(mode, "mode", "plan a mission under way (initial_state)");
  validate(scenario_for_mode(scenario, mode));  // static and ferry ignore the endpoints
  validate(options);
  validate_objective_mode(scenario.objective, mode);
  const ModeInfo& info = mode_info(mode);
  const bool robust = scenario.has_eve_uncertainty() && !info.ignores_endpoints;  // not static / ferry
  const RunContext named = named_by_mode(run, mode);
  SolveResult result = robust ? plan_robust(scenario, options, info, named) : plan_mode(scenario, options, info, named);
  if (scenario.objective == Objective::kSecrecyEnergyEfficiency && !run.should_stop())
    result = plan_energy_efficient(scenario_for_mode(scenario, mode), options, mode, result, named);
  result.solve_time_s = run.elapsed_s();  // the whole run, path planning included
  for (IterateRecord& row : result.history)
    if (row.member.empty()) row.member = to_string(mode);
  return result;
}

SolveResult plan_relay_from(const Scenario& scenario, const PlannerOptions& options, PlanMode mode,
                            const Plan& initial, const ProgressCallback& progress) {
  return plan_relay_from(scenario, options, mode, initial, RunContext(options, progress));
}

SolveResult plan_relay_from(const Scenario& scenario, const PlannerOptions& options, PlanMode mode,
                            const Plan& initial, const RunContext& run) {
  validate(scenario);
  validate(options);
  const ModeInfo& info = mode_info(mode);
  if (!info.plan_from && !info.takes_initial_plan())
    throw InputError("mode", to_string(mode) + " plans its own trajectory and takes no initial plan");
  SolveResult result = info.plan_from ? info.plan_from(scenario, options, run, &initial)
                                      : improve_plan(scenario, options, info.improve, initial, run);
  if (scenario.objective == Objective::kSecrecyEnergyEfficiency && !run.should_stop())
    result = plan_energy_efficient(scenario, options, mode, result, run);
  return result;
}

}  // namespace uav_relay_planner
