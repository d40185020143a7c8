// Planner defaults from the ROS parameter server (the one place rosparam is read into the core).
//
// The scenario lives under a parameter namespace (planner_node: ~scenario) holding the keys of the
// scenario YAML (config/paper.yaml: alice, bob, eves, ..., solver/...). The XmlRpc tree is turned
// back into YAML and read by the core's load_scenario_string(), so the parameter server accepts
// exactly what `relay_plan --config` accepts, with the same validation and the same messages
// (unknown keys, wrong types, validate(Scenario) and validate(PlannerOptions)).
//
// The parameter server cannot hold YAML null, so for the keys that take null (start, end,
// bandwidth_hz) the strings "null", "free" and "none" stand for it; as in the YAML file, an
// omitted start / end is free and an omitted bandwidth_hz means none.
#pragma once

#include <xmlrpcpp/XmlRpcValue.h>

#include <string>

#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/model/scenario.h"

namespace ros {
class NodeHandle;
}

namespace uav_relay_planner {
namespace ros_bridge {

// What a request builds on: the node's scenario and mode, and its world frame.
struct NodeDefaults {
  std::string scenario_yaml;  // the ~scenario mapping as YAML; "" = the built-in (paper) defaults.
                              // Requests apply their overrides to this text.
  Scenario scenario;          // scenario_yaml, loaded and validated
  PlannerOptions options;     // its solver settings
  std::string mode = to_string(default_plan_mode());  // a name parse_plan_mode() accepts
  std::string world_frame = "map";  // REP-105 name of the frame every point is in
};

// NodeDefaults from a scenario mapping (the XmlRpc form of config/paper.yaml): scenario_yaml,
// scenario and options set, validated. Throws InputError prefixed with `where`.
NodeDefaults node_defaults_from_xmlrpc(XmlRpc::XmlRpcValue& tree, const std::string& where = "");

// The YAML text (flow style, one line) of an XmlRpc value. Doubles keep full precision
// (%.17g, .nan, .inf); strings are quoted, except "null", "free" and "none", which become null.
// Throws InputError for the types YAML cannot express here (date/time, base64, invalid).
std::string xmlrpc_to_yaml(XmlRpc::XmlRpcValue& value);

// Reads a scenario mapping (the XmlRpc form of config/paper.yaml) into scenario and options,
// validated. `where` prefixes error messages (e.g. the parameter name). Throws InputError; on
// error scenario and options are left untouched.
void load_scenario_xmlrpc(XmlRpc::XmlRpcValue& tree, Scenario& scenario, PlannerOptions& options,
                          const std::string& where = "");

// The node defaults from parameters under `pnh`: <scenario_param> (a mapping, default name
// "scenario"; when absent the built-in defaults, i.e. the paper's scenario with fixed endpoints,
// are kept), "mode" (string, default: the mode table's default, checked with parse_plan_mode()) and "world_frame"
// (default "map"). planner_node calls it for every request, so `rosparam set` takes effect on the
// next request.
// Throws InputError with a message naming the parameter.
NodeDefaults load_node_defaults(const ros::NodeHandle& pnh, const std::string& scenario_param = "scenario");

}  // namespace ros_bridge
}  // namespace uav_relay_planner
