// The one place Ipopt options are set; Ipopt's return status becomes an NlpResult.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "uav_relay_planner/nlp/problem.h"

namespace uav_relay_planner {
namespace nlp {

struct IpoptOptions {
  int max_iterations = 500;        // Ipopt max_iter
  double tolerance = 1e-8;         // Ipopt tol (scaled KKT error)
  double constraint_tolerance = 1e-9;  // Ipopt constr_viol_tol (absolute, rows are normalised)
  double max_cpu_time_s = 1e6;     // Ipopt max_cpu_time
  int print_level = 0;             // Ipopt print_level; 0 = silent
  bool convex = true;              // problem is convex: keep its Hessian PSD (CompiledProblem::hessian)
  bool warm_start = false;         // use the multipliers in the start iterate
  int mumps_pivot_order = 7;       // MUMPS ordering (7 = automatic; 4 = PORD suits the power step)
  // Ipopt mu_strategy. Measured on the paper scenario (AO, N = 800): "monotone" needs 672 Ipopt
  // iterations where "adaptive" (quality-function oracle, several extra solves per iteration)
  // needs 1517, each of them about 1.5x as expensive.
  std::string mu_strategy = "monotone";
  // Ipopt mu_oracle (adaptive mu only): "quality-function" (Ipopt's default) or "probing"
  // (Mehrotra's predictor), the joint NLP's second attempt (PlanSearch::step).
  std::string mu_oracle = "quality-function";
  // KKT solver: "ldl" = our sparse LDL^T (sparse_ldl.h), "mumps" = Debian's MUMPS.
  std::string linear_solver = "ldl";
  std::string derivative_test = "none";  // Ipopt derivative_test: none, first-order, second-order
  std::function<bool()> should_stop;  // polled every Ipopt iteration; true = stop now
};

enum class NlpStatus {
  kSolved,         // Ipopt SUCCESS
  kAcceptable,     // converged to the acceptable tolerance
  kIterationLimit, // max_iter or cpu time reached
  kStopped,        // should_stop asked to stop
  kInfeasible,     // Ipopt found the subproblem locally infeasible
  kFailed,         // anything else (restoration failure, invalid number, ...)
};

std::string to_string(NlpStatus status);

struct NlpIterate {
  std::vector<double> x;
  std::vector<double> lambda;  // row multipliers
  std::vector<double> z_lower, z_upper;  // bound multipliers
};

struct NlpResult {
  NlpStatus status = NlpStatus::kFailed;
  NlpIterate solution;     // Ipopt's final point (also on failure: may be infeasible)
  double objective = 0.0;  // maximised value at solution.x
  int iterations = 0;
  bool usable() const { return status == NlpStatus::kSolved || status == NlpStatus::kAcceptable; }
};

// Maximises problem's objective. `warm` (optional) supplies multipliers when options.warm_start.
// Thread-safe: LDL^T solves (the default) run concurrently; MUMPS solves take turns (the
// sequential MUMPS has global state).
NlpResult solve(const Problem& problem, const IpoptOptions& options, const NlpIterate* warm = nullptr);

}  // namespace nlp
}  // namespace uav_relay_planner
