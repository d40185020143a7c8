// How hard to search: iteration caps, tolerances, limits, and the OMPL initial-path settings.
// Plain data with a default per field; validate() names the field and the rule.
#pragma once

#include <functional>
#include <string>

namespace uav_relay_planner {

struct InitialPathOptions {
  std::string planner = "rrtstar";  // "rrtstar" or "prmstar" (asymptotically optimal)
  double time_budget_s = 5.0;       // OMPL planning wall-time budget [s] (a safety net: see below)
  int max_iterations = 3000;        // planner iterations cap (~0.2 s); the usual stop, which with a
                                    // seed makes runs repeatable (a stop on time would not be)
  unsigned seed = 1;                // RNG seed of sampler, planner and simplifier; 0 = random
  double simplify_time_s = 0.1;     // path simplification budget [s]; 0 = none; with a seed the
                                    // simplification is a fixed amount of work (simplifyMax) instead
};

// Throws InputError naming the field ("initial_path.<name>") and the rule.
void validate(const InitialPathOptions& options);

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

}  // namespace uav_relay_planner
