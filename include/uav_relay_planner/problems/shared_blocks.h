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
// iterates from wandering kilometres away. A flight area clips every box. Sets x and y to the first index of each block.
void add_position_variables(nlp::Problem& problem, const Scenario& scenario, const Plan& current, int& x, int& y);

// Mobility (paper (va)-(vc)) on positions x_ + n, y_ + n in km: rows |.|^2 / V^2 <= 1, so every
// row has unit scale; start/end rows only where the scenario fixes them.
void add_mobility_rows(nlp::Problem& problem, const Scenario& scenario, int x, int y, int slots);

// Keep-out (no-fly zones), convex restriction around `current`: for every zone and every straight
// flight of the path start -> q[0] .. q[N-1] -> end, both ends must lie in the zone's separating
// half-plane at the current segment (no_fly_zone.h), so the segment, not just its ends, stays out.
// The current plan satisfies its own rows when it is clear of the zones, which keeps SCP monotone.
// Rows keep kKeepOutMargin_m from the inflated zone so solver round-off cannot cross it.
constexpr double kKeepOutMargin_m = 1e-3;
void add_keep_out_rows(nlp::Problem& problem, const Scenario& scenario, const Plan& current, int x, int y);

// Budget (paper (P1c)) on `count` power variables from `first`, in budget units:
// (1/N) sum u <= 1 as a running sum spent[i] >= spent[i-1] + u[i]/N, spent[last] <= 1. A dense
// budget row made MUMPS refactor and reallocate for seconds per solve; the chain keeps rows short.
void add_budget_chain(nlp::Problem& problem, const std::string& name, int first, int count, int slots);

}  // namespace uav_relay_planner
