// Loading a Scenario and PlannerOptions from YAML (yaml-cpp stays out of this header).
//
// One YAML document. Keys (units in the names). The scene keys alice, bob and eves are required
// (a missing one is an InputError naming it; `eves: []` is refused: this is a secrecy planner).
// Every other key is optional and keeps the Scenario / PlannerOptions default (the paper's
// Sec. V settings), except start and end: an omitted endpoint is free, like null:
//   alice, bob: [x, y, z]            ground nodes [m]  (required)
//   eves: [[x, y, z], ...]           1..kMaxEves eavesdroppers [m]  (required); an entry may instead
//         be {position: [x, y, z], uncertainty_radius_m: r}: the eve is anywhere in the horizontal
//         disk of radius r >= 0 around position, at its height
//   altitude_m, horizon_s, slot_s, max_speed_mps
//   start, end: [x, y] or null       UAV initial / final point [m]; null or omitted = free
//   source_power_dbm, relay_power_dbm, ref_snr_db
//   bandwidth_hz: number or null     optional, only to report bits
//   no_fly_zones: [{center: [x, y], radius_m: r} | {vertices: [[x, y], ...]}, ...]
//                                    vertical cylinders / convex prisms, at most kMaxNoFlyZones
//   flight_area: {min_x, max_x, min_y, max_y} or null   rectangle the UAV stays in [m]
//   clearance_m                      margin kept from every zone [m]
//   objective: secrecy_rate | secrecy_energy_efficiency   what the plan maximises (model/objective.h)
//   each constraint family's own keys, declared by the family (ConstraintFamily::keys(); e.g.
//   max_accel_mps2: number or null in families/accel.cpp)
//   initial_path: {planner, time_budget_s, max_iterations, seed, simplify_time_s}  (OMPL)
//   solver: {max_outer_iterations, max_inner_iterations, inner_iterations_per_outer,
//            relative_tolerance, ipopt_max_iterations, ipopt_tolerance, ipopt_print_level,
//            time_limit_s, verbose}
// Numbers are plain scalars: quoted or tagged ones (`"100"`, `!!str 100`) are refused. Unknown
// and duplicate keys and multi-document files are errors. After loading, validate_scene() and
// validate(PlannerOptions) run; where fixed endpoints lie is checked per mode by plan_relay().
#pragma once

#include <string>
#include <vector>

#include "uav_relay_planner/model/planner_options.h"
#include "uav_relay_planner/model/scenario.h"

namespace YAML {
class Node;
}

namespace uav_relay_planner {

// Each override is "key=value" as given to `relay_plan --set`: key may be dotted
// (solver.max_outer_iterations=5) and value is parsed as YAML (start=null, eves=[[1000,100,0]]).
// Overrides are applied in order to the parsed document before it is read.
// Every problem throws InputError with a one-line message naming the field and the rule; the
// file variant prefixes the message with the file path, except for errors in an override or in a
// key an override set, which start with "--set".
void load_scenario_file(const std::string& path, Scenario& scenario, PlannerOptions& options,
                        const std::vector<std::string>& overrides = {});
void load_scenario_string(const std::string& yaml, Scenario& scenario, PlannerOptions& options,
                          const std::vector<std::string>& overrides = {});

// Applies one "key=value" override to a parsed document (a map, or null for an empty one).
// Missing intermediate maps are created. Throws InputError on a malformed override.
void apply_override(YAML::Node& root, const std::string& key_eq_value);

}  // namespace uav_relay_planner
