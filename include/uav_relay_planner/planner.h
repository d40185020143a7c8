// The one entry point the CLI and the ROS nodes call: scenario + options + mode -> SolveResult.
#pragma once

#include <functional>
#include <string>

#include "uav_relay_planner/initial_path.h"
#include "uav_relay_planner/scenario.h"
#include "uav_relay_planner/solve_result.h"

namespace uav_relay_planner {

enum class PlanMode {
  kAlternating,  // "ao": power DC and trajectory SCP in turn (paper Algorithm 1)
  kTrajectory,   // "trajectory": SCP with the equal initial power kept (paper Sec. V-A)
  kPower,        // "power": DC power allocation on the initial trajectory
  kStatic,       // "static": best fixed hover point, DC power there (baseline; ignores start/end)
  kFerry,        // "ferry": hover over Alice, fly to Bob, hover over Bob (baseline; ignores start/end)
  kJoint,        // "joint": AO, then the full nonconvex problem (Ipopt) from the AO plan; the better wins
  kBest,         // "best" (default): the best feasible plan of a portfolio of all of these (best_plan.h)
};

// The mode of relay_plan, relay_bench and the ROS request's empty mode.
constexpr PlanMode kDefaultPlanMode = PlanMode::kBest;

std::string to_string(PlanMode mode);
PlanMode parse_plan_mode(const std::string& name);  // throws InputError naming "mode"

struct PlannerOptions {
  int max_outer_iterations = 30;        // AO iterations cap
  int max_inner_iterations = 30;        // SCP / DC iterations per stage cap
  int inner_iterations_per_outer = 1;   // steps of each stage per AO iteration
  double relative_tolerance = 1e-4;     // stop when (Rs_new - Rs_old)/|Rs_old| below this
  int ipopt_max_iterations = 500;       // cap for one convex subproblem
  double ipopt_tolerance = 1e-8;        // Ipopt tol for one subproblem
  int ipopt_print_level = 0;            // 0 = silent .. 12
  bool warm_start = true;               // seed Ipopt with the previous step's multipliers
  int starts = 0;                       // initial plans to try, best kept (multi_start_plans);
                                        // 0 = 2 with both endpoints free, else 1
  double time_limit_s = 0.0;            // 0 = none; else stop with the best feasible plan; covers
                                        // the whole plan_relay() run, OMPL path planning included
  std::function<bool()> stop_requested; // polled inside OMPL and every Ipopt iteration; true =
                                        // cancel (like a progress callback returning false); empty = never
  bool verbose = false;                 // progress line per iterate on stderr
  bool keep_iterate_plans = false;      // copy every iterate's plan into SolveResult (figures)
  InitialPathOptions initial_path;      // OMPL initial path, used when no-fly zones exist
};

// Throws InputError naming the option and the rule (initial_path included).
void validate(const PlannerOptions& options);

// The scenario a mode's plan is planned and evaluated on: static and ferry ignore start and end
// (the paper's baselines), so theirs has both free; every other mode's is `scenario` itself.
// Outputs that describe a plan's scenario (files, messages) must use this one.
Scenario scenario_for_mode(const Scenario& scenario, PlanMode mode);

// Validates the scenario and options (InputError), then plans. With no-fly zones or a flight area
// the starting plans come from obstacle_free_start_plans (OMPL); when no path exists the result
// has status kInfeasible and a message naming the cause. Never returns an infeasible plan
// as success(): on solver trouble the best feasible iterate is returned with its status.
SolveResult plan_relay(const Scenario& scenario, const PlannerOptions& options, PlanMode mode,
                       const ProgressCallback& progress = {});

// The same from a given starting plan (e.g. a warm start); InputError if its shape is wrong.
SolveResult plan_relay_from(const Scenario& scenario, const PlannerOptions& options, PlanMode mode,
                            const Plan& initial, const ProgressCallback& progress = {});

}  // namespace uav_relay_planner
