// YAML -> Scenario + PlannerOptions (scenario_io.h).
#include "uav_relay_planner/io/scenario_io.h"

#include "uav_relay_planner/families/registry.h"
#include "uav_relay_planner/io/bounded_read.h"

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

[[noreturn]] void fail(const std::string& field, const std::string& rule) {
  throw InputError(field + ": " + rule);
}

// Short description of what a node holds, for "(got ...)".
std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "null";
  if (node.IsSequence()) return "a list of " + std::to_string(node.size()) + " element(s)";
  if (node.IsMap()) return "a mapping";
  std::string text = node.Scalar();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  if (node.Tag() == "!") return "the string \"" + text + "\"";
  if (node.Tag() != "?") return "'" + text + "' tagged " + node.Tag();
  return "'" + text + "'";
}

// A plain (unquoted, untagged) scalar: quoted scalars are strings, never numbers, and an explicit
// tag (`!!str 100`, `!!float 1`) is refused rather than second-guessed. yaml-cpp tags a plain
// scalar "?" and a quoted one "!".
bool plain_scalar(const YAML::Node& node) { return node.IsScalar() && node.Tag() == "?"; }

double read_double(const YAML::Node& node, const std::string& field, const std::string& expected = "a number") {
  double value = 0.0;
  if (!plain_scalar(node) || !YAML::convert<double>::decode(node, value)) {
    fail(field, "must be " + expected + " (got " + describe(node) + ")");
  }
  return value;  // finiteness and ranges are checked by validate()
}

int read_int(const YAML::Node& node, const std::string& field) {
  int value = 0;
  if (!plain_scalar(node) || !YAML::convert<int>::decode(node, value)) {
    fail(field, "must be an integer (got " + describe(node) + ")");
  }
  return value;
}

bool read_bool(const YAML::Node& node, const std::string& field) {
  bool value = false;
  if (!plain_scalar(node) || !YAML::convert<bool>::decode(node, value)) {
    fail(field, "must be true or false (got " + describe(node) + ")");
  }
  return value;
}

template <int D>
Eigen::Matrix<double, D, 1> read_vec(const YAML::Node& node, const std::string& field) {
  const char* shape = D == 3 ? "[x, y, z]" : "[x, y]";
  if (!node.IsSequence() || node.size() != static_cast<std::size_t>(D)) {
    fail(field, std::string("must be a list of ") + std::to_string(D) + " numbers " + shape + " (got " +
                    describe(node) + ")");
  }
  Eigen::Matrix<double, D, 1> v;
  for (int i = 0; i < D; ++i) v[i] = read_double(node[i], field + "[" + std::to_string(i) + "]");
  return v;
}

std::optional<Vec2> read_endpoint(const YAML::Node& node, const std::string& field) {
  if (node.IsNull()) return std::nullopt;  // null = free endpoint
  if (!node.IsSequence() || node.size() != 2) {
    fail(field, "must be a list of 2 numbers [x, y] or null for a free endpoint (got " + describe(node) + ")");
  }
  return read_vec<2>(node, field);
}

using Handler = std::function<void(const YAML::Node&)>;

void read_mapping(const YAML::Node& map, const std::string& prefix, const std::map<std::string, Handler>& handlers);

// Each eve is [x, y, z] (exactly known) or {position: [x, y, z], uncertainty_radius_m: r}.
// Radii stay empty when no eve gives one, so an exact scenario is unchanged.
void read_eves(const YAML::Node& node, Scenario& s) {
  if (!node.IsSequence()) {
    fail("eves", "must be a list of [x, y, z] points or {position: [x, y, z], uncertainty_radius_m: r} (got " +
                     describe(node) + ")");
  }
  if (node.size() < 1 || node.size() > static_cast<std::size_t>(kMaxEves)) {
    fail("eves", "must list between 1 and " + std::to_string(kMaxEves) + " eavesdroppers (got " +
                     std::to_string(node.size()) + ")");
  }
  std::vector<Vec3> eves;
  std::vector<double> radii;
  bool any_radius = false;
  for (std::size_t k = 0; k < node.size(); ++k) {
    const std::string field = "eves[" + std::to_string(k) + "]";
    double radius = 0.0;
    if (node[k].IsMap()) {
      bool has_position = false;
      Vec3 position = Vec3::Zero();
      std::map<std::string, Handler> h;
      h["position"] = [&](const YAML::Node& n) { position = read_vec<3>(n, field + ".position"); has_position = true; };
      h["uncertainty_radius_m"] = [&](const YAML::Node& n) {
        radius = read_double(n, field + ".uncertainty_radius_m");
        any_radius = true;
      };
      read_mapping(node[k], field, h);
      if (!has_position) fail(field, "a mapping eve needs position: [x, y, z]");
      eves.push_back(position);
    } else {
      eves.push_back(read_vec<3>(node[k], field));
    }
    radii.push_back(radius);
  }
  s.eves = eves;
  s.eve_uncertainty_m = any_radius ? radii : std::vector<double>{};
}

unsigned read_seed(const YAML::Node& node, const std::string& field) {
  long long value = 0;
  if (!plain_scalar(node) || !YAML::convert<long long>::decode(node, value) || value < 0 || value > 4294967295LL)
    fail(field, "must be an integer in [0, 4294967295] (got " + describe(node) + ")");
  return static_cast<unsigned>(value);
}

// {center: [x, y], radius_m: r} or {vertices: [[x, y], ...]}.
NoFlyZone read_zone(const YAML::Node& node, const std::string& field) {
  if (!node.IsMap())
    fail(field, "must be a mapping {center: [x, y], radius_m: r} or {vertices: [[x, y], ...]} (got " + describe(node) + ")");
  NoFlyZone zone;
  bool center = false, radius = false, vertices = false;
  std::map<std::string, Handler> h;
  h["center"] = [&](const YAML::Node& n) { zone.center = read_vec<2>(n, field + ".center"); center = true; };
  h["radius_m"] = [&](const YAML::Node& n) { zone.radius_m = read_double(n, field + ".radius_m"); radius = true; };
  h["vertices"] = [&](const YAML::Node& n) {
    if (!n.IsSequence()) fail(field + ".vertices", "must be a list of [x, y] points (got " + describe(n) + ")");
    if (n.size() > static_cast<std::size_t>(kMaxPolygonVertices))  // before reading them all
      fail(field + ".vertices", "a polygon needs between 3 and " + std::to_string(kMaxPolygonVertices) +
                                    " vertices (got " + std::to_string(n.size()) + ")");
    for (std::size_t i = 0; i < n.size(); ++i) zone.vertices.push_back(read_vec<2>(n[i], field + ".vertices[" + std::to_string(i) + "]"));
    vertices = true;
  };
  read_mapping(node, field, h);
  if (vertices && (center || radius)) fail(field, "is either a cylinder (center, radius_m) or a polygon (vertices), not both");
  if (vertices) {
    zone.shape = NoFlyZone::Shape::kPolygon;
  } else if (!center || !radius) {
    fail(field, std::string("a cylinder needs both center and radius_m (missing ") + (center ? "radius_m" : "center") + ")");
  }
  return zone;
}

std::vector<NoFlyZone> read_zones(const YAML::Node& node) {
  if (node.IsNull()) return {};
  if (!node.IsSequence()) fail("no_fly_zones", "must be a list of zones (got " + describe(node) + ")");
  if (node.size() > static_cast<std::size_t>(kMaxNoFlyZones))
    fail("no_fly_zones", "at most " + std::to_string(kMaxNoFlyZones) + " zones (got " + std::to_string(node.size()) + ")");
  std::vector<NoFlyZone> zones;
  for (std::size_t i = 0; i < node.size(); ++i) zones.push_back(read_zone(node[i], "no_fly_zones[" + std::to_string(i) + "]"));
  return zones;
}

// {min_x, max_x, min_y, max_y} or null.
std::optional<FlightArea> read_flight_area(const YAML::Node& node) {
  if (node.IsNull()) return std::nullopt;
  if (!node.IsMap()) fail("flight_area", "must be a mapping {min_x, max_x, min_y, max_y} or null (got " + describe(node) + ")");
  FlightArea area;
  std::set<std::string> given;
  std::map<std::string, Handler> h;
  auto bound = [&](const char* key, double& target) {
    h[key] = [&, key](const YAML::Node& n) { target = read_double(n, std::string("flight_area.") + key); given.insert(key); };
  };
  bound("min_x", area.min_m.x());
  bound("max_x", area.max_m.x());
  bound("min_y", area.min_m.y());
  bound("max_y", area.max_m.y());
  read_mapping(node, "flight_area", h);
  for (const char* key : {"min_x", "max_x", "min_y", "max_y"})
    if (!given.count(key)) fail(std::string("flight_area.") + key, "missing (the area needs min_x, max_x, min_y, max_y)");
  return area;
}

void read_initial_path(const YAML::Node& node, InitialPathOptions& o) {
  if (node.IsNull()) return;
  if (!node.IsMap()) fail("initial_path", "must be a mapping of OMPL options (got " + describe(node) + ")");
  const std::string p = "initial_path.";
  std::map<std::string, Handler> h;
  h["planner"] = [&](const YAML::Node& n) {
    if (!n.IsScalar()) fail(p + "planner", "must be rrtstar or prmstar (got " + describe(n) + ")");
    o.planner = n.Scalar();
  };
  h["time_budget_s"] = [&](const YAML::Node& n) { o.time_budget_s = read_double(n, p + "time_budget_s"); };
  h["max_iterations"] = [&](const YAML::Node& n) { o.max_iterations = read_int(n, p + "max_iterations"); };
  h["seed"] = [&](const YAML::Node& n) { o.seed = read_seed(n, p + "seed"); };
  h["simplify_time_s"] = [&](const YAML::Node& n) { o.simplify_time_s = read_double(n, p + "simplify_time_s"); };
  read_mapping(node, "initial_path", h);
}

// The propulsion parameters (propulsion.h): every key optional, ranges checked by validate().
void read_rotary_wing(const YAML::Node& node, RotaryWingParams& r) {
  if (node.IsNull()) return;
  const std::string p = "vehicle.rotary_wing";
  if (!node.IsMap()) fail(p, "must be a mapping of rotary-wing parameters (got " + describe(node) + ")");
  std::map<std::string, Handler> h;
  auto number = [&](const char* key, double& target) {
    h[key] = [&, key](const YAML::Node& n) { target = read_double(n, p + "." + key); };
  };
  number("weight_n", r.weight_n);
  number("air_density_kg_m3", r.air_density_kg_m3);
  number("rotor_radius_m", r.rotor_radius_m);
  number("rotor_disc_area_m2", r.rotor_disc_area_m2);
  number("blade_angular_velocity_radps", r.blade_angular_velocity_radps);
  number("rotor_solidity", r.rotor_solidity);
  number("fuselage_drag_ratio", r.fuselage_drag_ratio);
  number("profile_drag_coefficient", r.profile_drag_coefficient);
  number("induced_power_correction", r.induced_power_correction);
  read_mapping(node, p, h);
}

void read_fixed_wing(const YAML::Node& node, FixedWingParams& f) {
  if (node.IsNull()) return;
  const std::string p = "vehicle.fixed_wing";
  if (!node.IsMap()) fail(p, "must be a mapping of fixed-wing parameters (got " + describe(node) + ")");
  std::map<std::string, Handler> h;
  h["c1_kg_per_m"] = [&](const YAML::Node& n) { f.c1_kg_per_m = read_double(n, p + ".c1_kg_per_m"); };
  h["c2_kg_m3_per_s4"] = [&](const YAML::Node& n) { f.c2_kg_m3_per_s4 = read_double(n, p + ".c2_kg_m3_per_s4"); };
  h["min_speed_mps"] = [&](const YAML::Node& n) { f.min_speed_mps = read_double(n, p + ".min_speed_mps"); };
  read_mapping(node, p, h);
}

// The vehicle profile (vehicle_profile.h): every key optional.
void read_vehicle(const YAML::Node& node, VehicleProfile& v) {
  if (node.IsNull()) return;
  if (!node.IsMap()) fail("vehicle", "must be a mapping of vehicle profile keys (got " + describe(node) + ")");
  const std::string p = "vehicle.";
  std::map<std::string, Handler> h;
  h["start_velocity_mps"] = [&](const YAML::Node& n) { v.start_velocity_mps = read_vec<2>(n, p + "start_velocity_mps"); };
  h["end_at_rest"] = [&](const YAML::Node& n) { v.end_at_rest = read_bool(n, p + "end_at_rest"); };
  h["max_yaw_rate_radps"] = [&](const YAML::Node& n) { v.max_yaw_rate_radps = read_double(n, p + "max_yaw_rate_radps"); };
  h["max_climb_rate_mps"] = [&](const YAML::Node& n) { v.max_climb_rate_mps = read_double(n, p + "max_climb_rate_mps"); };
  h["yaw_policy"] = [&](const YAML::Node& n) {
    // A name, quoted or not (rosparam's YAML quotes strings).
    if (!n.IsScalar()) fail(p + "yaw_policy", "must be motion, fixed or face_bob (got " + describe(n) + ")");
    v.yaw_policy = parse_yaw_policy(n.Scalar(), p + "yaw_policy");
  };
  h["yaw_hold_speed_mps"] = [&](const YAML::Node& n) { v.yaw_hold_speed_mps = read_double(n, p + "yaw_hold_speed_mps"); };
  h["fixed_yaw_rad"] = [&](const YAML::Node& n) { v.fixed_yaw_rad = read_double(n, p + "fixed_yaw_rad"); };
  h["setpoint_rate_hz"] = [&](const YAML::Node& n) { v.setpoint_rate_hz = read_double(n, p + "setpoint_rate_hz"); };
  h["start_altitude_m"] = [&](const YAML::Node& n) {
    if (n.IsNull()) {
      v.start_altitude_m.reset();
    } else {
      v.start_altitude_m = read_double(n, p + "start_altitude_m", "a number or null");
    }
  };
  h["propulsion"] = [&](const YAML::Node& n) {
    // A name, quoted or not (rosparam's YAML quotes strings).
    if (!n.IsScalar()) fail(p + "propulsion", "must be rotary_wing or fixed_wing (got " + describe(n) + ")");
    v.propulsion.kind = parse_propulsion(n.Scalar(), p + "propulsion");
  };
  h["rotary_wing"] = [&](const YAML::Node& n) { read_rotary_wing(n, v.propulsion.rotary_wing); };
  h["fixed_wing"] = [&](const YAML::Node& n) { read_fixed_wing(n, v.propulsion.fixed_wing); };
  read_mapping(node, "vehicle", h);
}

std::string key_list(const std::map<std::string, Handler>& handlers) {
  std::string out;
  for (const auto& kv : handlers) out += (out.empty() ? "" : ", ") + kv.first;
  return out;
}

// Dispatches every key of a mapping to its handler; unknown and duplicate keys are errors.
void read_mapping(const YAML::Node& map, const std::string& prefix, const std::map<std::string, Handler>& handlers) {
  std::set<std::string> seen;
  for (const auto& kv : map) {
    if (!kv.first.IsScalar()) fail(prefix.empty() ? "top level" : prefix, "keys must be plain names");
    const std::string key = kv.first.Scalar();
    const std::string field = prefix.empty() ? key : prefix + "." + key;
    auto it = handlers.find(key);
    if (it == handlers.end()) fail(field, "unknown key (valid keys: " + key_list(handlers) + ")");
    if (!seen.insert(key).second) fail(field, "duplicate key");
    it->second(kv.second);
  }
}

void read_solver(const YAML::Node& node, PlannerOptions& o) {
  if (node.IsNull()) return;
  if (!node.IsMap()) fail("solver", "must be a mapping of solver options (got " + describe(node) + ")");
  const std::string p = "solver.";
  std::map<std::string, Handler> h;
  h["max_outer_iterations"] = [&](const YAML::Node& n) { o.max_outer_iterations = read_int(n, p + "max_outer_iterations"); };
  h["max_inner_iterations"] = [&](const YAML::Node& n) { o.max_inner_iterations = read_int(n, p + "max_inner_iterations"); };
  h["inner_iterations_per_outer"] = [&](const YAML::Node& n) {
    o.inner_iterations_per_outer = read_int(n, p + "inner_iterations_per_outer");
  };
  h["relative_tolerance"] = [&](const YAML::Node& n) { o.relative_tolerance = read_double(n, p + "relative_tolerance"); };
  h["ipopt_max_iterations"] = [&](const YAML::Node& n) { o.ipopt_max_iterations = read_int(n, p + "ipopt_max_iterations"); };
  h["ipopt_tolerance"] = [&](const YAML::Node& n) { o.ipopt_tolerance = read_double(n, p + "ipopt_tolerance"); };
  h["ipopt_print_level"] = [&](const YAML::Node& n) { o.ipopt_print_level = read_int(n, p + "ipopt_print_level"); };
  h["time_limit_s"] = [&](const YAML::Node& n) { o.time_limit_s = read_double(n, p + "time_limit_s"); };
  h["starts"] = [&](const YAML::Node& n) { o.starts = read_int(n, p + "starts"); };
  h["warm_start"] = [&](const YAML::Node& n) { o.warm_start = read_bool(n, p + "warm_start"); };
  h["verbose"] = [&](const YAML::Node& n) { o.verbose = read_bool(n, p + "verbose"); };
  read_mapping(node, "solver", h);
}

// The scene is never defaulted: a secrecy plan against a default Bob or a phantom eve would be a
// silent wrong answer. Physical and solver settings keep their defaults.
const char* const kRequiredKeys[] = {"alice", "bob", "eves"};

void require_scene(const YAML::Node& root) {
  for (const char* key : kRequiredKeys) {
    if (!root.IsMap() || !root[key].IsDefined())
      fail(key, "required key missing (every scenario names alice, bob and eves; the scene is never defaulted)");
  }
}

void read_document(const YAML::Node& root, Scenario& s, PlannerOptions& o) {
  if (!root.IsDefined() || root.IsNull()) return;  // empty document: require_scene() names alice
  if (!root.IsMap()) fail("top level", "must be a mapping of scenario keys (got " + describe(root) + ")");
  std::map<std::string, Handler> h;
  h["alice"] = [&](const YAML::Node& n) { s.alice = read_vec<3>(n, "alice"); };
  h["bob"] = [&](const YAML::Node& n) { s.bob = read_vec<3>(n, "bob"); };
  h["eves"] = [&](const YAML::Node& n) { read_eves(n, s); };
  h["altitude_m"] = [&](const YAML::Node& n) { s.altitude_m = read_double(n, "altitude_m"); };
  h["horizon_s"] = [&](const YAML::Node& n) { s.horizon_s = read_double(n, "horizon_s"); };
  h["slot_s"] = [&](const YAML::Node& n) { s.slot_s = read_double(n, "slot_s"); };
  h["max_speed_mps"] = [&](const YAML::Node& n) { s.max_speed_mps = read_double(n, "max_speed_mps"); };
  h["start"] = [&](const YAML::Node& n) { s.start = read_endpoint(n, "start"); };
  h["end"] = [&](const YAML::Node& n) { s.end = read_endpoint(n, "end"); };
  h["source_power_dbm"] = [&](const YAML::Node& n) { s.source_power_dbm = read_double(n, "source_power_dbm"); };
  h["relay_power_dbm"] = [&](const YAML::Node& n) { s.relay_power_dbm = read_double(n, "relay_power_dbm"); };
  h["ref_snr_db"] = [&](const YAML::Node& n) { s.ref_snr_db = read_double(n, "ref_snr_db"); };
  h["bandwidth_hz"] = [&](const YAML::Node& n) {
    if (n.IsNull()) {
      s.bandwidth_hz.reset();
    } else {
      s.bandwidth_hz = read_double(n, "bandwidth_hz", "a number or null");
    }
  };
  h["no_fly_zones"] = [&](const YAML::Node& n) { s.no_fly_zones = read_zones(n); };
  h["flight_area"] = [&](const YAML::Node& n) { s.flight_area = read_flight_area(n); };
  h["clearance_m"] = [&](const YAML::Node& n) { s.clearance_m = read_double(n, "clearance_m"); };
  // The constraint families' own keys (families/*.cpp): a number, or null for none.
  for (const ConstraintFamily* family : families()) {
    for (const ScenarioKey& key : family->keys()) {
      h[key.name] = [&s, key](const YAML::Node& n) {
        if (n.IsNull()) {
          (s.*key.field).reset();
        } else {
          s.*key.field = read_double(n, key.name, "a number or null");
        }
      };
    }
  }
  h["objective"] = [&](const YAML::Node& n) {
    // A name, quoted or not (like vehicle.yaw_policy).
    if (!n.IsScalar()) fail("objective", "must be secrecy_rate or secrecy_energy_efficiency (got " + describe(n) + ")");
    s.objective = parse_objective(n.Scalar());
  };
  h["vehicle"] = [&](const YAML::Node& n) { read_vehicle(n, s.vehicle); };
  h["solver"] = [&](const YAML::Node& n) { read_solver(n, o); };
  h["initial_path"] = [&](const YAML::Node& n) { read_initial_path(n, o.initial_path); };
  read_mapping(root, "", h);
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
  Scenario s = scenario;
  PlannerOptions o = options;
  // start/end: omitted means free, like null (every other key keeps its default when omitted).
  s.start.reset();
  s.end.reset();
  try {
    read_document(root, s, o);
  } catch (const YAML::Exception& e) {
    throw InputError(std::string("invalid YAML content: ") + e.msg);
  }
  validate_scene(s);  // where fixed endpoints lie is checked per mode by plan_relay()
  validate(o);
  require_scene(root);  // last, so a misspelt, mistyped or out-of-range key is named first
  scenario = s;
  options = o;
}

// An error in a --set override or in a key it set: its message names the override, not the file.
class OverrideError : public InputError {
 public:
  using InputError::InputError;
};

// The key of "key=value" (the whole text when there is no '=').
std::string override_key(const std::string& key_eq_value) { return key_eq_value.substr(0, key_eq_value.find('=')); }

void apply_override_owning(YAML::Node& root, const std::string& key_eq_value, std::string& owned);

// True when `message` ("field: rule") is about `key` or a field below it.
bool names_key(const std::string& message, const std::string& key) {
  const std::string field = message.substr(0, message.find(": "));
  return field == key || field.rfind(key + ".", 0) == 0 || field.rfind(key + "[", 0) == 0;
}

void load(const std::string& text, Scenario& scenario, PlannerOptions& options,
          const std::vector<std::string>& overrides) {
  YAML::Node root = parse(text);
  // What each override owns: its key, or the first mapping it had to create on the way there
  // (`--set solver.bogus.x=1` owns solver.bogus; `--set flight_area.min_x=5` over a null area
  // owns flight_area, so the area's missing max_x is the override's doing, not the file's).
  std::vector<std::string> owned(overrides.size());
  for (size_t i = 0; i < overrides.size(); ++i) {
    try {
      apply_override_owning(root, overrides[i], owned[i]);
    } catch (const InputError& e) {
      throw OverrideError(e.what());
    }
  }
  try {
    read_and_validate(root, scenario, options);
  } catch (const InputError& e) {
    const std::string what = e.what();
    for (size_t i = overrides.size(); i-- > 0;) {  // the last override of a key is the one in effect
      const std::string key = override_key(overrides[i]);
      if (names_key(what, key)) throw OverrideError("--set " + what);
      if (names_key(what, owned[i])) throw OverrideError("--set " + key + ": " + what);
    }
    throw;
  }
}

// A --set value is one YAML node: "1\n---\n2" would otherwise load as 1, the rest dropped.
void require_one_value_document(const std::string& key, const std::string& value_text) {
  try {
    require_one_document(value_text);
  } catch (const InputError& e) {
    const std::string what = e.what();
    if (what.rfind("top level:", 0) == 0)
      throw InputError("--set " + key + ": value '" + value_text +
                       "' holds more than one YAML document (a --- separator); a value is one YAML node");
    throw InputError("--set " + key + ": value '" + value_text + "' is not valid YAML (" + what + ")");
  }
}

void apply_override_owning(YAML::Node& root, const std::string& key_eq_value, std::string& owned) {
  const auto eq = key_eq_value.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError("--set: expected key=value (got '" + key_eq_value + "')");
  }
  const std::string key = key_eq_value.substr(0, eq);
  const std::string value_text = key_eq_value.substr(eq + 1);

  std::vector<std::string> path;
  std::stringstream ss(key);
  for (std::string seg; std::getline(ss, seg, '.');) path.push_back(seg);
  if (path.empty() || key.back() == '.') throw InputError("--set " + key + ": empty key segment");
  for (const auto& seg : path) {
    if (seg.empty()) throw InputError("--set " + key + ": empty key segment");
  }

  YAML::Node value;
  try {
    require_one_value_document(key, value_text);
    value = YAML::Load(value_text);
  } catch (const YAML::ParserException& e) {
    throw InputError("--set " + key + ": value '" + value_text + "' is not valid YAML (" + e.msg + ")");
  }

  if (!root.IsDefined() || root.IsNull()) root.reset(YAML::Node(YAML::NodeType::Map));
  if (!root.IsMap()) throw InputError("--set " + key + ": the document's top level is not a mapping");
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
      throw InputError("--set " + key + ": '" + path[i] + "' is not a mapping");
    }
    cur.reset(child);
  }
  cur[path.back()] = value;
}

}  // namespace

void apply_override(YAML::Node& root, const std::string& key_eq_value) {
  std::string owned;
  apply_override_owning(root, key_eq_value, owned);
}

void load_scenario_string(const std::string& yaml, Scenario& scenario, PlannerOptions& options,
                          const std::vector<std::string>& overrides) {
  load(yaml, scenario, options, overrides);
}

void load_scenario_file(const std::string& path, Scenario& scenario, PlannerOptions& options,
                        const std::vector<std::string>& overrides) {
  const std::string text = read_regular_file(path, "scenario YAML");
  try {
    load(text, scenario, options, overrides);
  } catch (const OverrideError& e) {
    throw InputError(e.what());  // about --set, not the file
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
}

}  // namespace uav_relay_planner
