#include "uav_relay_planner/nlp/ipopt_solver.h"

#include "uav_relay_planner/nlp/sparse_ldl.h"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cmath>
#include <mutex>

namespace uav_relay_planner {
namespace nlp {

namespace {

using Ipopt::Index;
using Ipopt::Number;

constexpr double kBoundRelaxFactor = 1e-8;  // Ipopt's default, set explicitly below

double tighten(double bound, double direction) {
  if (!std::isfinite(bound)) return bound;
  return bound + direction * kBoundRelaxFactor * std::max(1.0, std::abs(bound));
}

// Ipopt minimises; we maximise, so the objective is negated here and only here.
class TnlpAdapter : public Ipopt::TNLP {
 public:
  TnlpAdapter(const Problem& problem, const IpoptOptions& options, const NlpIterate* warm)
      : compiled_(problem), options_(options), warm_(warm) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_hess, IndexStyleEnum& style) override {
    n = compiled_.problem().num_variables();
    m = compiled_.problem().num_rows();
    nnz_jac = compiled_.jacobian_nonzeros();
    nnz_hess = compiled_.hessian_nonzeros();
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    const Problem& p = compiled_.problem();
    std::copy(p.lower().begin(), p.lower().end(), x_l);
    std::copy(p.upper().begin(), p.upper().end(), x_u);
    // Ipopt relaxes every bound by bound_relax_factor before solving; rows are tightened by the
    // same amount here so that its solution meets the rows as written (the evaluator's check).
    for (Index r = 0; r < m; ++r) {
      g_l[r] = tighten(p.rows()[r].lower, +1.0);
      g_u[r] = tighten(p.rows()[r].upper, -1.0);
    }
    (void)n;
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L, Number* z_U, Index m,
                          bool init_lambda, Number* lambda) override {
    const Problem& p = compiled_.problem();
    if (init_x) std::copy(p.start().begin(), p.start().end(), x);
    const bool have_warm = warm_ && static_cast<Index>(warm_->lambda.size()) == m &&
                           static_cast<Index>(warm_->z_lower.size()) == n;
    if (init_z || init_lambda) {
      if (!have_warm) return false;
      if (init_z) {
        std::copy(warm_->z_lower.begin(), warm_->z_lower.end(), z_L);
        std::copy(warm_->z_upper.begin(), warm_->z_upper.end(), z_U);
      }
      if (init_lambda) std::copy(warm_->lambda.begin(), warm_->lambda.end(), lambda);
    }
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& f) override {
    f = -compiled_.objective(x);
    return std::isfinite(f);
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    compiled_.objective_gradient(x, grad);
    for (Index i = 0; i < n; ++i) grad[i] = -grad[i];
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    compiled_.constraints(x, g);
    return true;
  }
  bool eval_jac_g(Index, const Number* x, bool, Index, Index nele, Index* rows, Index* cols, Number* values) override {
    if (!values) {
      std::copy(compiled_.jacobian_rows().begin(), compiled_.jacobian_rows().end(), rows);
      std::copy(compiled_.jacobian_cols().begin(), compiled_.jacobian_cols().end(), cols);
    } else {
      compiled_.jacobian(x, values);
    }
    (void)nele;
    return true;
  }
  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index, const Number* lambda, bool, Index,
              Index* rows, Index* cols, Number* values) override {
    if (!values) {
      std::copy(compiled_.hessian_rows().begin(), compiled_.hessian_rows().end(), rows);
      std::copy(compiled_.hessian_cols().begin(), compiled_.hessian_cols().end(), cols);
    } else {
      compiled_.hessian(x, -obj_factor, lambda, values, options_.convex);
    }
    return true;
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number, Number, Number, Number, Number, Number,
                             Number, Number, Index, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    iterations_ = iter;
    if (options_.should_stop && options_.should_stop()) {
      stopped_ = true;
      return false;
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number* z_L, const Number* z_U,
                         Index m, const Number*, const Number* lambda, Number obj_value, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    result_.solution.x.assign(x, x + n);
    result_.solution.z_lower.assign(z_L, z_L + n);
    result_.solution.z_upper.assign(z_U, z_U + n);
    result_.solution.lambda.assign(lambda, lambda + m);
    result_.objective = -obj_value;
    result_.status = map_status(status);
  }

  NlpResult take_result() {
    result_.iterations = iterations_;
    if (result_.solution.x.empty()) result_.solution.x = compiled_.problem().start();
    return result_;
  }

 private:
  NlpStatus map_status(Ipopt::SolverReturn status) const {
    switch (status) {
      case Ipopt::SUCCESS: return NlpStatus::kSolved;
      case Ipopt::STOP_AT_ACCEPTABLE_POINT: return NlpStatus::kAcceptable;
      case Ipopt::MAXITER_EXCEEDED:
      case Ipopt::CPUTIME_EXCEEDED: return NlpStatus::kIterationLimit;
      case Ipopt::USER_REQUESTED_STOP: return stopped_ ? NlpStatus::kStopped : NlpStatus::kFailed;
      case Ipopt::LOCAL_INFEASIBILITY: return NlpStatus::kInfeasible;
      default: return NlpStatus::kFailed;
    }
  }

  CompiledProblem compiled_;
  IpoptOptions options_;
  const NlpIterate* warm_;
  NlpResult result_;
  int iterations_ = 0;
  bool stopped_ = false;
};

}  // namespace

std::string to_string(NlpStatus status) {
  switch (status) {
    case NlpStatus::kSolved: return "solved";
    case NlpStatus::kAcceptable: return "acceptable";
    case NlpStatus::kIterationLimit: return "iteration_limit";
    case NlpStatus::kStopped: return "stopped";
    case NlpStatus::kInfeasible: return "infeasible";
    case NlpStatus::kFailed: return "failed";
  }
  return "unknown";
}

// Debian's sequential MUMPS keeps global state: two solves at once in one process abort in
// DMUMPS_LOAD_INIT. Only MUMPS solves take this lock. Solves with the package's own LDL^T run
// concurrently: its factor lives in the arrays Ipopt passes and its analysis cache is per thread
// (sparse_ldl.h), and Ipopt 3.11's one mutable global, TaggedObject::unique_tag_, is thread-local
// in Debian's build (readelf: TLS).
// scripts/tsan runs concurrent LDL solves under ThreadSanitizer (README "Concurrency").
std::mutex& mumps_mutex() {
  static std::mutex m;
  return m;
}

NlpResult solve(const Problem& problem, const IpoptOptions& options, const NlpIterate* warm) {
  std::unique_lock<std::mutex> lock(mumps_mutex(), std::defer_lock);
  if (options.linear_solver != "ldl") lock.lock();
  Ipopt::SmartPtr<TnlpAdapter> tnlp = new TnlpAdapter(problem, options, warm);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  Ipopt::OptionsList& opt = *app->Options();
  opt.SetIntegerValue("print_level", options.print_level);
  opt.SetStringValue("sb", "yes");  // no banner
  opt.SetIntegerValue("max_iter", options.max_iterations);
  opt.SetNumericValue("tol", options.tolerance);
  opt.SetNumericValue("acceptable_tol", std::max(1e-6, options.tolerance * 100));
  opt.SetNumericValue("constr_viol_tol", options.constraint_tolerance);
  opt.SetNumericValue("acceptable_constr_viol_tol", options.constraint_tolerance);
  opt.SetNumericValue("max_cpu_time", options.max_cpu_time_s);
  opt.SetStringValue("mu_strategy", options.mu_strategy);
  opt.SetStringValue("mu_oracle", options.mu_oracle);
  opt.SetNumericValue("bound_relax_factor", kBoundRelaxFactor);
  opt.SetStringValue("hessian_approximation", "exact");
  opt.SetStringValue("derivative_test", options.derivative_test);
  if (options.linear_solver == "ldl") {
    install_sparse_ldl();
    opt.SetStringValue("linear_solver", "ma27");  // served by sparse_ldl.cpp
    opt.SetStringValue("linear_system_scaling", "none");
    opt.SetNumericValue("ma27_la_init_factor", 1.0);  // the analysis asks for exactly what it needs
    opt.SetNumericValue("ma27_liw_init_factor", 1.0);
  } else {
    opt.SetStringValue("linear_solver", "mumps");
    // Measured on the paper scenario: MC64 permuting/scaling and the default pivot tolerance made
    // MUMPS reallocate and refactor repeatedly (10x slower) on these banded, well-scaled systems.
    opt.SetIntegerValue("mumps_permuting_scaling", 0);
    opt.SetIntegerValue("mumps_scaling", 0);
    opt.SetNumericValue("mumps_pivtol", 1e-8);
    opt.SetIntegerValue("mumps_pivot_order", options.mumps_pivot_order);
  }
  if (options.warm_start && warm) {
    opt.SetStringValue("warm_start_init_point", "yes");
    opt.SetNumericValue("warm_start_bound_push", 1e-9);
    opt.SetNumericValue("warm_start_mult_bound_push", 1e-9);
    opt.SetNumericValue("mu_init", 1e-6);
  }
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    NlpResult failed;
    failed.solution.x = problem.start();
    return failed;
  }
  app->OptimizeTNLP(tnlp);
  return tnlp->take_result();
}

}  // namespace nlp
}  // namespace uav_relay_planner
