#include "uav_relay_planner/solve_result.h"

namespace uav_relay_planner {

std::string to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::kConverged: return "converged";
    case SolveStatus::kMaxIterations: return "max_iterations";
    case SolveStatus::kTimeLimit: return "time_limit";
    case SolveStatus::kSolverFailure: return "solver_failure";
    case SolveStatus::kCancelled: return "cancelled";
    case SolveStatus::kInfeasible: return "infeasible";
  }
  return "unknown";
}

}  // namespace uav_relay_planner
