// What every solver returns: the plan, its evaluation, a status and the iterate history.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/model/plan.h"

namespace uav_relay_planner {

enum class SolveStatus {
  kConverged,      // relative improvement fell below the tolerance
  kMaxIterations,  // iteration cap reached; plan is the best feasible iterate
  kTimeLimit,      // time limit reached; plan is the best feasible iterate
  kSolverFailure,  // a subproblem failed; plan is the last feasible iterate
  kCancelled,      // the caller asked to stop; plan is the best feasible iterate
  kInfeasible,     // no feasible plan was found at all
};

std::string to_string(SolveStatus status);

// One row of the history: an iterate after an inner step of a stage.
struct IterateRecord {
  int outer = 0;           // AO iteration (0 = initial plan)
  int inner = 0;           // inner iteration within the stage
  std::string stage;       // "initial", "power", "trajectory", ...
  std::string member;      // who computed it: the mode ("ao", "joint", ...) or, in best, the
                           // portfolio member ("ao", "static", "continuation", ...)
  double secrecy_rate_bits_per_hz = 0.0;
  double avg_secrecy_rate_bps_hz = 0.0;
  double max_violation = 0.0;
  bool feasible = false;
  int ipopt_iterations = 0;
  double elapsed_s = 0.0;  // since the solve started
};

// The row of an iterate judged by `e` (its guaranteed rate: the one every search maximises).
IterateRecord iterate_record(int outer, int inner, const std::string& stage, const Evaluation& e,
                             int ipopt_iterations, double elapsed_s);

// Called after every iterate; return false to cancel the solve.
using ProgressCallback = std::function<bool(const IterateRecord&)>;

struct SolveResult {
  Plan plan;
  Evaluation evaluation;
  SolveStatus status = SolveStatus::kInfeasible;
  std::string message;                 // human-readable detail of the status
  std::vector<IterateRecord> history;  // first row = the initial plan
  std::vector<Plan> iterate_plans;     // plan of each history row, if keep_iterate_plans
  int iterations = 0;                  // outer iterations completed
  int ipopt_iterations = 0;            // summed over all subproblems
  double solve_time_s = 0.0;
  bool success() const { return evaluation.feasible && status != SolveStatus::kInfeasible; }
};

}  // namespace uav_relay_planner
