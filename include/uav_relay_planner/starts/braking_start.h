// A starting plan for a resumed horizon under an acceleration limit: the straight line ignores the
// velocity the UAV carries in, so its first hop may break max_accel_mps2, and no stage repairs
// that. This one brakes first.
#pragma once

#include <optional>

#include "uav_relay_planner/model/plan.h"
#include "uav_relay_planner/model/scenario.h"

namespace uav_relay_planner {

// From the start with initial_state->velocity_mps (with a flown_velocity_mps too, a first move
// halfway between the two): moves shrinking by a = max_accel_mps2 * slot_s^2 per slot down to a hover, then (with a fixed end) a trip ramped up and down by a to the end,
// then a hover there; equal power. Every second difference of the flown path, the point one slot
// before the start included, is at most a, and every move at most step_m(). Empty without an
// initial state, a limit or a fixed start, or when the trip does not fit the horizon.
std::optional<Plan> braking_start_plan(const Scenario& scenario);

}  // namespace uav_relay_planner
