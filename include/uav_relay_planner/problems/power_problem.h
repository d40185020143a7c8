// One difference-of-concave step of the power allocation with the trajectory fixed.
// Variables: source power u_s[n] = ps/Ps (n = 1..N-1) and relay power u_r[n] = pr/Pr (n = 2..N) in
// budget units, the epigraph t[n] of max_k (linearised R_e,k) when K > 1, and one causality buffer
// per receiver. The concave terms that break convexity (R_e,k in the objective; R_b and R_e,k on
// the outflow side of causality) are replaced by their tangents at the current powers, which bound
// them from above: every solution is feasible for the true problem and does not lower the rate.
#pragma once

#include <vector>

#include "uav_relay_planner/nlp/problem.h"
#include "uav_relay_planner/plan.h"
#include "uav_relay_planner/scenario.h"

namespace uav_relay_planner {

// Slots where a transmitter may send; empty = every active slot (used by data ferrying, where
// nothing is sent while the UAV flies between the hover points).
struct PowerMask {
  std::vector<bool> source_may_send;  // per slot, size N or empty
  std::vector<bool> relay_may_send;   // per slot, size N or empty
};

class PowerProblem {
 public:
  PowerProblem(const Scenario& scenario, const Plan& current, const PowerMask& mask = {});
  const nlp::Problem& problem() const { return problem_; }
  Plan to_plan(const std::vector<double>& x) const;

 private:
  void add_powers();
  void add_budgets();
  void add_objective();
  void add_causality();

  const Scenario& scenario_;
  const Plan& current_;
  const PowerMask& mask_;
  int slots_;
  int first_relay_;  // first slot the relay may send in (Scenario::first_relay_slot)
  std::vector<double> relay_snr_, bob_snr_;   // per unit budget: P g0 / d^2
  std::vector<std::vector<double>> eve_snr_;  // [k][n]
  nlp::Problem problem_;
  int source_ = 0;  // u_s[n] = source_ + n, n = 0..N-2
  int relay_ = 0;   // u_r[n] = relay_index(n), n = first_relay_..N-1
  int relay_index(int n) const { return relay_ + n - first_relay_; }
};

}  // namespace uav_relay_planner
