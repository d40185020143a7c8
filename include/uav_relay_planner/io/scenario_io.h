// Loading a Scenario and PlannerOptions from YAML (yaml-cpp stays out of this header).
//
// One YAML document. Its keys, their types, units, defaults and rules are the settings table's
// (scenario_schema.h; the README's key table is made from it). The scene keys alice, bob and eves
// are required (a missing one is an InputError naming it; `eves: []` is refused: this is a
// secrecy planner). Every other key is optional and keeps the caller's Scenario / PlannerOptions
// value (the built-in defaults are the paper's Sec. V settings), except start and end: an omitted
// endpoint is free, like null.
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

// One override: "key=value" and where it came from, which an error about it names as its source
// ("--set" on the command line, "overrides[2]" in a ROS request, "" for a request field).
struct Override {
  std::string key_eq_value;
  std::string source = "--set";
};

// Each override is "key=value" as given to `relay_plan --set`: key may be dotted
// (solver.max_outer_iterations=5) and value is parsed as YAML (start=null, eves=[[1000,100,0]]).
// Overrides are applied in order to the parsed document before it is read.
// Every problem throws InputError naming the field and the rule; its source is the file path (the
// file variant), or for an error in an override or in a key an override set, the override's
// source ("--set", or "--set flight_area.min_x" for a key in a mapping the override created).
void load_scenario_file(const std::string& path, Scenario& scenario, PlannerOptions& options,
                        const std::vector<std::string>& overrides = {});
void load_scenario_string(const std::string& yaml, Scenario& scenario, PlannerOptions& options,
                          const std::vector<std::string>& overrides = {});
void load_scenario_string(const std::string& yaml, Scenario& scenario, PlannerOptions& options,
                          const std::vector<Override>& overrides);

// Applies one "key=value" override to a parsed document (a map, or null for an empty one).
// Missing intermediate maps are created. Throws InputError on a malformed override.
void apply_override(YAML::Node& root, const std::string& key_eq_value);

}  // namespace uav_relay_planner
