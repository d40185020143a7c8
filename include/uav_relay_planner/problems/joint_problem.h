// The full nonconvex problem (paper (secrecy rate), all constraints) in positions and powers
// together, with the exact rates: no bounds, no linearisation. Solved locally with Ipopt's exact
// Hessian from a warm start (the AO plan); the caller keeps the better of start and result.
#pragma once

#include <vector>

#include "uav_relay_planner/nlp/problem.h"
#include "uav_relay_planner/plan.h"
#include "uav_relay_planner/problems/causality_block.h"
#include "uav_relay_planner/scenario.h"

namespace uav_relay_planner {

class JointProblem {
 public:
  JointProblem(const Scenario& scenario, const Plan& start);
  const nlp::Problem& problem() const { return problem_; }
  Plan to_plan(const std::vector<double>& x) const;

 private:
  void add_variables();
  void add_mobility();
  void add_objective_and_rates();

  const Scenario& scenario_;
  const Plan& start_;
  int slots_;
  int first_relay_;  // first slot the relay may send in (Scenario::first_relay_slot)
  nlp::Problem problem_;
  int x_ = 0, y_ = 0, source_ = 0, relay_ = 0;  // source_ + n (n < N-1), relay_index(n) (n >= first_relay_)
  int relay_index(int n) const { return relay_ + n - first_relay_; }
};

}  // namespace uav_relay_planner
