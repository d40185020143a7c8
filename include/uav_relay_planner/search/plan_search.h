// The state of one planning run: the current (best feasible) plan, its history, the limits.
// Each step solves one convex subproblem around the current plan and keeps the candidate only if
// the evaluator finds it feasible and its true secrecy rate is not lower (monotone by design).
#pragma once

#include <limits>
#include <string>

#include "uav_relay_planner/families/subproblem.h"
#include "uav_relay_planner/nlp/ipopt_solver.h"
#include "uav_relay_planner/model/planner_options.h"
#include "uav_relay_planner/problems/power_problem.h"
#include "uav_relay_planner/search/run_context.h"
#include "uav_relay_planner/solve_result.h"

namespace uav_relay_planner {

enum class StepOutcome {
  kImproved,   // candidate accepted, rate rose by at least the relative tolerance
  kStalled,    // accepted with a tiny gain, or rejected as not better: the stage has converged
  kFailed,     // no feasible plan: the subproblem failed and feasibility could not be restored
  kStopped,    // time limit or cancellation
};

class PlanSearch {
 public:
  // `run` is the planning run this search is part of: its clock, cancellation and progress
  // callback (rows go to run.progress()). The search stops when the run should stop.
  PlanSearch(const Scenario& scenario, const PlannerOptions& options, const RunContext& run);

  // Restricts the power stage to the given slots (before start()).
  void set_power_mask(PowerMask mask) { power_mask_ = std::move(mask); }
  // Prices the propulsion energy: every step then maximises, and accepts by, the value
  // guaranteed secrecy sum - price * propulsion_energy_j [bits/Hz summed over slots, per J] instead
  // of the rate alone (Dinkelbach's parametric problem, modes/energy_efficiency.h). The power step
  // is unchanged (the energy does not depend on the powers); the trajectory SCP gets the convex
  // energy bound of families/energy_bound.h (rotary wing). 0 = the secrecy rate (the default).
  // Before start().
  void set_energy_price(double price) { energy_price_ = price; }
  // Records the starting plan as history row 0. Throws InputError naming the field when its
  // shape is wrong or a value is not finite (a warm start may be a user's plan).
  void start(const Plan& initial);
  StepOutcome step(Subproblem stage, int outer, int inner);
  // Runs up to `max_steps` steps of one stage; returns the last outcome.
  StepOutcome run_stage(Subproblem stage, int outer, int max_steps);
  bool current_feasible() const { return evaluation_.feasible; }
  double current_rate() const { return evaluation_.guaranteed_secrecy_rate_bits_per_hz; }
  // What the steps maximise: the rate, less the priced energy (set_energy_price).
  double current_value() const { return value(evaluation_); }
  // Gains are relative to this: |current_rate()| (at least 1e-9), also with a price (the value
  // itself is near 0 at a Dinkelbach step's start).
  double gain_scale() const;
  bool out_of_time() const;       // the run's time limit reached or the run cancelled
  bool cancelled() const;         // a progress callback or options.stop_requested asked to stop
  SolveResult finish(SolveStatus status, const std::string& message);
  // Maps a stage's last outcome to the run's status and message (`prefix`, if given, leads the
  // message); `hit_cap` = the iteration cap ended a run that was still improving.
  SolveResult finish(StepOutcome outcome, bool hit_cap, const std::string& prefix = "");

 private:
  void record(const std::string& stage, int outer, int inner, int ipopt_iterations);
  bool accept(const Plan& candidate, Evaluation& candidate_eval) const;
  double value(const Evaluation& e) const;
  bool restore_feasibility(int outer);
  void make_joint_candidate_feasible(Plan& candidate) const;
  nlp::IpoptOptions ipopt_options() const;

  const Scenario& scenario_;
  PlannerOptions options_;
  RunContext run_;
  Plan plan_;
  Evaluation evaluation_;
  SolveResult result_;
  PowerMask power_mask_;
  nlp::NlpIterate warm_[kSubproblemCount];  // last solution of each stage
  // Relative gain of each stage's last accepted step (infinite before the first one from a
  // feasible plan); sets the stage's next Ipopt tolerance (inexact steps, plan_search.cpp).
  double last_gain_[kSubproblemCount] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                          std::numeric_limits<double>::infinity()};
  std::string last_failure_;  // what the last failed subproblem reported
  int failed_subproblems_ = 0;
  double energy_price_ = 0.0;
};

}  // namespace uav_relay_planner
