// Feasibility repair: the least change that makes an almost-feasible plan pass the evaluator.
#pragma once

#include "uav_relay_planner/model/plan.h"
#include "uav_relay_planner/model/scenario.h"

namespace uav_relay_planner {

// Largest scaling of the relay power (in [0, 1], by bisection) that makes causality hold; the
// plan must otherwise be feasible. Returns the factor used.
double scale_relay_power_to_feasible(const Scenario& scenario, Plan& plan);

}  // namespace uav_relay_planner
