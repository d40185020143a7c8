// rosparam (XmlRpc) -> YAML -> the core's scenario loader (parameters.h).
#include "uav_relay_planner/ros/parameters.h"

#include <ros/node_handle.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "uav_relay_planner/io/scenario_io.h"
#include "uav_relay_planner/io/yaml_values.h"

namespace uav_relay_planner {
namespace ros_bridge {

namespace {

std::string yaml_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\x%02x", u);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

void emit(XmlRpc::XmlRpcValue& v, std::ostringstream& out) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      out << (static_cast<bool>(v) ? "true" : "false");
      return;
    case XmlRpc::XmlRpcValue::TypeInt:
      out << static_cast<int>(v);
      return;
    case XmlRpc::XmlRpcValue::TypeDouble:
      out << yaml_values::number(static_cast<double>(v));
      return;
    case XmlRpc::XmlRpcValue::TypeString: {
      const std::string s = static_cast<std::string>(v);
      if (s == "null" || s == "free" || s == "none") {
        out << "null";
      } else {
        out << yaml_string(s);
      }
      return;
    }
    case XmlRpc::XmlRpcValue::TypeArray:
      out << "[";
      for (int i = 0; i < v.size(); ++i) {
        if (i) out << ", ";
        emit(v[i], out);
      }
      out << "]";
      return;
    case XmlRpc::XmlRpcValue::TypeStruct: {
      out << "{";
      bool first = true;
      for (auto& kv : v) {
        if (!first) out << ", ";
        first = false;
        out << yaml_string(kv.first) << ": ";
        emit(kv.second, out);
      }
      out << "}";
      return;
    }
    case XmlRpc::XmlRpcValue::TypeDateTime:
      throw InputError("a date/time parameter cannot be a scenario value");
    case XmlRpc::XmlRpcValue::TypeBase64:
      throw InputError("a binary (base64) parameter cannot be a scenario value");
    case XmlRpc::XmlRpcValue::TypeInvalid:
    default:
      throw InputError("an unset (invalid) parameter cannot be a scenario value");
  }
}

}  // namespace

std::string xmlrpc_to_yaml(XmlRpc::XmlRpcValue& value) {
  std::ostringstream out;
  emit(value, out);
  return out.str();
}

void load_scenario_xmlrpc(XmlRpc::XmlRpcValue& tree, Scenario& scenario, PlannerOptions& options,
                          const std::string& where) {
  if (tree.getType() != XmlRpc::XmlRpcValue::TypeStruct) {
    throw InputError(where, "must be a mapping of scenario keys (alice, bob, eves, ..., solver)");
  }
  try {
    load_scenario_string(xmlrpc_to_yaml(tree), scenario, options);
  } catch (const InputError& e) {
    throw where.empty() ? e : e.from(where);  // "parameter /uav_relay_planner/scenario: slot_s: ..."
  }
}

NodeDefaults node_defaults_from_xmlrpc(XmlRpc::XmlRpcValue& tree, const std::string& where) {
  NodeDefaults d;
  load_scenario_xmlrpc(tree, d.scenario, d.options, where);
  d.scenario_yaml = xmlrpc_to_yaml(tree);
  return d;
}

NodeDefaults load_node_defaults(const ros::NodeHandle& pnh, const std::string& scenario_param) {
  NodeDefaults d;
  const std::string scenario_name = pnh.resolveName(scenario_param);
  XmlRpc::XmlRpcValue tree;
  if (pnh.getParam(scenario_param, tree)) {
    d = node_defaults_from_xmlrpc(tree, "parameter " + scenario_name);
  }
  // else: the built-in defaults (the paper's scenario), already valid.
  validate_scene(d.scenario);  // endpoints are checked per request and mode
  validate(d.options);

  if (!pnh.getParam("world_frame", d.world_frame) || d.world_frame.empty()) {
    if (pnh.hasParam("world_frame")) {
      throw InputError("parameter " + pnh.resolveName("world_frame") + ": must be a non-empty frame name");
    }
    d.world_frame = "map";
  }

  XmlRpc::XmlRpcValue mode;
  if (pnh.getParam("mode", mode)) {
    if (mode.getType() != XmlRpc::XmlRpcValue::TypeString) {
      throw InputError("parameter " + pnh.resolveName("mode") + ": must be a string naming a plan mode (" +
                       mode_names(", ") + ")");
    }
    d.mode = static_cast<std::string>(mode);
  }
  try {
    parse_plan_mode(d.mode);
  } catch (const InputError& e) {
    throw e.from("parameter " + pnh.resolveName("mode"));
  }
  return d;
}

}  // namespace ros_bridge
}  // namespace uav_relay_planner
