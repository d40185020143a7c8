// The full nonconvex problem (paper (secrecy rate), all constraints) in positions and powers
// together, with the exact rates: no bounds, no linearisation. Solved locally with Ipopt's exact
// Hessian from a warm start (the AO plan); the caller keeps the better of start and result.
// Variables: the position set and both power sets; rows: every family's, one rate bound per
// receiver and slot feeding its causality chain, the max-over-eves epigraph.
#pragma once

#include <vector>

#include "uav_relay_planner/model/plan.h"
#include "uav_relay_planner/model/scenario.h"
#include "uav_relay_planner/nlp/problem.h"
#include "uav_relay_planner/problems/causality_block.h"
#include "uav_relay_planner/variables/variable_sets.h"

namespace uav_relay_planner {

class JointProblem {
 public:
  // trust_radius_m > 0: every position stays within that distance (per axis) of the start's.
  JointProblem(const Scenario& scenario, const Plan& start, double trust_radius_m = 0.0);
  const nlp::Problem& problem() const { return problem_; }
  Plan to_plan(const std::vector<double>& x) const;

 private:
  void add_objective_and_rates();

  Scenario scenario_;  // copies: the problem outlives nothing it was built from
  Plan start_;
  int slots_;
  nlp::Problem problem_;
  PositionSet positions_;
  PowerSet source_, relay_;
};

}  // namespace uav_relay_planner
