// The one declaration of every scenario setting: name, type, unit, default, rule and a line of doc.
//
// From this table come the YAML / rosparam loader (scenario_io.cpp dispatches every key through
// it, so its type checks and messages are the table's), the `--set` and ROS `overrides` (applied to
// the YAML document, then loaded through it), the README key table (schema_markdown(), kept in
// sync by a test as the mode table is) and the lossless writer to_yaml() (a plan carries the
// scenario it was planned for as that YAML: RelayPlan.scenario_yaml). The numeric ranges given
// here are those the validators (validate_scene(), validate(PlannerOptions), ...) enforce: a test
// probes every bound against them. Rules that join several keys (reachability, the slot cap, an
// altitude above every ground node) stay in the validators and are stated in the key's `rule`.
//
// A new key costs one entry in scenario_schema.cpp, plus the code that uses it.
// yaml-cpp appears here; scenario_io.h keeps it out of its users' includes.
#pragma once

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "uav_relay_planner/model/planner_options.h"
#include "uav_relay_planner/model/scenario.h"

namespace YAML {
class Node;
}

namespace uav_relay_planner {

// Everything a scenario document sets.
struct Settings {
  Scenario scenario;
  PlannerOptions options;  // stop_requested and keep_iterate_plans are run-time, not settings
};

// A number's bounds as the validators check them: lo < v < hi with the open ends, finite.
struct NumberRange {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  bool contains(double v) const;
  std::string text() const;  // "(0, 1e+06]", "> 0", ">= 0"
};

enum class KeyKind {
  kGroup,           // a mapping of the keys below it (null = every key keeps its default)
  kOptionalGroup,   // a mapping that may be absent (null = none): initial_state
  kNumber,
  kOptionalNumber,  // a number or null (none)
  kInteger,
  kBool,
  kName,            // one of `names`
  kValue,           // anything else (points, lists): its own reader and writer
};

struct SchemaKey {
  std::string path;                  // dotted: "vehicle.max_yaw_rate_radps"
  KeyKind kind = KeyKind::kNumber;
  std::string type;                  // as the README shows it: "number", "`[x, y]` m or `null`"
  std::string unit;                  // "m", "s", "dBm"; "" when none
  std::optional<NumberRange> range;  // numbers and integers: the validators' bounds
  std::string rule;                  // what else holds (or the whole rule for a kValue key)
  std::string doc;                   // one line: what the key is
  std::string default_text;          // README default when not the written default ("required", "free")
  bool required = false;             // alice, bob, eves: the scene is never defaulted
  std::vector<std::string> names;    // kName: the valid names
  // Reads `node` (defined) into `s`, naming `path` in any error; writes the value as a YAML flow
  // value ("[1, 2]", "null", "3.5"). Groups have neither.
  std::function<void(const YAML::Node& node, Settings& s)> read;
  std::function<std::string(const Settings& s)> write;
  std::function<bool(const Settings& a, const Settings& b)> equal;
  // kOptionalGroup: whether it is there, and making it so (with its defaults) / not.
  std::function<bool(const Settings& s)> present;
  std::function<void(Settings& s, bool on)> set_present;

  std::string name() const { return path.substr(path.rfind('.') + 1); }
  std::string parent() const { return path.find('.') == std::string::npos ? "" : path.substr(0, path.rfind('.')); }
};

// Every key, groups before their keys, in the order the README and to_yaml() list them.
const std::vector<SchemaKey>& scenario_schema();
// The entry for a dotted path; null when there is none.
const SchemaKey* find_schema_key(const std::string& path);
// The keys directly below `parent` ("" = the top level).
std::vector<const SchemaKey*> schema_children(const std::string& parent);

// The README's key table (markdown), made from the table.
std::string schema_markdown();

// The whole of `s` as one YAML document that loads back to `s` exactly (numbers to 17 digits,
// every key written, none left to a default).
std::string to_yaml(const Settings& s);
std::string to_yaml(const Scenario& scenario, const PlannerOptions& options);

// Every key's value equal (the schema's own comparison; what to_yaml() round-trips).
bool same_settings(const Settings& a, const Settings& b, std::string* first_difference = nullptr);

}  // namespace uav_relay_planner
