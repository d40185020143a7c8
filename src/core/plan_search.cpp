#include "uav_relay_planner/plan_search.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "uav_relay_planner/initial_plan.h"
#include "uav_relay_planner/problems/joint_problem.h"
#include "uav_relay_planner/problems/power_problem.h"
#include "uav_relay_planner/problems/trajectory_problem.h"

namespace uav_relay_planner {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

const char* stage_name(Stage stage) {
  switch (stage) {
    case Stage::kPower: return "power";
    case Stage::kTrajectory: return "trajectory";
    case Stage::kJoint: return "joint";
  }
  return "unknown";
}

struct Candidate {
  Plan plan;
  nlp::NlpResult nlp;
};

// `warm` holds the previous solution of the same stage; its multipliers seed Ipopt when the
// layout is unchanged (same active slots), which cuts the iterations of late SCP/DC steps.
template <typename Subproblem, typename... Extra>
Candidate solve_subproblem(const Scenario& scenario, const Plan& current, nlp::IpoptOptions options,
                           nlp::NlpIterate& warm, const Extra&... extra) {
  const Subproblem sub(scenario, current, extra...);
  Candidate c;
  const bool same_layout = warm.x.size() == static_cast<size_t>(sub.problem().num_variables()) &&
                           warm.lambda.size() == static_cast<size_t>(sub.problem().num_rows());
  options.warm_start = options.warm_start && same_layout;
  c.nlp = nlp::solve(sub.problem(), options, options.warm_start ? &warm : nullptr);
  if (c.nlp.usable()) warm = c.nlp.solution;
  c.plan = sub.to_plan(c.nlp.solution.x);
  return c;
}

// Inexact steps: a stage whose last step still raised the rate by a relative gain g solves its
// next subproblem only to Ipopt tolerance clamp(kInexactFactor * g, ipopt_tolerance, kLooseTolerance).
// Far from convergence the linearisation moves a lot between steps and a tight solve is wasted;
// as the gains shrink towards the AO's stopping test the tolerance tightens to ipopt_tolerance.
// Measured on the paper scenario (AO, mu_strategy monotone): N = 200: 644 -> 185 Ipopt iterations,
// N = 800: 672 -> 184, the final rate within 0.01 % (higher at N = 800).
constexpr double kInexactFactor = 1e-2;
constexpr double kLooseTolerance = 1e-4;

int stage_index(Stage stage) { return stage == Stage::kPower ? 0 : stage == Stage::kTrajectory ? 1 : 2; }

}  // namespace

PlanSearch::PlanSearch(const Scenario& scenario, const PlannerOptions& options, const ProgressCallback& progress)
    : scenario_(scenario), options_(options), progress_(progress), started_(std::chrono::steady_clock::now()) {}

double PlanSearch::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
}

bool PlanSearch::out_of_time() const {
  return cancelled_ || (options_.time_limit_s > 0.0 && elapsed_s() >= options_.time_limit_s);
}

nlp::IpoptOptions PlanSearch::ipopt_options() const {
  nlp::IpoptOptions o;
  o.max_iterations = options_.ipopt_max_iterations;
  o.tolerance = options_.ipopt_tolerance;
  o.print_level = options_.ipopt_print_level;
  o.warm_start = options_.warm_start;
  if (options_.time_limit_s > 0.0) {
    o.should_stop = [this] { return out_of_time(); };
  }
  return o;
}

void PlanSearch::record(const std::string& stage, int outer, int inner, int ipopt_iterations) {
  IterateRecord r;
  r.outer = outer;
  r.inner = inner;
  r.stage = stage;
  r.secrecy_rate_bits_per_hz = evaluation_.secrecy_rate_bits_per_hz;
  r.avg_secrecy_rate_bps_hz = evaluation_.avg_secrecy_rate_bps_hz;
  r.max_violation = evaluation_.max_violation;
  r.feasible = evaluation_.feasible;
  r.ipopt_iterations = ipopt_iterations;
  r.elapsed_s = elapsed_s();
  result_.history.push_back(r);
  if (options_.keep_iterate_plans) result_.iterate_plans.push_back(plan_);
  result_.ipopt_iterations += ipopt_iterations;
  if (progress_ && !progress_(r)) cancelled_ = true;
}

void PlanSearch::start(const Plan& initial) {
  plan_ = initial;
  evaluation_ = evaluate(scenario_, plan_);
  record("initial", 0, 0, 0);
}

bool PlanSearch::accept(const Plan& candidate, Evaluation& candidate_eval) const {
  try {
    candidate_eval = evaluate(scenario_, candidate);
  } catch (const InputError&) {  // NaN from a failed solve
    return false;
  }
  if (!candidate_eval.feasible) return false;
  return !evaluation_.feasible || candidate_eval.secrecy_rate_bits_per_hz >= evaluation_.secrecy_rate_bits_per_hz;
}

// Ipopt's own tolerance leaves the joint solution's causality violated by ~1e-6 relative:
// scaling the relay power down by the least factor that restores it loses almost no rate.
void PlanSearch::make_joint_candidate_feasible(Plan& candidate) const {
  try {
    if (!evaluate(scenario_, candidate).feasible) scale_relay_power_to_feasible(scenario_, candidate);
  } catch (const InputError&) {  // non-finite values: accept() rejects the candidate
  }
}

bool PlanSearch::restore_feasibility(int outer) {
  scale_relay_power_to_feasible(scenario_, plan_);
  evaluation_ = evaluate(scenario_, plan_);
  record("restore", outer, 0, 0);
  return evaluation_.feasible;
}

StepOutcome PlanSearch::step(Stage stage, int outer, int inner) {
  if (out_of_time()) return StepOutcome::kStopped;
  // A DC step keeps feasibility only from a feasible point (its tangents are exact there), so
  // the power stage starts by scaling the relay power down; the paper's SCP starts as it is.
  if (stage == Stage::kPower && !evaluation_.feasible && !restore_feasibility(outer)) return StepOutcome::kFailed;
  nlp::IpoptOptions options = ipopt_options();
  // Measured at N = 200: PORD factors the power step's KKT systems 4x faster than the automatic
  // choice, which is better for the trajectory step at large N.
  if (stage == Stage::kPower) options.mumps_pivot_order = 4;
  const double last_gain = last_gain_[stage_index(stage)];
  if (stage != Stage::kJoint)
    options.tolerance = std::clamp(kInexactFactor * last_gain, options_.ipopt_tolerance,
                                   std::max(options_.ipopt_tolerance, kLooseTolerance));
  Candidate c;
  switch (stage) {
    case Stage::kPower: c = solve_subproblem<PowerProblem>(scenario_, plan_, options, warm_[0], power_mask_); break;
    case Stage::kTrajectory: c = solve_subproblem<TrajectoryProblem>(scenario_, plan_, options, warm_[1]); break;
    case Stage::kJoint:
      // Nonconvex: the exact Hessian, inertia corrections allowed, a longer leash.
      options.convex = false;
      options.warm_start = false;
      options.mu_strategy = "adaptive";  // the setting the joint step was tuned and measured with
      options.max_iterations = 3 * options.max_iterations;
      c = solve_subproblem<JointProblem>(scenario_, plan_, options, warm_[2]);
      make_joint_candidate_feasible(c.plan);
      break;
  }
  Evaluation candidate_eval;
  if (!accept(c.plan, candidate_eval)) {
    result_.ipopt_iterations += c.nlp.iterations;
    if (c.nlp.status == nlp::NlpStatus::kStopped) return StepOutcome::kStopped;
    last_failure_ = std::string(stage_name(stage)) + " subproblem at outer iteration " + std::to_string(outer) +
                    ": Ipopt " + nlp::to_string(c.nlp.status) + " after " + std::to_string(c.nlp.iterations) +
                    " iterations, candidate " + (candidate_eval.feasible ? "not better" : "infeasible (" + candidate_eval.violations.worst() + ")");
    // From an infeasible start a subproblem may be unsolvable: make the start feasible and go on.
    if (!evaluation_.feasible) return restore_feasibility(outer) ? StepOutcome::kImproved : StepOutcome::kFailed;
    // From a feasible plan a failed subproblem only means this stage cannot improve it further;
    // the plan stays, and the failure is reported in the result's message.
    if (!c.nlp.usable()) ++failed_subproblems_;
    return StepOutcome::kStalled;
  }
  const bool was_feasible = evaluation_.feasible;
  const double before = evaluation_.secrecy_rate_bits_per_hz;
  plan_ = std::move(c.plan);
  evaluation_ = std::move(candidate_eval);
  record(stage_name(stage), outer, inner, c.nlp.iterations);
  if (cancelled_) return StepOutcome::kStopped;
  const double gain = evaluation_.secrecy_rate_bits_per_hz - before;
  last_gain_[stage_index(stage)] = was_feasible ? gain / std::max(std::abs(before), 1e-9) : kInf;
  if (!was_feasible || gain > options_.relative_tolerance * std::max(std::abs(before), 1e-9))
    return StepOutcome::kImproved;
  return StepOutcome::kStalled;
}

StepOutcome PlanSearch::run_stage(Stage stage, int outer, int max_steps) {
  StepOutcome outcome = StepOutcome::kStalled;
  for (int inner = 1; inner <= max_steps; ++inner) {
    outcome = step(stage, outer, inner);
    if (outcome != StepOutcome::kImproved) break;
  }
  return outcome;
}

SolveResult PlanSearch::finish(StepOutcome outcome, bool hit_cap, const std::string& prefix) {
  const std::string lead = prefix.empty() ? "" : prefix + "; ";
  switch (outcome) {
    case StepOutcome::kStopped:
      return cancelled_ ? finish(SolveStatus::kCancelled, lead + "cancelled; best feasible plan returned")
                        : finish(SolveStatus::kTimeLimit, lead + "time limit reached; best feasible plan returned");
    case StepOutcome::kFailed:
      return finish(SolveStatus::kSolverFailure, lead + "no feasible plan could be reached");
    default:
      break;
  }
  if (hit_cap) return finish(SolveStatus::kMaxIterations, lead + "iteration cap reached; best feasible plan returned");
  return finish(SolveStatus::kConverged, lead + "converged");
}

SolveResult PlanSearch::finish(SolveStatus status, const std::string& message) {
  if (!evaluation_.feasible) {
    status = SolveStatus::kInfeasible;
  }
  result_.plan = plan_;
  result_.evaluation = evaluation_;
  result_.status = status;
  result_.message = message;
  if (failed_subproblems_ > 0)
    result_.message += "; " + std::to_string(failed_subproblems_) + " subproblem(s) failed, last: " + last_failure_;
  result_.solve_time_s = elapsed_s();
  result_.iterations = 0;
  for (const IterateRecord& r : result_.history) result_.iterations = std::max(result_.iterations, r.outer);
  return result_;
}

}  // namespace uav_relay_planner
