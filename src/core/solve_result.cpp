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

IterateRecord iterate_record(int outer, int inner, const std::string& stage, const Evaluation& e,
                             int ipopt_iterations, double elapsed_s) {
  IterateRecord r;
  r.outer = outer;
  r.inner = inner;
  r.stage = stage;
  r.secrecy_rate_bits_per_hz = e.guaranteed_secrecy_rate_bits_per_hz;
  r.avg_secrecy_rate_bps_hz = e.avg_guaranteed_secrecy_rate_bps_hz;
  r.max_violation = e.max_violation;
  r.feasible = e.feasible;
  r.ipopt_iterations = ipopt_iterations;
  r.elapsed_s = elapsed_s;
  return r;
}

}  // namespace uav_relay_planner
