// The least propulsion energy a plan of the scenario can fly (the floor of a max_energy_j budget),
// and a starting plan that flies at or near it. Rotary wing only (model/propulsion.h).
//
// Why constant speed, not "the most-range speed, then hover": the horizon is fixed, so every move
// is flown (or hovered) anyway, and a rotary wing draws less moving slowly than hovering
// (126 W at 10.2 m/s against 168.5 W in hover with the defaults). With moves M = scenario.moves()
// and the fixed endpoints' distance L (0 when an end is free), any plan's energy is
// dt * sum_k P(V_k) >= M dt * Pc(mean V) >= M dt * min_{V >= L / (M dt)} Pc(V), Pc the convex
// envelope of P; when P is convex above its least-power speed V* (checked), that is
// M dt * P(max(L / (M dt), V*)): flying the straight line at its constant speed, or a path of
// length M dt V* at V*, attains it.
#pragma once

#include <optional>
#include <string>

#include "uav_relay_planner/model/plan.h"
#include "uav_relay_planner/model/scenario.h"

namespace uav_relay_planner {

struct LeastEnergy {
  double energy_j = 0.0;    // the floor: no plan of the scenario uses less [J]
  double speed_mps = 0.0;   // the constant speed that attains it [m/s]
  double distance_m = 0.0;  // the fixed start and end's distance; 0 when an end is free [m]
  int moves = 0;            // scenario.moves()
  bool convex_above_least_power = true;  // false: the floor is the weaker M dt * min P
  std::string describe() const;  // "fixed start and end 1600 m apart: 241 moves of 0.5 s at 13.28 m/s"
};

// Rotary wing only (a fixed wing: energy_j = NaN).
LeastEnergy least_mission_energy(const Scenario& scenario);

// A start that flies the floor's speed: the straight line between fixed endpoints at constant
// speed (ramped under max_accel_mps2); below the least-power speed V* and without an acceleration
// limit, a one-corner detour of length M dt V*; with a free end, a straight line of that length from
// the fixed end towards the other node (both free: along Alice -> Bob about its middle). Equal
// power. Empty when no such plan fits (e.g. the ramps do not fit the horizon).
std::optional<Plan> least_energy_plan(const Scenario& scenario);

}  // namespace uav_relay_planner
