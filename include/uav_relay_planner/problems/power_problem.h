// One difference-of-concave step of the power allocation with the trajectory fixed.
// Variables: source power u_s[n] = ps/Ps (n = 1..N-1) and relay power u_r[n] = pr/Pr (n = 2..N) in
// budget units, the epigraph t[n] of max_k (linearised R_e,k) when K > 1, and one causality buffer
// per receiver. The concave terms that break convexity (R_e,k in the objective; R_b and R_e,k on
// the outflow side of causality) are replaced by their tangents at the current powers, which bound
// them from above: every solution is feasible for the true problem and does not lower the rate.
#pragma once

#include <vector>

#include "uav_relay_planner/nlp/problem.h"
#include "uav_relay_planner/model/plan.h"
#include "uav_relay_planner/model/scenario.h"
#include "uav_relay_planner/variables/variable_sets.h"

namespace uav_relay_planner {

class PowerProblem {
 public:
  PowerProblem(const Scenario& scenario, const Plan& current, const PowerMask& mask = {});
  const nlp::Problem& problem() const { return problem_; }
  Plan to_plan(const std::vector<double>& x) const;

 private:
  void add_objective();
  void add_causality();

  Scenario scenario_;  // copies: the problem outlives nothing it was built from
  Plan current_;
  int slots_;
  std::vector<double> relay_snr_, bob_snr_;   // per unit budget: P g0 / d^2
  std::vector<std::vector<double>> eve_snr_;  // [k][n]
  nlp::Problem problem_;
  PowerSet source_, relay_;
};

}  // namespace uav_relay_planner
