// YAML -> Scenario + PlannerOptions (scenario_io.h).
#include "uav_relay_planner/io/scenario_io.h"

#include "uav_relay_planner/io/bounded_read.h"
#include "uav_relay_planner/io/scenario_schema.h"
#include "uav_relay_planner/io/yaml_values.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

namespace uav_relay_planner {
namespace {

using yaml_values::describe;
using yaml_values::fail;
using yaml_values::Handler;

// The scene is never defaulted: a secrecy plan against a default Bob or a phantom eve would be a
// silent wrong answer. Physical and solver settings keep their defaults.
void require_scene(const YAML::Node& root) {
  for (const SchemaKey& key : scenario_schema()) {
    if (!key.required) continue;
    if (!root.IsMap() || !root[key.path].IsDefined())
      fail(key.path, "required key missing (every scenario names alice, bob and eves; the scene is never defaulted)");
  }
}

void read_level(const YAML::Node& map, const std::string& prefix, Settings& s);

// A group's mapping: null keeps every key's default (an optional group: none); else its keys.
void read_group(const SchemaKey& group, const YAML::Node& node, Settings& s) {
  const bool optional = group.kind == KeyKind::kOptionalGroup;
  if (node.IsNull()) {
    if (optional) group.set_present(s, false);
    return;
  }
  if (!node.IsMap()) fail(group.path, "must be a mapping of " + group.rule + " (got " + describe(node) + ")");
  if (optional) group.set_present(s, true);
  read_level(node, group.path, s);
}

// Every key of one level of the document, through the settings table (scenario_schema.h).
void read_level(const YAML::Node& map, const std::string& prefix, Settings& s) {
  std::map<std::string, Handler> h;
  for (const SchemaKey* key : schema_children(prefix)) {
    if (key->kind == KeyKind::kGroup || key->kind == KeyKind::kOptionalGroup) {
      h[key->name()] = [key, &s](const YAML::Node& n) { read_group(*key, n, s); };
    } else {
      h[key->name()] = [key, &s](const YAML::Node& n) { key->read(n, s); };
    }
  }
  yaml_values::read_mapping(map, prefix, h);
}

void read_document(const YAML::Node& root, Settings& s) {
  if (!root.IsDefined() || root.IsNull()) return;  // empty document: require_scene() names alice
  if (!root.IsMap()) fail("top level", "must be a mapping of scenario keys (got " + describe(root) + ")");
  read_level(root, "", s);
}

// Walks the event stream only to count documents. yaml-cpp 0.7's LoadAll never returns on some
// malformed input (a stray ',' at the top level yields one null document after another at the
// same mark, found by fuzz_scenario_yaml), so the count stops at two and a document that starts
// where the previous one did is reported as malformed instead of looping.
class DocumentCounter : public YAML::EventHandler {
 public:
  int documents = 0;
  int last_start = -1;
  bool stalled = false;
  void OnDocumentStart(const YAML::Mark& mark) override {
    stalled = documents > 0 && mark.pos == last_start;
    last_start = mark.pos;
    ++documents;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

void require_one_document(const std::string& text) {
  std::istringstream stream(text);
  YAML::Parser parser(stream);
  DocumentCounter counter;
  while (counter.documents < 2 && parser.HandleNextDocument(counter)) {
  }
  if (counter.stalled)
    throw InputError("malformed YAML at byte " + std::to_string(counter.last_start) +
                     ": the parser makes no progress there (a stray ',', ']' or '}' outside a "
                     "[...] or {...} list?)");
  if (counter.documents > 1)
    fail("top level",
         "holds more than one YAML document (--- separators); a scenario is exactly one document");
}

YAML::Node parse(const std::string& text) {
  try {
    require_one_document(text);
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    std::ostringstream msg;
    msg << "malformed YAML";
    if (e.mark.line >= 0) msg << " at line " << e.mark.line + 1 << ", column " << e.mark.column + 1;
    msg << ": " << e.msg;
    throw InputError(msg.str());
  }
}

void read_and_validate(const YAML::Node& root, Scenario& scenario, PlannerOptions& options) {
  // Read into copies so a failed load leaves the caller's objects untouched.
  Settings s;
  s.scenario = scenario;
  s.options = options;
  // start/end: omitted means free, like null (every other key keeps its default when omitted).
  s.scenario.start.reset();
  s.scenario.end.reset();
  try {
    read_document(root, s);
  } catch (const YAML::Exception& e) {
    throw InputError(std::string("invalid YAML content: ") + e.msg);
  }
  validate_scene(s.scenario);  // where fixed endpoints lie is checked per mode by plan_relay()
  validate(s.options);
  require_scene(root);  // last, so a misspelt, mistyped or out-of-range key is named first
  scenario = s.scenario;
  options = s.options;
}

// The key of "key=value" (the whole text when there is no '=').
std::string override_key(const std::string& key_eq_value) { return key_eq_value.substr(0, key_eq_value.find('=')); }

void apply_override_owning(YAML::Node& root, const Override& o, std::string& owned);

void load(const std::string& text, Scenario& scenario, PlannerOptions& options, const std::vector<Override>& overrides) {
  YAML::Node root = parse(text);
  // What each override owns: its key, or the first mapping it had to create on the way there
  // (`--set solver.bogus.x=1` owns solver.bogus; `--set flight_area.min_x=5` over a null area
  // owns flight_area, so the area's missing max_x is the override's doing, not the file's).
  std::vector<std::string> owned(overrides.size());
  for (size_t i = 0; i < overrides.size(); ++i) apply_override_owning(root, overrides[i], owned[i]);
  try {
    read_and_validate(root, scenario, options);
  } catch (const InputError& e) {
    for (size_t i = overrides.size(); i-- > 0;) {  // the last override of a key is the one in effect
      const std::string key = override_key(overrides[i].key_eq_value);
      const std::string& source = overrides[i].source;
      if (e.about(key)) throw e.from(source);
      if (e.about(owned[i])) throw e.from(source.empty() ? key : source + " " + key);
    }
    throw;
  }
}

// A --set value is one YAML node: "1\n---\n2" would otherwise load as 1, the rest dropped.
void require_one_value_document(const Override& o, const std::string& key, const std::string& value_text) {
  try {
    require_one_document(value_text);
  } catch (const InputError& e) {
    if (e.field() == "top level")
      throw InputError(key, "value '" + value_text + "' holds more than one YAML document (a --- separator); a value is one YAML node",
                       o.source);
    throw InputError(key, "value '" + value_text + "' is not valid YAML (" + e.what() + ")", o.source);
  }
}

std::vector<std::string> key_path(const Override& o, const std::string& key) {
  std::vector<std::string> path;
  std::stringstream ss(key);
  for (std::string seg; std::getline(ss, seg, '.');) path.push_back(seg);
  if (path.empty() || key.back() == '.') throw InputError(key, "empty key segment", o.source);
  for (const auto& seg : path) {
    if (seg.empty()) throw InputError(key, "empty key segment", o.source);
  }
  return path;
}

void apply_override_owning(YAML::Node& root, const Override& o, std::string& owned) {
  const std::string& key_eq_value = o.key_eq_value;
  const auto eq = key_eq_value.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError("", "expected key=value (got '" + key_eq_value + "')", o.source);
  const std::string key = key_eq_value.substr(0, eq);
  const std::string value_text = key_eq_value.substr(eq + 1);
  const std::vector<std::string> path = key_path(o, key);

  YAML::Node value;
  try {
    require_one_value_document(o, key, value_text);
    value = YAML::Load(value_text);
  } catch (const YAML::ParserException& e) {
    throw InputError(key, "value '" + value_text + "' is not valid YAML (" + e.msg + ")", o.source);
  }

  if (!root.IsDefined() || root.IsNull()) root.reset(YAML::Node(YAML::NodeType::Map));
  if (!root.IsMap()) throw InputError(key, "the document's top level is not a mapping", o.source);
  YAML::Node cur;
  cur.reset(root);
  owned = key;
  std::string prefix;
  bool created = false;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    prefix += (i ? "." : "") + path[i];
    YAML::Node child = cur[path[i]];
    if (!child.IsDefined() || child.IsNull()) {
      if (!created) owned = prefix;
      created = true;
      cur[path[i]] = YAML::Node(YAML::NodeType::Map);
      child.reset(cur[path[i]]);
    } else if (!child.IsMap()) {
      throw InputError(key, "'" + path[i] + "' is not a mapping", o.source);
    }
    cur.reset(child);
  }
  cur[path.back()] = value;
}

std::vector<Override> from_set(const std::vector<std::string>& overrides) {
  std::vector<Override> out;
  for (const std::string& o : overrides) out.push_back({o, "--set"});
  return out;
}

}  // namespace

void apply_override(YAML::Node& root, const std::string& key_eq_value) {
  std::string owned;
  apply_override_owning(root, {key_eq_value, "--set"}, owned);
}

void load_scenario_string(const std::string& yaml, Scenario& scenario, PlannerOptions& options,
                          const std::vector<std::string>& overrides) {
  load(yaml, scenario, options, from_set(overrides));
}

void load_scenario_string(const std::string& yaml, Scenario& scenario, PlannerOptions& options,
                          const std::vector<Override>& overrides) {
  load(yaml, scenario, options, overrides);
}

void load_scenario_file(const std::string& path, Scenario& scenario, PlannerOptions& options,
                        const std::vector<std::string>& overrides) {
  const std::string text = read_regular_file(path, "scenario YAML");
  try {
    load(text, scenario, options, from_set(overrides));
  } catch (const InputError& e) {
    if (!e.source().empty()) throw;  // about an override, not the file
    throw e.from(path);
  }
}

}  // namespace uav_relay_planner
