// Starting points: the paper's straight line with equal power, polylines, multi-start and the
// braking start of a resumed horizon.
#pragma once

#include <optional>
#include <vector>

#include "uav_relay_planner/model/plan.h"
#include "uav_relay_planner/model/scenario.h"

namespace uav_relay_planner {

// Straight line at constant speed from start to end (paper Sec. V-A). A free start or end is
// replaced by Alice's or Bob's ground point, shrunk about its middle if out of reach.
Plan straight_line_trajectory(const Scenario& scenario);
// The straight line with its moves ramped under max_accel_mps2 (speed_profile.h): from the start
// velocity at a fixed start, to rest at a fixed end the profile stops at, equal power. None
// without a limit or when the ramps do not fit the horizon.
std::optional<Plan> ramped_line_plan(const Scenario& scenario);

// Each budget spread evenly over its active slots (ps over 1..N-1, pr over 2..N, or 1..N when
// the relay carries a buffer in).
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

// A resumed horizon under an acceleration limit (starts/braking_start.cpp): the straight line
// ignores the velocity the UAV carries in, so its first hop may break max_accel_mps2, and no stage
// repairs that. This start brakes from initial_state->velocity_mps (with a flown_velocity_mps
// too, after a first move halfway between the two) by a = max_accel_mps2 * slot_s^2 per slot
// down to a hover, then (with a fixed end) makes a trip ramped up and down by a to the end, then
// hovers there; equal power. Every second difference of the flown path, the point one slot
// before the start included, is at most a, and every move at most step_m(). Empty without an
// initial state, a limit or a fixed start, or when the trip does not fit the horizon.
std::optional<Plan> braking_start_plan(const Scenario& scenario);


}  // namespace uav_relay_planner
