#include "uav_relay_planner/modes/mode_table.h"

#include "uav_relay_planner/modes/baselines.h"
#include "uav_relay_planner/modes/best_plan.h"
#include "uav_relay_planner/modes/strategies.h"

namespace uav_relay_planner {
namespace {

SolveResult run_best(const Scenario& scenario, const PlannerOptions& options, const RunContext& run) {
  return plan_best(scenario, options, run, nullptr);
}

// The overloads that run as a part of a run (each also has one that starts a run of its own).
constexpr ScenarioRunner kStatic = &plan_static;
constexpr ScenarioRunner kFerry = &plan_ferry;
constexpr ScenarioFromRunner kBestFrom = &plan_best;

}  // namespace

const std::vector<ModeInfo>& mode_table() {
  // mode, name, help, improve, plan, ignores_endpoints, is_default, plan_from
  static const std::vector<ModeInfo> table = {
      {PlanMode::kBest, "best", "the best feasible plan of a portfolio: AO, joint NLP, SNR continuation, "
       "baselines, silent relay, exact power improvements (best_plan.h)", nullptr, &run_best, false, true, kBestFrom},
      {PlanMode::kAlternating, "ao", "power (DC) and trajectory (SCP) steps in turn, paper Algorithm 1",
       &run_alternating, nullptr, false, false},
      {PlanMode::kTrajectory, "trajectory", "trajectory SCP with the equal initial power kept (paper Sec. V-A)",
       &run_trajectory_only, nullptr, false, false},
      {PlanMode::kPower, "power", "DC power allocation on the initial trajectory", &run_power_only, nullptr, false,
       false},
      {PlanMode::kStatic, "static", "baseline: the best fixed hover point, DC power there (ignores start/end)",
       nullptr, kStatic, true, false},
      {PlanMode::kFerry, "ferry", "baseline: data ferrying, hover above Alice, fly to Bob, hover above Bob "
       "(ignores start/end)", nullptr, kFerry, true, false},
      {PlanMode::kJoint, "joint", "AO, then the full nonconvex problem (Ipopt) from the AO plan; the better wins",
       &run_joint, nullptr, false, false},
  };
  return table;
}

const ModeInfo& mode_info(PlanMode mode) {
  for (const ModeInfo& m : mode_table())
    if (m.mode == mode) return m;
  throw InputError("mode", "no table entry for plan mode " + std::to_string(static_cast<int>(mode)));
}

PlanMode default_plan_mode() {
  for (const ModeInfo& m : mode_table())
    if (m.is_default) return m.mode;
  return mode_table().front().mode;
}

std::string to_string(PlanMode mode) {
  for (const ModeInfo& m : mode_table())
    if (m.mode == mode) return m.name;
  return "unknown";
}

std::string mode_names(const std::string& separator) {
  std::string out;
  for (const ModeInfo& m : mode_table()) out += (out.empty() ? "" : separator) + std::string(m.name);
  return out;
}

PlanMode parse_plan_mode(const std::string& name) {
  for (const ModeInfo& m : mode_table())
    if (name == m.name) return m.mode;
  throw InputError("mode", "unknown plan mode '" + name + "' (valid: " + mode_names(", ") + ")");
}

void require_plans_from_start(PlanMode mode, const std::string& field, const std::string& purpose) {
  if (!mode_info(mode).ignores_endpoints) return;
  std::string usable;
  for (const ModeInfo& m : mode_table())
    if (!m.ignores_endpoints) usable += (usable.empty() ? "" : ", ") + std::string(m.name);
  throw InputError(field, to_string(mode) + " ignores the start, so it cannot " + purpose + "; use " + usable);
}

std::string mode_table_markdown() {
  std::string out = "| mode | what it does | starting plan | endpoints |\n|---|---|---|---|\n";
  for (const ModeInfo& m : mode_table()) {
    out += "| `" + std::string(m.name) + "`" + (m.is_default ? " (default)" : "") + " | " + m.help + " | " +
           (m.takes_initial_plan() ? "line / multi-start / OMPL" : "its own") + " | " +
           (m.ignores_endpoints ? "free" : "as given") + " |\n";
  }
  return out;
}

}  // namespace uav_relay_planner
