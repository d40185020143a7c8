// Constraint blocks that more than one subproblem uses.
#pragma once

#include <string>

#include "uav_relay_planner/nlp/problem.h"
#include "uav_relay_planner/plan.h"
#include "uav_relay_planner/scenario.h"

namespace uav_relay_planner {

constexpr double kMetresPerUnit = 1000.0;  // positions enter every NLP in km

// Positions x[n], y[n] in km, started at `current`. Each slot gets the box it can reach from
// the fixed endpoints (implied by mobility, so the feasible set is unchanged), or the nodes'
// bounding box widened by the whole flight when both ends are free: this keeps interior-point
// iterates from wandering kilometres away. Sets x and y to the first index of each block.
void add_position_variables(nlp::Problem& problem, const Scenario& scenario, const Plan& current, int& x, int& y);

// Mobility (paper (va)-(vc)) on positions x_ + n, y_ + n in km: rows |.|^2 / V^2 <= 1, so every
// row has unit scale; start/end rows only where the scenario fixes them.
void add_mobility_rows(nlp::Problem& problem, const Scenario& scenario, int x, int y, int slots);

// Budget (paper (P1c)) on `count` power variables from `first`, in budget units:
// (1/N) sum u <= 1 as a running sum spent[i] >= spent[i-1] + u[i]/N, spent[last] <= 1. A dense
// budget row made MUMPS refactor and reallocate for seconds per solve; the chain keeps rows short.
void add_budget_chain(nlp::Problem& problem, const std::string& name, int first, int count, int slots);

}  // namespace uav_relay_planner
