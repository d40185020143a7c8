// Objective secrecy_energy_efficiency by Dinkelbach's method (energy_efficiency.h).
#include "uav_relay_planner/modes/energy_efficiency.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/modes/baselines.h"
#include "uav_relay_planner/search/plan_search.h"

namespace uav_relay_planner {

namespace {

// S = avg guaranteed rate * T [bits/Hz] and q = S / E, as the evaluator reports them.
double secret_bits_per_hz(const Scenario& s, const Evaluation& e) { return e.avg_guaranteed_secrecy_rate_bps_hz * s.horizon_s; }
double efficiency(const Evaluation& e) { return e.guaranteed_secrecy_bits_per_hz_per_joule; }

DinkelbachStep step_row(const Plan& plan, const Evaluation& e, double price, double gain) {
  DinkelbachStep row;
  row.price = price;
  row.bits_per_hz_per_joule = efficiency(e);
  row.gain_bits_per_hz = gain;
  row.feasible = e.feasible;
  row.plan = plan;
  return row;
}

// " 3 step(s): 0.012 -> 0.015 bits/Hz per J"
std::string steps_note(const DinkelbachResult& d) {
  char note[160];
  std::snprintf(note, sizeof note, " %zu step(s): %.6g -> %.6g bits/Hz per J", d.steps.size() - 1,
                d.steps.front().bits_per_hz_per_joule, d.steps.back().bits_per_hz_per_joule);
  return note;
}

SearchRunner runner_for(PlanMode mode) {
  const ModeInfo& info = mode_info(mode);
  return info.takes_initial_plan() ? info.improve : &run_alternating;  // best: AO
}

}  // namespace

DinkelbachResult maximise_energy_efficiency(const Scenario& scenario, const PlannerOptions& options,
                                            SearchRunner runner, const Plan& start, const ProgressCallback& progress) {
  return maximise_energy_efficiency(scenario, options, runner, start, RunContext(options, progress));
}

DinkelbachResult maximise_energy_efficiency(const Scenario& scenario, const PlannerOptions& options,
                                            SearchRunner runner, const Plan& start, const RunContext& run) {
  DinkelbachResult out;
  SolveResult& r = out.result;
  r.plan = start;
  r.evaluation = evaluate(scenario, start);
  r.status = r.evaluation.feasible ? SolveStatus::kConverged : SolveStatus::kInfeasible;
  r.message = r.evaluation.feasible ? "Dinkelbach" : "Dinkelbach: the start is infeasible";
  out.steps.push_back(step_row(start, r.evaluation, 0.0, 0.0));
  if (!r.evaluation.feasible || !std::isfinite(efficiency(r.evaluation))) return out;
  // PlanSearch's value is the guaranteed rate summed over the N slots, S N / T: price q N / T.
  const double per_sum = scenario.slots() / scenario.horizon_s;
  bool converged = false;
  for (int k = 1; k <= options.max_outer_iterations && !converged; ++k) {
    if (run.should_stop()) {
      r.status = run.cancelled() ? SolveStatus::kCancelled : SolveStatus::kTimeLimit;
      break;
    }
    const double q = std::max(0.0, efficiency(r.evaluation));
    PlanSearch search(scenario, options, run);
    search.set_energy_price(q * per_sum);
    search.start(r.plan);
    const SolveResult step = runner(search, options);
    r.ipopt_iterations += step.ipopt_iterations;
    if (step.status == SolveStatus::kCancelled || step.status == SolveStatus::kTimeLimit) r.status = step.status;
    if (!step.success() || !(efficiency(step.evaluation) >= efficiency(r.evaluation))) break;
    const double gain = secret_bits_per_hz(scenario, step.evaluation) - q * step.evaluation.propulsion_energy_j;
    converged = gain <= options.relative_tolerance * std::max(std::abs(secret_bits_per_hz(scenario, step.evaluation)), 1e-12);
    if (efficiency(step.evaluation) > efficiency(r.evaluation)) {
      r.plan = step.plan;
      r.evaluation = step.evaluation;
      out.steps.push_back(step_row(r.plan, r.evaluation, q, gain));
      const int outer = r.history.empty() ? 1 : r.history.back().outer + 1;
      r.history.push_back(iterate_record(outer, 0, "dinkelbach", r.evaluation, step.ipopt_iterations, run.elapsed_s()));
    } else {
      converged = true;  // no strict gain: q is a fixed point of the steps
    }
    if (r.status == SolveStatus::kCancelled || r.status == SolveStatus::kTimeLimit) break;
    if (k == options.max_outer_iterations && !converged) r.status = SolveStatus::kMaxIterations;
  }
  r.message += steps_note(out);
  r.iterations = static_cast<int>(out.steps.size()) - 1;
  r.solve_time_s = run.elapsed_s();
  return out;
}

void validate_objective_mode(Objective objective, PlanMode mode) {
  if (objective == Objective::kSecrecyEnergyEfficiency && mode == PlanMode::kFerry)
    throw InputError("objective", "secrecy_energy_efficiency is not defined for mode ferry (its route and speeds are "
                     "the baseline's definition); use best, ao, joint, trajectory, power or static");
}

SolveResult plan_energy_efficient(const Scenario& scenario, const PlannerOptions& options, PlanMode mode,
                                  const SolveResult& rate, const RunContext& run) {
  validate_objective_mode(Objective::kSecrecyEnergyEfficiency, mode);
  if (mode == PlanMode::kStatic || !rate.success()) {
    SolveResult r = rate;
    if (mode == PlanMode::kStatic && rate.success())
      r.message += "; objective secrecy_energy_efficiency: the static plan stands (every hover plan costs the same "
                   "energy, so its best-rate hover point is the best per joule)";
    return r;
  }
  const SearchRunner runner = runner_for(mode);
  DinkelbachResult best = maximise_energy_efficiency(scenario, options, runner, rate.plan, run);
  std::string log = "from the " + to_string(mode) + " plan" + steps_note(best);
  // Mode best with both endpoints free: the hover plan is a start too.
  if (mode == PlanMode::kBest && !scenario.start && !scenario.end && !run.should_stop()) {
    const SolveResult hover = plan_static(scenario, options, run);
    if (hover.success() && hover.plan.slots() == scenario.slots()) {
      DinkelbachResult from_hover = maximise_energy_efficiency(scenario, options, runner, hover.plan, run);
      log += "; from the static plan" + steps_note(from_hover);
      best.result.ipopt_iterations += from_hover.result.ipopt_iterations + hover.ipopt_iterations;
      if (from_hover.result.success() && efficiency(from_hover.result.evaluation) > efficiency(best.result.evaluation)) {
        from_hover.result.ipopt_iterations = best.result.ipopt_iterations;
        best = std::move(from_hover);
      }
    }
  }
  SolveResult r = std::move(best.result);
  // The rate run's history first, then the kept run's Dinkelbach rows (and, with
  // keep_iterate_plans, their plans after the rate run's).
  std::vector<IterateRecord> rows = rate.history;
  const int base = rows.empty() ? 0 : rows.back().outer;
  for (IterateRecord row : r.history) {
    row.outer += base;
    rows.push_back(row);
  }
  r.history = std::move(rows);
  if (options.keep_iterate_plans) {
    r.iterate_plans = rate.iterate_plans;
    for (size_t k = 1; k < best.steps.size(); ++k) r.iterate_plans.push_back(best.steps[k].plan);
  }
  r.ipopt_iterations += rate.ipopt_iterations;
  r.message = rate.message + "; objective secrecy_energy_efficiency, Dinkelbach " + log;
  return r;
}

}  // namespace uav_relay_planner
