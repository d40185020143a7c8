// Replanning at a splice (splice.h).
#include "uav_relay_planner/replan/splice.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "uav_relay_planner/model/format.h"
#include "uav_relay_planner/search/repair.h"
#include "uav_relay_planner/search/run_context.h"
#include "uav_relay_planner/starts/initial_plan.h"

namespace uav_relay_planner {

int kept_slots_at(const Scenario& mission, double at_s, const std::string& field) {
  const int slots = mission.slots();
  if (!std::isfinite(at_s)) throw InputError(field, "must be a finite number of seconds (got " + format_number(at_s) + ")");
  const double flown = std::floor(at_s / mission.slot_s + 1e-9);
  if (flown < 1.0 || flown > slots - 2) {
    // The slots that end at or before at_s are kept: any time below (N - 1) * slot_s keeps N - 2.
    throw InputError(field, "must keep at least one flown slot and leave at least two to plan, i.e. lie in [" +
                     format_number(mission.slot_s) + ", " + format_number((slots - 1) * mission.slot_s) +
                     ") s for N = " + std::to_string(slots) + " slots of " + format_number(mission.slot_s) +
                     " s (got " + format_number(at_s) + ")");
  }
  return static_cast<int>(flown);
}

InitialState state_after(const Scenario& mission, const Plan& plan, int kept) {
  validate(mission, plan);  // the plan flown so far may be a user's file
  const Evaluation ev = evaluate(mission, plan);
  if (kept < 1 || kept > plan.slots() - 2)
    throw InputError("kept", "must be in [1, N - 2] (got " + std::to_string(kept) + " of N = " + std::to_string(plan.slots()) + ")");
  // A mission that is itself a resumed segment (resume.h) carries its own start state on.
  InitialState st;
  if (mission.initial_state) {
    st = *mission.initial_state;
    st.flown_velocity_mps.reset();
  }
  st.elapsed_s += kept * mission.slot_s;
  const Vec2 last = plan.position(kept - 1);
  const std::optional<Vec2> before = kept >= 2 ? std::optional<Vec2>(plan.position(kept - 2)) : mission.start;
  if (before) st.velocity_mps = (last - *before) / mission.slot_s;
  double delivered = 0.0;
  const double received_before = st.relay_received_bits_per_hz;
  st.eve_information_bits_per_hz.resize(mission.eves.size(), 0.0);
  for (int n = 0; n < kept; ++n) {
    st.relay_received_bits_per_hz += ev.rate_relay[n];
    delivered += ev.rate_bob[n];
    // At the worst case of each eve's disk, as the evaluator's causality_eve family counts it.
    for (size_t k = 0; k < mission.eves.size(); ++k) st.eve_information_bits_per_hz[k] += ev.rate_eve_guaranteed_each[k][n];
    st.source_energy_j += plan.source_power_w[n] * mission.slot_s;
    st.relay_energy_j += plan.relay_power_w[n] * mission.slot_s;
  }
  const double received_kept = st.relay_received_bits_per_hz - received_before;
  st.relay_buffer_bits_per_hz = std::max(0.0, st.relay_buffer_bits_per_hz + received_kept - delivered);
  // The moves into the kept slots (from a fixed start: kept of them; else kept - 1).
  const int moves = mission.start ? kept : kept - 1;
  for (int k = 0; k < moves && k < static_cast<int>(ev.move_power_w.size()); ++k)
    if (std::isfinite(ev.move_power_w[k])) st.propulsion_energy_j += ev.move_power_w[k] * mission.slot_s;
  return st;
}

Scenario remaining_scenario(const Scenario& mission, const Plan& plan, int kept, const std::optional<Vec2>& velocity_mps) {
  Scenario rest = mission;
  rest.initial_state = state_after(mission, plan, kept);
  if (velocity_mps) {  // measured: the first hop must fit it and the kept slots' path
    rest.initial_state->flown_velocity_mps = rest.initial_state->velocity_mps;
    rest.initial_state->velocity_mps = *velocity_mps;
  }
  rest.horizon_s = (mission.slots() - kept) * mission.slot_s;
  rest.start = plan.position(kept - 1);
  return rest;
}

Plan slice(const Plan& plan, int from, int count) {
  Plan part;
  auto cut = [&](const std::vector<double>& v) { return std::vector<double>(v.begin() + from, v.begin() + from + count); };
  part.x_m = cut(plan.x_m);
  part.y_m = cut(plan.y_m);
  part.source_power_w = cut(plan.source_power_w);
  part.relay_power_w = cut(plan.relay_power_w);
  return part;
}

Plan join(const Plan& flown, int kept, const Plan& rest) {
  Plan whole = slice(flown, 0, kept);
  auto append = [](std::vector<double>& to, const std::vector<double>& from) { to.insert(to.end(), from.begin(), from.end()); };
  append(whole.x_m, rest.x_m);
  append(whole.y_m, rest.y_m);
  append(whole.source_power_w, rest.source_power_w);
  append(whole.relay_power_w, rest.relay_power_w);
  return whole;
}

namespace {

// What the user gave that a carried-state field (model/initial_state.h) was computed from: the
// state is never written by hand, so its field names alone would point nowhere.
std::string carried_from(const std::string& field, int kept, bool measured_velocity) {
  const std::string slots = "the kept slots 1.." + std::to_string(kept) + " of the old plan";
  if (field == "velocity_mps")
    return measured_velocity ? "the measured velocity at the splice"
                             : "the last kept move (x_m, y_m of slots " + std::to_string(std::max(1, kept - 1)) + " and " +
                                   std::to_string(kept) + ")";
  if (field == "flown_velocity_mps") return "the last kept move of the old plan";
  if (field == "source_energy_j") return "source_power_w of " + slots;
  if (field == "relay_energy_j") return "relay_power_w of " + slots;
  if (field == "propulsion_energy_j") return "the moves of " + slots;
  return "the rates of " + slots;  // relay_received, relay_buffer, eve_information
}

// validate(rest) with its messages about the splice, not about keys the user never wrote: the
// rest's start is where the UAV is at the splice, and initial_state is computed from the kept slots.
void validate_rest(const Scenario& mission, const Scenario& rest, int kept, bool measured_velocity) {
  try {
    validate(rest);
  } catch (const InputError& e) {
    const std::string at = "the splice at t = " + format_number(kept * mission.slot_s) + " s (after slot " +
                           std::to_string(kept) + ")";
    if (e.field() == "start")
      throw InputError(at, "the UAV is at slot " + std::to_string(kept) + "'s point " + e.rule() +
                               ", and the kept slots cannot change; splice earlier or move the zone");
    const std::string prefix = "initial_state.";
    if (e.about("initial_state")) {
      std::string field = e.field().substr(std::min(prefix.size(), e.field().size()));
      field = field.substr(0, field.find('['));
      throw InputError(at, carried_from(field, kept, measured_velocity) + ": " + e.rule() + " (carried state " + e.field() +
                               ")");
    }
    throw;
  }
}

// The old plan's remaining slots, unchanged if the new picture still allows them, else with the
// relay power scaled down to the largest feasible factor (the power stage's own restore step).
SolveResult kept_candidate(const Scenario& rest, const Plan& old_rest) {
  SolveResult r;
  r.plan = old_rest;
  r.evaluation = evaluate(rest, r.plan);
  std::string how = "old plan kept unchanged";
  if (!r.evaluation.feasible) {
    const double factor = scale_relay_power_to_feasible(rest, r.plan);
    r.evaluation = evaluate(rest, r.plan);
    how = "old plan kept, relay power scaled by " + format_number(factor, 6);
  }
  r.status = r.evaluation.feasible ? SolveStatus::kConverged : SolveStatus::kInfeasible;
  r.message = how;
  return r;
}

// Ranked by the guaranteed rate, as robust planning ranks (= the secrecy rate when every eve is exact).
bool better(const SolveResult& a, const SolveResult& b) {
  return a.success() && (!b.success() || a.evaluation.guaranteed_secrecy_rate_bits_per_hz >
                                             b.evaluation.guaranteed_secrecy_rate_bits_per_hz);
}

}  // namespace

ReplanResult replan(const Scenario& mission, const Plan& old_plan, int kept, const PlannerOptions& options,
                    PlanMode mode, const ProgressCallback& progress, const std::optional<Vec2>& velocity_mps) {
  validate(mission);
  require_plans_from_start(mode, "mode", "resume a mission");
  validate(mission, old_plan);  // a user's plan file
  // One run: options.time_limit_s covers every candidate, and a cancel stops them all.
  const RunContext run(options, progress);
  ReplanResult out;
  out.kept_slots = kept;
  out.old_plan = evaluate(mission, old_plan);
  const Scenario rest = remaining_scenario(mission, old_plan, kept, velocity_mps);
  validate_rest(mission, rest, kept, velocity_mps.has_value());
  const Plan old_rest = slice(old_plan, kept, rest.slots());

  SolveResult best = kept_candidate(rest, old_rest);
  out.chosen = "kept";
  // A carried velocity (odometry) the old slots cannot follow under the acceleration limit: no
  // stage repairs that, so the warm start brakes first.
  Plan warm_start = old_rest;
  if (best.evaluation.violations.at("accel") > 0.0)
    if (std::optional<Plan> braking = braking_start_plan(rest)) warm_start = std::move(*braking);
  SolveResult warm = plan_relay_from(rest, options, mode, warm_start, run);
  const bool warm_cut = warm.status == SolveStatus::kTimeLimit;
  bool fresh_cut = false;
  if (better(warm, best) || !best.success()) {
    best = std::move(warm);
    out.chosen = "warm";
  }
  // best's portfolio from the old plan already holds AO from the usual starts.
  if (mode != PlanMode::kBest && best.status != SolveStatus::kCancelled && !run.should_stop()) {
    SolveResult fresh = plan_relay(rest, options, mode, run);
    fresh_cut = fresh.status == SolveStatus::kTimeLimit;
    if (better(fresh, best)) {
      best = std::move(fresh);
      out.chosen = "fresh";
    }
  }

  // A time limit that cut any candidate (or the whole run) is the status, whichever plan won:
  // "converged" for a kept plan after a cut search would claim a search that did not finish.
  const bool cut = warm_cut || fresh_cut || run.expired();
  SolveResult& whole = out.mission;
  whole = best;
  const bool relabel = cut && whole.status == SolveStatus::kConverged;
  if (relabel) whole.status = SolveStatus::kTimeLimit;
  whole.plan = join(old_plan, kept, best.plan);
  whole.evaluation = evaluate(mission, whole.plan);
  if (!whole.evaluation.feasible) whole.status = SolveStatus::kInfeasible;
  char head[200];
  std::snprintf(head, sizeof head, "resumed at slot %d (t = %g s) with the %s plan (old plan: %.6g bits/Hz%s); ",
                kept + 1, kept * mission.slot_s, out.chosen.c_str(), out.old_plan.secrecy_rate_bits_per_hz,
                out.old_plan.feasible ? "" : ", infeasible now");
  whole.message = head + std::string(relabel ? "time limit reached; " : "") + best.message;
  if (!whole.evaluation.feasible && best.success())
    whole.message += "; the slots flown already break " + whole.evaluation.violations.worst() + " in this scenario";
  whole.solve_time_s = run.elapsed_s();
  return out;
}

}  // namespace uav_relay_planner
