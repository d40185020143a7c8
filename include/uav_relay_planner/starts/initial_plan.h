// Starting points: the paper's straight line with equal power, polylines and multi-start.
#pragma once

#include <optional>
#include <vector>

#include "uav_relay_planner/model/plan.h"
#include "uav_relay_planner/model/scenario.h"

namespace uav_relay_planner {

// Straight line at constant speed from start to end (paper Sec. V-A). A free start or end is
// replaced by Alice's or Bob's ground point, shrunk about its middle if out of reach.
Plan straight_line_trajectory(const Scenario& scenario);

// Each budget spread evenly over its active slots (ps over 1..N-1, pr over 2..N).
void set_equal_power(const Scenario& scenario, Plan& plan);

Plan initial_plan(const Scenario& scenario);

// Constant speed along start -> waypoints -> end (fixed endpoints only), equal power; empty when
// the path is longer than the UAV can fly in the horizon.
std::optional<Plan> polyline_plan(const Scenario& scenario, const std::vector<Vec2>& waypoints);

// Starting plans for multi-start, best guesses first: the straight line (initial_plan); with a
// fixed endpoint a detour over Alice and Bob; with free endpoints a hover at the best static
// point, the Alice -> Bob sweep offset away from the eavesdroppers, a path bent that way through
// the middle, and the data-ferrying plan. At most `count`.
std::vector<Plan> multi_start_plans(const Scenario& scenario, int count);

}  // namespace uav_relay_planner
