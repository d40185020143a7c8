// The paper's convex trajectory subproblem (convex_approx) around the current trajectory, powers
// fixed: variables q[n] (km), slacks eps[n] (Bob) and tau_k[n] (each Eve) in km^2, each
// receiver's rate (epigraph in its slack), the
// epigraph t[n] of max_k R_e,k when K > 1, and one linear causality buffer per receiver. Bounds (lb_a), (lb_b),
// (lb2_a), (lb2_b) are global, so every solution is feasible for the true problem and its true
// secrecy rate is at least the subproblem optimum, which is at least the current rate.
#pragma once

#include <vector>

#include "uav_relay_planner/nlp/problem.h"
#include "uav_relay_planner/model/plan.h"
#include "uav_relay_planner/problems/causality_block.h"
#include "uav_relay_planner/variables/variable_sets.h"
#include "uav_relay_planner/model/scenario.h"

namespace uav_relay_planner {

// With energy_price > 0 the objective also holds - (energy_price / N) times the convex upper bound
// of the propulsion energy (families/energy_bound.h, exact at the current plan): the trajectory
// step of Dinkelbach's parametric problem, secrecy sum - energy_price * E [J] (rotary wing only;
// InputError otherwise).
class TrajectoryProblem {
 public:
  TrajectoryProblem(const Scenario& scenario, const Plan& current, double energy_price = 0.0);
  const nlp::Problem& problem() const { return problem_; }
  // Current plan with the positions replaced by those in x.
  Plan to_plan(const std::vector<double>& x) const;

 private:
  void add_slacks();
  void add_reception_rates();
  std::vector<int> add_receiver_rates(const std::string& name, const Vec3& receiver, const std::vector<int>& slack);
  void add_objective();
  void add_energy_price(double price);
  void add_causality();

  Scenario scenario_;               // copies: the problem outlives nothing it was built from
  Plan current_;
  int slots_;
  nlp::Problem problem_;
  PositionSet positions_;
  std::vector<int> bob_slack_;      // eps[n] variable or -1 where the relay is silent
  std::vector<std::vector<int>> eve_slack_;  // [k][n]
  std::vector<Expression> reception_;  // R_r^lb(q[n]), empty where the source is silent
  std::vector<int> bob_rate_;       // v[n] >= R_b(eps[n]), or -1
  std::vector<std::vector<int>> eve_rate_;  // [k][n]: v >= R_e,k(tau_k[n]), or -1
};

}  // namespace uav_relay_planner
