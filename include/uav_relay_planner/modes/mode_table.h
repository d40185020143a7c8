// The plan modes, one table entry each: name, one line of help, runner and flags.
//
// To add a mode: an enum entry, a runner (strategies.h, or a file of its own) and a row in
// mode_table.cpp. Everything that lists modes comes from this table: the CLI usage and
// relay_bench (mode_names()), the ROS validation (parse_plan_mode()), and the lists in
// srv/PlanRelay.srv, action/PlanRelay.action, msg/RelayPlan.msg, launch/planner.launch and the
// README's mode table, which test_mode_table.cpp checks against it (`relay_plan --list-modes`
// prints the README table).
#pragma once

#include <string>
#include <vector>

#include "uav_relay_planner/model/planner_options.h"
#include "uav_relay_planner/model/scenario.h"
#include "uav_relay_planner/modes/strategies.h"
#include "uav_relay_planner/search/run_context.h"
#include "uav_relay_planner/solve_result.h"

namespace uav_relay_planner {

enum class PlanMode {
  kAlternating,  // "ao"
  kTrajectory,   // "trajectory"
  kPower,        // "power"
  kStatic,       // "static"
  kFerry,        // "ferry"
  kJoint,        // "joint"
  kBest,         // "best"
};

// Plans from the scenario alone (its own starting plan), as a part of `run`; validates its inputs.
using ScenarioRunner = SolveResult (*)(const Scenario& scenario, const PlannerOptions& options, const RunContext& run);
// Plans from the scenario with one more starting plan of the caller's (may be null).
using ScenarioFromRunner = SolveResult (*)(const Scenario& scenario, const PlannerOptions& options,
                                           const RunContext& run, const Plan* initial);

struct ModeInfo {
  PlanMode mode = PlanMode::kAlternating;
  const char* name = "";              // as typed: --mode, the request's mode, ~mode
  const char* help = "";              // one line, for usage texts and the README
  SearchRunner improve = nullptr;     // set for modes that take a starting plan ...
  ScenarioRunner plan = nullptr;      // ... or this one for modes that make their own
  bool ignores_endpoints = false;     // planned and evaluated with start and end free
  bool is_default = false;            // the mode used when none is given (exactly one)
  ScenarioFromRunner plan_from = nullptr;  // a `plan` mode that also accepts a starting plan
  bool takes_initial_plan() const { return improve != nullptr; }
};

// Every mode, in the order the lists show them.
const std::vector<ModeInfo>& mode_table();
const ModeInfo& mode_info(PlanMode mode);
PlanMode default_plan_mode();

std::string to_string(PlanMode mode);
// Throws InputError naming "mode" and listing the valid names.
PlanMode parse_plan_mode(const std::string& name);
// The names joined by `separator`, e.g. mode_names("|") = "ao|trajectory|...".
std::string mode_names(const std::string& separator);
// The endpoint rule, asked of the table everywhere: a mode that ignores_endpoints (static, ferry)
// plans its own route, so it cannot plan from where a UAV already is. Throws InputError
// "<field>: <mode> ignores the start, so it cannot <purpose>; use <the other modes>".
void require_plans_from_start(PlanMode mode, const std::string& field, const std::string& purpose);
// The README's mode table (Markdown), one row per mode.
std::string mode_table_markdown();

}  // namespace uav_relay_planner
