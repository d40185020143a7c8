#include "uav_relay_planner/search/plan_search.h"

#include <algorithm>
#include <cstring>
#include <optional>
#include <cmath>
#include <limits>

#include "uav_relay_planner/search/repair.h"
#include "uav_relay_planner/problems/joint_problem.h"
#include "uav_relay_planner/problems/power_problem.h"
#include "uav_relay_planner/problems/trajectory_problem.h"

namespace uav_relay_planner {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Candidate {
  Plan plan;
  nlp::NlpResult nlp;
  bool inexact = false;  // solved to a looser tolerance than ipopt_tolerance
};

// `warm` holds the previous solution of the same stage; its multipliers seed Ipopt when the
// layout is unchanged (same active slots), which cuts the iterations of late SCP/DC steps.
//
// Inexact steps. Far from convergence the linearisation moves a lot between steps and a tight
// solve is wasted, so a step whose expected gain is G (the stage's last relative gain times the
// current average secrecy rate, in the objective's units) is solved to the Ipopt tolerance
//   clamp(factor * G / m, ipopt_tolerance, kLooseTolerance),   m = rows + variables,
// with factor = kInexactFactor first. An interior point stopped at tolerance tol keeps a duality
// gap of order m * tol (every complementarity product ~ tol), so a loose step can end below its
// start (the gap outweighs the gain); such a step is solved again with factor = kRetryFactor
// (gap of the order of the gain). As the gains shrink the tolerance tightens towards
// ipopt_tolerance. Measured on the paper scenario (AO, mu_strategy monotone), Ipopt iterations with
// ipopt_tolerance for every step -> inexact: N = 200: 644 -> 210, N = 800: 672 -> 338; the final
// rate was equal or higher at every N from 100 to 3200. Without the m in the tolerance, every
// power step from outer iteration 8 on at N = 3200 was feasible but worse than its start.
constexpr double kInexactFactor = 20.0;
constexpr double kRetryFactor = 1.0;
constexpr double kLooseTolerance = 1e-4;

template <typename SubproblemNlp, typename... Extra>
Candidate solve_subproblem(const Scenario& scenario, const Plan& current, nlp::IpoptOptions options,
                           double expected_gain, double factor, nlp::NlpIterate& warm, const Extra&... extra) {
  const SubproblemNlp sub(scenario, current, extra...);
  Candidate c;
  if (expected_gain >= 0.0) {
    const double floor = options.tolerance;
    const double m = sub.problem().num_rows() + sub.problem().num_variables();
    options.tolerance = std::clamp(factor * expected_gain / m, floor, std::max(floor, kLooseTolerance));
    c.inexact = options.tolerance > floor;
  }
  const bool same_layout = warm.x.size() == static_cast<size_t>(sub.problem().num_variables()) &&
                           warm.lambda.size() == static_cast<size_t>(sub.problem().num_rows());
  options.warm_start = options.warm_start && same_layout;
  c.nlp = nlp::solve(sub.problem(), options, options.warm_start ? &warm : nullptr);
  if (c.nlp.usable()) warm = c.nlp.solution;
  c.plan = sub.to_plan(c.nlp.solution.x);
  return c;
}

// The joint NLP in trust regions (issue 21 item 4). Solved over the whole plane from an AO plan,
// the nonconvex problem is chaotic: on config/paper.yaml inputs perturbed by 1e-12 took 700 to
// 3200 Ipopt iterations and some wandered to the iteration cap, ending at the AO plan's rate.
// Each solve here keeps every position within `radius` of the plan it starts from, so Ipopt meets
// a small, nearly convex piece of the problem; the radius doubles while the solution ends on the
// box (the optimum lies farther) and is quartered when a solve brings no gain or stops at its cap.
// A converged solution inside its box is a local optimum of the whole problem: the box constrains
// nothing there. `value_of` makes a candidate feasible and rates it (nullopt: infeasible).
constexpr double kJointMinTrustRadius_m = 1.0;
constexpr int kJointTrustSolves = 16;
constexpr int kJointBoxIterations = 400;  // one box solve's cap: a box that wanders is shrunk

// First and largest box radius. With both endpoints fixed the path is pinned at its ends, and
// 50 m -> 100 m -> 200 m boxes converge in the same iterations every time (paper.yaml,
// paper_obstacles.yaml; issue 21 item 4's test). With a free endpoint the whole path may slide
// and a box holds more of the nonconvexity: measured on paper_free.yaml (10 seeds of 1e-12
// perturbations, Release and clang sanitizer builds), a first box of 50 m from the AO plan took
// 160..399 Ipopt iterations or its whole 400-iteration cap (Ipopt creeping under a large inertia
// correction; for how long, the last bits decide), one of 25 m 99..382, one of 12.5 m 109 in every
// run. So free endpoints start at 12.5 m and grow to at most 50 m (the 50 m boxes still hit their
// cap in 1 of 11 runs with gcc and 4 of 11 with clang; the loop below recovers from those in
// about 270 iterations). At most 25 m held too, but cost more and fell short at T = 160 s.
struct TrustRadii {
  double first_m, max_m;
};
TrustRadii joint_trust_radii(const Scenario& scenario) {
  const bool endpoints_fixed = scenario.start.has_value() && scenario.end.has_value();
  return endpoints_fixed ? TrustRadii{50.0, 800.0} : TrustRadii{12.5, 50.0};
}

// The largest per-axis move of any slot's position from `from` to `to`, in m.
double max_position_change_m(const Plan& from, const Plan& to) {
  double moved_m = 0.0;
  for (int n = 0; n < from.slots(); ++n)
    moved_m = std::max(moved_m, (to.position(n) - from.position(n)).lpNorm<Eigen::Infinity>());
  return moved_m;
}

template <typename ValueOf>
Candidate solve_joint_in_trust_regions(const Scenario& scenario, const Plan& start, const nlp::IpoptOptions& options,
                                       double factor, nlp::NlpIterate& warm, double gain_tolerance,
                                       const ValueOf& value_of) {
  const TrustRadii radii = joint_trust_radii(scenario);
  double radius = radii.first_m;
  Plan at = start;
  std::optional<double> at_value = value_of(at);
  std::optional<Candidate> best;
  Candidate last;
  int iterations = 0;
  // The solves share the one solve's iteration cap, so a poor start costs no more than before.
  for (int k = 0; k < kJointTrustSolves && radius >= kJointMinTrustRadius_m && iterations < options.max_iterations; ++k) {
    nlp::IpoptOptions box_options = options;
    box_options.max_iterations = std::min(kJointBoxIterations, options.max_iterations - iterations);
    last = solve_subproblem<JointProblem>(scenario, at, box_options, -1.0, factor, warm, radius);
    iterations += last.nlp.iterations;
    if (last.nlp.status == nlp::NlpStatus::kStopped) break;
    const std::optional<double> v = value_of(last.plan);
    const double needed = at_value ? *at_value + gain_tolerance * std::max(std::abs(*at_value), 1e-9) : -kInf;
    const bool gained = v && *v > needed;
    const double moved_m = max_position_change_m(at, last.plan);
    if (gained) {
      at = last.plan;
      at_value = v;
      best = last;
    }
    // A solve stopped at its cap (or failed) is no optimum, better or not: where it ended says
    // nothing about the box binding, so it neither ends the loop nor earns a larger box (taken as
    // converged, such a stop inside its box once ended paper_free.yaml at 2.2426 for 2.2669).
    const bool converged = last.nlp.usable();
    if (!gained || !converged) {
      radius /= 4.0;
      continue;
    }
    if (moved_m < 0.999 * radius) break;  // inside its box: the box was not binding
    radius = std::min(2.0 * radius, radii.max_m);
  }
  Candidate out = best ? *best : last;
  out.nlp.iterations = iterations;
  return out;
}

}  // namespace

PlanSearch::PlanSearch(const Scenario& scenario, const PlannerOptions& options, const RunContext& run)
    : scenario_(scenario), options_(options), run_(run) {}

bool PlanSearch::cancelled() const { return run_.cancelled(); }

bool PlanSearch::out_of_time() const { return run_.should_stop(); }

nlp::IpoptOptions PlanSearch::ipopt_options() const {
  nlp::IpoptOptions o;
  o.max_iterations = options_.ipopt_max_iterations;
  o.tolerance = options_.ipopt_tolerance;
  o.print_level = options_.ipopt_print_level;
  o.warm_start = options_.warm_start;
  // Polled once per Ipopt iteration: the run may be stopped from elsewhere (its time limit,
  // stop_requested, a side-by-side start's progress callback).
  o.should_stop = [this] { return out_of_time(); };
  return o;
}

void PlanSearch::record(const std::string& stage, int outer, int inner, int ipopt_iterations) {
  const IterateRecord r = iterate_record(outer, inner, stage, evaluation_, ipopt_iterations, run_.elapsed_s());
  result_.history.push_back(r);
  if (options_.keep_iterate_plans) result_.iterate_plans.push_back(plan_);
  result_.ipopt_iterations += ipopt_iterations;
  run_.report(r);  // a false answer cancels the run
}

void PlanSearch::start(const Plan& initial) {
  validate(scenario_, initial);  // a starting plan may be a user's (a warm start)
  plan_ = initial;
  evaluation_ = evaluate(scenario_, plan_);
  record("initial", 0, 0, 0);
}

bool PlanSearch::accept(const Plan& candidate, Evaluation& candidate_eval) const {
  candidate_eval = evaluate(scenario_, candidate);  // a failed solve's NaN: infeasible, non_finite named
  if (!candidate_eval.feasible) return false;
  return !evaluation_.feasible || value(candidate_eval) >= value(evaluation_);
}

double PlanSearch::value(const Evaluation& e) const {
  if (energy_price_ == 0.0) return e.guaranteed_secrecy_rate_bits_per_hz;
  return e.guaranteed_secrecy_rate_bits_per_hz - energy_price_ * e.propulsion_energy_j;
}

double PlanSearch::gain_scale() const { return std::max(std::abs(current_rate()), 1e-9); }

// Ipopt's own tolerance leaves the joint solution's causality violated by ~1e-6 relative:
// scaling the relay power down by the least factor that restores it loses almost no rate.
void PlanSearch::make_joint_candidate_feasible(Plan& candidate) const {
  const Evaluation e = evaluate(scenario_, candidate);
  // A non-finite candidate has nothing to scale: accept() rejects it.
  if (!e.feasible && e.non_finite.empty()) scale_relay_power_to_feasible(scenario_, candidate);
}

bool PlanSearch::restore_feasibility(int outer) {
  scale_relay_power_to_feasible(scenario_, plan_);
  evaluation_ = evaluate(scenario_, plan_);
  record("restore", outer, 0, 0);
  return evaluation_.feasible;
}

StepOutcome PlanSearch::step(Subproblem stage, int outer, int inner) {
  if (out_of_time()) return StepOutcome::kStopped;
  // A DC step keeps feasibility only from a feasible point (its tangents are exact there), so
  // the power stage starts by scaling the relay power down; the paper's SCP starts as it is.
  if (stage == Subproblem::kPower && !evaluation_.feasible && !restore_feasibility(outer)) return StepOutcome::kFailed;
  nlp::IpoptOptions options = ipopt_options();
  // With MUMPS (not the default LDL^T), measured at N = 200: PORD factors the power step's KKT
  // systems 4x faster than the automatic choice, which is better for the trajectory step at large N.
  if (stage == Subproblem::kPower && options.linear_solver == "mumps") options.mumps_pivot_order = 4;
  const double expected_gain = last_gain_[subproblem_index(stage)] * std::abs(evaluation_.avg_guaranteed_secrecy_rate_bps_hz);
  nlp::NlpIterate& warm = warm_[subproblem_index(stage)];  // the last solution of this subproblem
  auto solve = [&](double factor, double expected_gain, const char* mu_oracle = "quality-function") {
    switch (stage) {
      case Subproblem::kPower:
        return solve_subproblem<PowerProblem>(scenario_, plan_, options, expected_gain, factor, warm, power_mask_);
      case Subproblem::kTrajectory:
        return solve_subproblem<TrajectoryProblem>(scenario_, plan_, options, expected_gain, factor, warm,
                                                   energy_price_);
      case Subproblem::kJoint: break;
    }
    // Nonconvex: the exact Hessian, inertia corrections allowed, a longer leash, the settings
    // it was tuned with.
    nlp::IpoptOptions joint_options = options;
    joint_options.convex = false;
    joint_options.warm_start = false;
    joint_options.mu_strategy = "adaptive";
    joint_options.mu_oracle = mu_oracle;
    joint_options.max_iterations = 3 * options.max_iterations;
    if (std::strcmp(mu_oracle, "probing") != 0) {  // the first attempt; the retry below solves it whole
      auto value_of = [this](Plan& candidate) -> std::optional<double> {
        make_joint_candidate_feasible(candidate);
        const Evaluation e = evaluate(scenario_, candidate);
        if (!e.feasible) return std::nullopt;
        return value(e);
      };
      Candidate joint = solve_joint_in_trust_regions(scenario_, plan_, joint_options, factor, warm,
                                                     options_.relative_tolerance * 1e-2, value_of);
      return joint;
    }
    Candidate joint = solve_subproblem<JointProblem>(scenario_, plan_, joint_options, -1.0, factor, warm);
    make_joint_candidate_feasible(joint.plan);
    return joint;
  };
  Candidate c = solve(kInexactFactor, expected_gain);
  Evaluation candidate_eval;
  bool accepted = accept(c.plan, candidate_eval);
  if (!accepted && c.inexact && c.nlp.usable() && candidate_eval.feasible && evaluation_.feasible) {
    // The loose step ended below its start: its duality gap outweighed the gain. Once more, tighter
    // (with no gain measured yet, e.g. a polish from a near-optimal plan, to ipopt_tolerance).
    result_.ipopt_iterations += c.nlp.iterations;
    c = std::isfinite(expected_gain) ? solve(kRetryFactor, expected_gain) : solve(kRetryFactor, -1.0);
    accepted = accept(c.plan, candidate_eval);
  }
  if (!accepted && stage == Subproblem::kJoint && c.nlp.status != nlp::NlpStatus::kStopped && !out_of_time()) {
    // The nonconvex solve from an AO plan is chaotic over the whole plane (solve_joint_in_trust_regions
    // says why the first attempt uses trust regions). Should those bring no gain, a second attempt
    // solves the whole problem once with the other barrier oracle (Mehrotra probing), which before
    // the trust regions converged on all three paper configs where quality-function had wandered.
    result_.ipopt_iterations += c.nlp.iterations;
    c = solve(kRetryFactor, -1.0, "probing");
    accepted = accept(c.plan, candidate_eval);
  }
  if (!accepted) {
    result_.ipopt_iterations += c.nlp.iterations;
    if (c.nlp.status == nlp::NlpStatus::kStopped) return StepOutcome::kStopped;
    last_failure_ = std::string(to_string(stage)) + " subproblem at outer iteration " + std::to_string(outer) +
                    ": Ipopt " + nlp::to_string(c.nlp.status) + " after " + std::to_string(c.nlp.iterations) +
                    " iterations, candidate " + (candidate_eval.feasible ? "not better" : "infeasible (" + candidate_eval.infeasibility() + ")");
    // From an infeasible start a subproblem may be unsolvable: make the start feasible and go on.
    if (!evaluation_.feasible) return restore_feasibility(outer) ? StepOutcome::kImproved : StepOutcome::kFailed;
    // From a feasible plan a failed subproblem only means this stage cannot improve it further;
    // the plan stays, and the failure is reported in the result's message.
    if (!c.nlp.usable()) ++failed_subproblems_;
    return StepOutcome::kStalled;
  }
  const bool was_feasible = evaluation_.feasible;
  const double before = value(evaluation_), scale = gain_scale();
  plan_ = std::move(c.plan);
  evaluation_ = std::move(candidate_eval);
  record(to_string(stage), outer, inner, c.nlp.iterations);
  if (cancelled()) return StepOutcome::kStopped;
  const double gain = value(evaluation_) - before;
  last_gain_[subproblem_index(stage)] = was_feasible ? gain / scale : kInf;
  if (!was_feasible || gain > options_.relative_tolerance * scale) return StepOutcome::kImproved;
  return StepOutcome::kStalled;
}

StepOutcome PlanSearch::run_stage(Subproblem stage, int outer, int max_steps) {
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
      return cancelled() ? finish(SolveStatus::kCancelled, lead + "cancelled; best feasible plan returned")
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
  result_.solve_time_s = run_.elapsed_s();
  result_.iterations = 0;
  for (const IterateRecord& r : result_.history) result_.iterations = std::max(result_.iterations, r.outer);
  return result_;
}

}  // namespace uav_relay_planner
