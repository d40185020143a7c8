// The settings table (scenario_schema.h): one entry per key, with its reader, writer and comparison.
#include "uav_relay_planner/io/scenario_schema.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>

#include "uav_relay_planner/io/yaml_values.h"
#include "uav_relay_planner/model/format.h"
#include "uav_relay_planner/model/limits.h"

namespace uav_relay_planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 6.283185307179586;

template <typename T>
using Ref = std::function<T&(Settings&)>;

// Writers and comparisons only read through a Ref.
template <typename T>
const T& get(const Ref<T>& ref, const Settings& s) {
  return ref(const_cast<Settings&>(s));
}

template <typename T>
std::function<bool(const Settings&, const Settings&)> same(const Ref<T>& ref) {
  return [ref](const Settings& a, const Settings& b) { return get(ref, a) == get(ref, b); };
}

NumberRange open_closed(double lo, double hi) { return {lo, hi, true, false}; }
NumberRange closed(double lo, double hi) { return {lo, hi, false, false}; }
NumberRange positive() { return {0.0, kInf, true, true}; }
NumberRange at_least(double lo) { return {lo, kInf, false, true}; }

// The fields every key has; the builders below add its reader, writer and comparison.
SchemaKey key(const std::string& path, KeyKind kind, const std::string& type, const std::string& unit,
              std::optional<NumberRange> range, const std::string& doc, const std::string& rule) {
  SchemaKey k;
  k.path = path;
  k.kind = kind;
  k.type = type;
  k.unit = unit;
  k.range = range;
  k.rule = rule;
  k.doc = doc;
  return k;
}

SchemaKey number(const std::string& path, Ref<double> ref, const std::string& unit, NumberRange range,
                 const std::string& doc, const std::string& rule = "") {
  SchemaKey k = key(path, KeyKind::kNumber, "number", unit, range, doc, rule);
  k.read = [ref, path](const YAML::Node& n, Settings& s) { ref(s) = yaml_values::read_double(n, path); };
  k.write = [ref](const Settings& s) { return yaml_values::number(get(ref, s)); };
  k.equal = same(ref);
  return k;
}

SchemaKey optional_number(const std::string& path, Ref<std::optional<double>> ref, const std::string& unit,
                          NumberRange range, const std::string& doc, const std::string& rule = "") {
  SchemaKey k = key(path, KeyKind::kOptionalNumber, "number or `null`", unit, range, doc, rule);
  k.default_text = "none";
  k.read = [ref, path](const YAML::Node& n, Settings& s) {
    if (n.IsNull()) {
      ref(s).reset();
    } else {
      ref(s) = yaml_values::read_double(n, path, "a number or null");
    }
  };
  k.write = [ref](const Settings& s) {
    const std::optional<double>& v = get(ref, s);
    return v ? yaml_values::number(*v) : std::string("null");
  };
  k.equal = same(ref);
  return k;
}

SchemaKey integer(const std::string& path, Ref<int> ref, NumberRange range, const std::string& doc,
                  const std::string& rule = "") {
  SchemaKey k = key(path, KeyKind::kInteger, "integer", "", range, doc, rule);
  k.read = [ref, path](const YAML::Node& n, Settings& s) { ref(s) = yaml_values::read_int(n, path); };
  k.write = [ref](const Settings& s) { return std::to_string(get(ref, s)); };
  k.equal = same(ref);
  return k;
}

SchemaKey seed(const std::string& path, Ref<unsigned> ref, const std::string& doc) {
  SchemaKey k = key(path, KeyKind::kInteger, "integer", "", closed(0.0, 4294967295.0), doc, "0 = random");
  k.read = [ref, path](const YAML::Node& n, Settings& s) { ref(s) = yaml_values::read_seed(n, path); };
  k.write = [ref](const Settings& s) { return std::to_string(get(ref, s)); };
  k.equal = same(ref);
  return k;
}

SchemaKey boolean(const std::string& path, Ref<bool> ref, const std::string& doc) {
  SchemaKey k = key(path, KeyKind::kBool, "bool", "", std::nullopt, doc, "");
  k.read = [ref, path](const YAML::Node& n, Settings& s) { ref(s) = yaml_values::read_bool(n, path); };
  k.write = [ref](const Settings& s) { return std::string(get(ref, s) ? "true" : "false"); };
  k.equal = same(ref);
  return k;
}

// A name (quoted or not: rosparam's YAML quotes strings), parsed by `parse`, which names the field.
template <typename T>
SchemaKey name(const std::string& path, Ref<T> ref, std::vector<std::string> names,
               std::function<T(const std::string&, const std::string&)> parse, std::function<std::string(const T&)> print,
               const std::string& doc, const std::string& rule = "") {
  SchemaKey k = key(path, KeyKind::kName, "", "", std::nullopt, doc, rule);
  k.names = names;
  for (size_t i = 0; i < names.size(); ++i) k.type += (i ? (i + 1 == names.size() ? " or " : ", ") : "") + ("`" + names[i] + "`");
  std::string choices;
  for (size_t i = 0; i < names.size(); ++i) choices += (i ? (i + 1 == names.size() ? " or " : ", ") : "") + names[i];
  k.read = [ref, path, parse, choices](const YAML::Node& n, Settings& s) {
    if (!n.IsScalar()) yaml_values::fail(path, "must be " + choices + " (got " + yaml_values::describe(n) + ")");
    ref(s) = parse(n.Scalar(), path);
  };
  k.write = [ref, print](const Settings& s) { return print(get(ref, s)); };
  k.equal = same(ref);
  return k;
}

SchemaKey value(const std::string& path, const std::string& type, const std::string& rule, const std::string& doc,
                std::function<void(const YAML::Node&, Settings&)> read, std::function<std::string(const Settings&)> write,
                std::function<bool(const Settings&, const Settings&)> equal) {
  SchemaKey k = key(path, KeyKind::kValue, type, "", std::nullopt, doc, rule);
  k.read = std::move(read);
  k.write = std::move(write);
  k.equal = std::move(equal);
  return k;
}

template <int D>
SchemaKey point(const std::string& path, Ref<Eigen::Matrix<double, D, 1>> ref, const std::string& unit,
                const std::string& rule, const std::string& doc) {
  const std::string type = D == 3 ? "`[x, y, z]`" : "`[x, y]`";
  SchemaKey k = value(
      path, type, rule, doc,
      [ref, path](const YAML::Node& n, Settings& s) { ref(s) = yaml_values::read_vec<D>(n, path); },
      [ref](const Settings& s) { return yaml_values::vector(get(ref, s)); }, same(ref));
  k.unit = unit;
  return k;
}

// A point or null (none); `read_point` reads a non-null node, naming the field.
SchemaKey optional_point(const std::string& path, Ref<std::optional<Vec2>> ref, const std::string& unit,
                         const std::string& rule, const std::string& doc,
                         std::function<std::optional<Vec2>(const YAML::Node&, const std::string&)> read_point) {
  SchemaKey k = value(
      path, "`[x, y]` or `null`", rule, doc,
      [ref, path, read_point](const YAML::Node& n, Settings& s) {
        ref(s) = n.IsNull() ? std::nullopt : read_point(n, path);
      },
      [ref](const Settings& s) {
        const std::optional<Vec2>& p = get(ref, s);
        return p ? yaml_values::vector(*p) : std::string("null");
      },
      same(ref));
  k.unit = unit;
  k.default_text = "none";
  return k;
}

SchemaKey endpoint(const std::string& path, Ref<std::optional<Vec2>> ref, const std::string& doc, const std::string& rule) {
  SchemaKey k = optional_point(path, ref, "m", rule, doc, yaml_values::read_endpoint);  // its message says "free"
  k.default_text = "free";
  return k;
}

SchemaKey group(const std::string& path, const std::string& what, const std::string& doc) {
  return key(path, KeyKind::kGroup, "mapping", "", std::nullopt, doc, what);  // "must be a mapping of <what>"
}

bool same_zone(const NoFlyZone& a, const NoFlyZone& b) {
  if (a.shape != b.shape) return false;
  if (a.shape == NoFlyZone::Shape::kCylinder) return a.center == b.center && a.radius_m == b.radius_m;
  return a.vertices == b.vertices;
}

std::string write_zones(const std::vector<NoFlyZone>& zones) {
  std::string out = "[";
  for (size_t i = 0; i < zones.size(); ++i) {
    const NoFlyZone& z = zones[i];
    out += i ? ", " : "";
    if (z.shape == NoFlyZone::Shape::kCylinder) {
      out += "{center: " + yaml_values::vector(z.center) + ", radius_m: " + yaml_values::number(z.radius_m) + "}";
    } else {
      out += "{vertices: [";
      for (size_t k = 0; k < z.vertices.size(); ++k) out += (k ? ", " : "") + yaml_values::vector(z.vertices[k]);
      out += "]}";
    }
  }
  return out + "]";
}

std::string write_eves(const Scenario& s) {
  std::string out = "[";
  for (size_t k = 0; k < s.eves.size(); ++k) {
    out += k ? ", " : "";
    if (s.eve_uncertainty_m.empty()) {
      out += yaml_values::vector(s.eves[k]);
    } else {
      out += "{position: " + yaml_values::vector(s.eves[k]) + ", uncertainty_radius_m: " +
             yaml_values::number(k < s.eve_uncertainty_m.size() ? s.eve_uncertainty_m[k] : 0.0) + "}";
    }
  }
  return out + "]";
}

std::string write_area(const std::optional<FlightArea>& a) {
  if (!a) return "null";
  return "{min_x: " + yaml_values::number(a->min_m.x()) + ", max_x: " + yaml_values::number(a->max_m.x()) +
         ", min_y: " + yaml_values::number(a->min_m.y()) + ", max_y: " + yaml_values::number(a->max_m.y()) + "}";
}

std::string write_numbers(const std::vector<double>& v) {
  std::string out = "[";
  for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + yaml_values::number(v[i]);
  return out + "]";
}

// The keys of the scene, the channel and the airspace.
void add_scene_keys(std::vector<SchemaKey>& t) {
  const std::string coords = "each coordinate in [-1e6, 1e6]";
  SchemaKey alice = point<3>("alice", [](Settings& s) -> Vec3& { return s.scenario.alice; }, "m", coords, "the source");
  SchemaKey bob = point<3>("bob", [](Settings& s) -> Vec3& { return s.scenario.bob; }, "m", coords, "the legitimate receiver");
  SchemaKey eves = value(
      "eves", "`[[x, y, z], ...]`",
      "1 to 16 points, " + coords +
          "; an entry may be `{position: [x, y, z], uncertainty_radius_m: r}` instead: the eve is anywhere in the "
          "horizontal disk of radius r in [0, 1e5] m around position, at its height",
      "the eavesdroppers ([Uncertain eavesdroppers](#uncertain-eavesdroppers))",
      [](const YAML::Node& n, Settings& s) { yaml_values::read_eves(n, s.scenario); },
      [](const Settings& s) { return write_eves(s.scenario); },
      [](const Settings& a, const Settings& b) {
        return a.scenario.eves == b.scenario.eves && a.scenario.eve_uncertainty_m == b.scenario.eve_uncertainty_m;
      });
  eves.unit = "m";
  for (SchemaKey* k : {&alice, &bob, &eves}) {
    k->required = true;
    k->default_text = "required";
    t.push_back(*k);
  }
  t.push_back(number("altitude_m", [](Settings& s) -> double& { return s.scenario.altitude_m; }, "m",
                     open_closed(0.0, kMaxCoordinate_m), "fixed UAV flight altitude H",
                     "at least 1 m above every ground node's z"));
  t.push_back(number("horizon_s", [](Settings& s) -> double& { return s.scenario.horizon_s; }, "s",
                     open_closed(0.0, kMaxHorizon_s), "mission length T"));
  t.push_back(number("slot_s", [](Settings& s) -> double& { return s.scenario.slot_s; }, "s", positive(),
                     "slot length dt", "N = round(horizon_s / slot_s) must be in [2, 20000]"));
  t.push_back(number("max_speed_mps", [](Settings& s) -> double& { return s.scenario.max_speed_mps; }, "m/s",
                     open_closed(0.0, kMaxSpeed_mps), "UAV speed limit Vmax"));
  t.push_back(endpoint("start", [](Settings& s) -> std::optional<Vec2>& { return s.scenario.start; },
                       "UAV initial point; null or omitted = free", coords));
  t.push_back(endpoint("end", [](Settings& s) -> std::optional<Vec2>& { return s.scenario.end; },
                       "UAV final point; null or omitted = free",
                       coords + "; with both fixed, their distance must be <= (N+1) * max_speed_mps * slot_s"));
  t.push_back(number("source_power_dbm", [](Settings& s) -> double& { return s.scenario.source_power_dbm; }, "dBm",
                     closed(-100.0, 60.0), "average source power budget Ps"));
  t.push_back(number("relay_power_dbm", [](Settings& s) -> double& { return s.scenario.relay_power_dbm; }, "dBm",
                     closed(-100.0, 60.0), "average relay power budget Pr"));
  t.push_back(number("ref_snr_db", [](Settings& s) -> double& { return s.scenario.ref_snr_db; }, "dB",
                     closed(0.0, 200.0), "beta0 / sigma^2 at 1 m with power in W (g0)"));
  t.push_back(optional_number("bandwidth_hz", [](Settings& s) -> std::optional<double>& { return s.scenario.bandwidth_hz; },
                              "Hz", positive(), "only used to report secrecy bits"));
  t.push_back(value(
      "no_fly_zones", "list", "at most 32 zones, each `{center: [x, y], radius_m: r}` (vertical cylinder, r in (0, 1e6]) or "
                              "`{vertices: [[x, y], ...]}` (convex prism, 3 to 64 vertices in order, not collinear); "
                              "coordinates in [-1e6, 1e6]",
      "airspace the UAV must not enter ([No-fly zones](#no-fly-zones))",
      [](const YAML::Node& n, Settings& s) { s.scenario.no_fly_zones = yaml_values::read_zones(n); },
      [](const Settings& s) { return write_zones(s.scenario.no_fly_zones); },
      [](const Settings& a, const Settings& b) {
        const auto &x = a.scenario.no_fly_zones, &y = b.scenario.no_fly_zones;
        if (x.size() != y.size()) return false;
        for (size_t i = 0; i < x.size(); ++i)
          if (!same_zone(x[i], y[i])) return false;
        return true;
      }));
  t.back().default_text = "none";
  t.push_back(number("clearance_m", [](Settings& s) -> double& { return s.scenario.clearance_m; }, "m",
                     closed(0.0, kMaxLength_m), "margin kept from every no-fly zone"));
  SchemaKey area = value(
      "flight_area", "`{min_x, max_x, min_y, max_y}` or `null`", "min < max; bounds in [-1e6, 1e6]",
      "rectangle the UAV stays inside",
      [](const YAML::Node& n, Settings& s) { s.scenario.flight_area = yaml_values::read_flight_area(n); },
      [](const Settings& s) { return write_area(s.scenario.flight_area); },
      [](const Settings& a, const Settings& b) {
        const auto &x = a.scenario.flight_area, &y = b.scenario.flight_area;
        return x.has_value() == y.has_value() && (!x || (x->min_m == y->min_m && x->max_m == y->max_m));
      });
  area.unit = "m";
  area.default_text = "none";
  t.push_back(area);
}

// The constraint families' keys (families/accel.cpp, families/energy.cpp) and the objective.
void add_mission_keys(std::vector<SchemaKey>& t) {
  t.push_back(optional_number("max_accel_mps2", [](Settings& s) -> std::optional<double>& { return s.scenario.max_accel_mps2; },
                              "m/s^2", positive(),
                              "acceleration limit on the flown path's second differences (start and end included)"));
  t.push_back(optional_number(
      "max_energy_j", [](Settings& s) -> std::optional<double>& { return s.scenario.max_energy_j; }, "J", positive(),
      "battery budget for the propulsion energy of the flown path ([A battery budget](#a-battery-budget))",
      "rotary wing only; not below the least energy that can fly the mission"));
  t.push_back(optional_number(
      "energy_reserve_j", [](Settings& s) -> std::optional<double>& { return s.scenario.energy_reserve_j; }, "J",
      at_least(0.0), "part of `max_energy_j` kept unused (none = 0)", "needs `max_energy_j`, and below it"));
  t.push_back(name<Objective>(
      "objective", [](Settings& s) -> Objective& { return s.scenario.objective; },
      {"secrecy_rate", "secrecy_energy_efficiency"},
      [](const std::string& n, const std::string& field) { return parse_objective(n, field); },
      [](const Objective& o) { return std::string(objective_name(o)); },
      "what the plan maximises: the secrecy rate, or secret bits per Hz per joule of propulsion energy "
      "([Bits per joule](#bits-per-joule))",
      "`secrecy_energy_efficiency` needs `vehicle.propulsion: rotary_wing` and is refused by `--mode ferry`"));
}

void add_propulsion_keys(std::vector<SchemaKey>& t) {
  t.push_back(name<PropulsionKind>(
      "vehicle.propulsion", [](Settings& s) -> PropulsionKind& { return s.scenario.vehicle.propulsion.kind; },
      {"rotary_wing", "fixed_wing"},
      [](const std::string& n, const std::string& field) { return parse_propulsion(n, field); },
      [](const PropulsionKind& k) { return std::string(propulsion_name(k)); },
      "the propulsion power model (model/propulsion.h, [A fixed wing](#a-fixed-wing))"));
  t.push_back(group("vehicle.rotary_wing", "rotary-wing parameters", "Zeng, Xu, Zhang 2019, Table I"));
  const std::string rw = "vehicle.rotary_wing.";
  auto rotor = [](double RotaryWingParams::*field) {
    return [field](Settings& s) -> double& { return s.scenario.vehicle.propulsion.rotary_wing.*field; };
  };
  t.push_back(number(rw + "weight_n", rotor(&RotaryWingParams::weight_n), "N", open_closed(0.0, 1e6), "aircraft weight W"));
  t.push_back(number(rw + "air_density_kg_m3", rotor(&RotaryWingParams::air_density_kg_m3), "kg/m^3",
                     open_closed(0.0, 10.0), "air density rho"));
  t.push_back(number(rw + "rotor_radius_m", rotor(&RotaryWingParams::rotor_radius_m), "m", open_closed(0.0, 100.0),
                     "rotor radius R (the tip speed is Omega R, not a key)"));
  t.push_back(number(rw + "rotor_disc_area_m2", rotor(&RotaryWingParams::rotor_disc_area_m2), "m^2",
                     open_closed(0.0, 1e4), "rotor disc area A"));
  t.push_back(number(rw + "blade_angular_velocity_radps", rotor(&RotaryWingParams::blade_angular_velocity_radps), "rad/s",
                     open_closed(0.0, 1e5), "blade angular velocity Omega"));
  t.push_back(number(rw + "rotor_solidity", rotor(&RotaryWingParams::rotor_solidity), "", open_closed(0.0, 1.0),
                     "rotor solidity s, blade area / disc area"));
  t.push_back(number(rw + "fuselage_drag_ratio", rotor(&RotaryWingParams::fuselage_drag_ratio), "", closed(0.0, 100.0),
                     "fuselage drag ratio d0"));
  t.push_back(number(rw + "profile_drag_coefficient", rotor(&RotaryWingParams::profile_drag_coefficient), "",
                     closed(0.0, 1.0), "profile drag coefficient delta"));
  t.push_back(number(rw + "induced_power_correction", rotor(&RotaryWingParams::induced_power_correction), "",
                     closed(0.0, 10.0), "incremental correction k to the induced power"));
  t.push_back(group("vehicle.fixed_wing", "fixed-wing parameters", "Zeng, Zhang 2017: P = c1 V^3 + c2 / V"));
  const std::string fw = "vehicle.fixed_wing.";
  auto wing = [](double FixedWingParams::*field) {
    return [field](Settings& s) -> double& { return s.scenario.vehicle.propulsion.fixed_wing.*field; };
  };
  t.push_back(number(fw + "c1_kg_per_m", wing(&FixedWingParams::c1_kg_per_m), "kg/m", open_closed(0.0, 1e3),
                     "parasitic term c1"));
  t.push_back(number(fw + "c2_kg_m3_per_s4", wing(&FixedWingParams::c2_kg_m3_per_s4), "kg m^3/s^4",
                     open_closed(0.0, 1e9), "induced term c2"));
  t.push_back(number(fw + "min_speed_mps", wing(&FixedWingParams::min_speed_mps), "m/s", open_closed(0.0, 1000.0),
                     "stall speed: every move of a fixed wing's flown path is at least min_speed_mps * slot_s",
                     "below `max_speed_mps` for a fixed wing"));
}

void add_vehicle_keys(std::vector<SchemaKey>& t) {
  t.push_back(group("vehicle", "vehicle profile keys", "what the UAV can fly (model/vehicle_profile.h)"));
  auto profile = [](auto VehicleProfile::*field) {
    return [field](Settings& s) -> auto& { return s.scenario.vehicle.*field; };
  };
  t.push_back(point<2>("vehicle.start_velocity_mps", profile(&VehicleProfile::start_velocity_mps), "m/s",
                       "speed <= 1000", "velocity at a fixed start (at rest by default); a mission under way carries its own"));
  t.push_back(boolean("vehicle.end_at_rest", profile(&VehicleProfile::end_at_rest),
                      "under `max_accel_mps2`, a fixed end is reached at rest"));
  t.push_back(number("vehicle.max_yaw_rate_radps", profile(&VehicleProfile::max_yaw_rate_radps), "rad/s",
                     open_closed(0.0, 100.0), "yaw-rate limit of the flight reference"));
  t.push_back(number("vehicle.max_climb_rate_mps", profile(&VehicleProfile::max_climb_rate_mps), "m/s",
                     open_closed(0.0, 1000.0), "vertical speed of a climb to `altitude_m`"));
  t.push_back(name<YawPolicy>(
      "vehicle.yaw_policy", profile(&VehicleProfile::yaw_policy), {"motion", "fixed", "face_bob"},
      [](const std::string& n, const std::string& field) { return parse_yaw_policy(n, field); },
      [](const YawPolicy& p) { return std::string(yaw_policy_name(p)); },
      "heading of the reference: along the velocity (held while slower than `yaw_hold_speed_mps`), "
      "`fixed_yaw_rad`, or towards Bob"));
  t.push_back(number("vehicle.yaw_hold_speed_mps", profile(&VehicleProfile::yaw_hold_speed_mps), "m/s",
                     closed(0.0, 1000.0), "below it the `motion` policy holds its heading"));
  t.push_back(number("vehicle.fixed_yaw_rad", profile(&VehicleProfile::fixed_yaw_rad), "rad", closed(-kTwoPi, kTwoPi),
                     "the `fixed` policy's heading (ENU, 0 = +x)"));
  t.push_back(number("vehicle.setpoint_rate_hz", profile(&VehicleProfile::setpoint_rate_hz), "Hz",
                     open_closed(0.0, 1e4), "sample rate of `reference.csv`, `~trajectory` and the setpoints",
                     "at most 5e5 samples per flight"));
  t.push_back(optional_number("vehicle.start_altitude_m", profile(&VehicleProfile::start_altitude_m), "m",
                              closed(-1e6, 1e6),
                              "the UAV's height at the start when not `altitude_m` (none = at altitude): the "
                              "reference climbs there first; planner_node sets it for `ENDPOINT_CURRENT`"));
  add_propulsion_keys(t);
}

void add_solver_keys(std::vector<SchemaKey>& t) {
  t.push_back(group("solver", "solver options", "how hard to search (model/planner_options.h)"));
  auto option = [](auto PlannerOptions::*field) { return [field](Settings& s) -> auto& { return s.options.*field; }; };
  const NumberRange count = closed(1.0, 100000.0);
  t.push_back(integer("solver.max_outer_iterations", option(&PlannerOptions::max_outer_iterations), count, "AO iteration cap"));
  t.push_back(integer("solver.max_inner_iterations", option(&PlannerOptions::max_inner_iterations), count,
                      "SCP / DC iterations per stage cap"));
  t.push_back(integer("solver.inner_iterations_per_outer", option(&PlannerOptions::inner_iterations_per_outer), count,
                      "steps of each stage per AO iteration"));
  t.push_back(number("solver.relative_tolerance", option(&PlannerOptions::relative_tolerance), "", positive(),
                     "stop when the relative gain falls below it"));
  t.push_back(integer("solver.ipopt_max_iterations", option(&PlannerOptions::ipopt_max_iterations), count,
                      "Ipopt cap per subproblem"));
  t.push_back(number("solver.ipopt_tolerance", option(&PlannerOptions::ipopt_tolerance), "", positive(),
                     "Ipopt tolerance per subproblem"));
  t.push_back(integer("solver.ipopt_print_level", option(&PlannerOptions::ipopt_print_level), closed(0.0, 12.0),
                      "Ipopt output, 0 = silent"));
  t.push_back(number("solver.time_limit_s", option(&PlannerOptions::time_limit_s), "s", at_least(0.0),
                     "wall-time limit of the whole run, 0 = none"));
  t.push_back(integer("solver.starts", option(&PlannerOptions::starts), closed(0.0, 16.0), "initial plans to try, best kept",
                      "0 = 2 with both endpoints free, else 1"));
  t.push_back(boolean("solver.warm_start", option(&PlannerOptions::warm_start),
                      "seed each Ipopt solve with the previous step's multipliers"));
  t.push_back(boolean("solver.verbose", option(&PlannerOptions::verbose), "the solver's own progress output"));

  t.push_back(group("initial_path", "OMPL options", "the obstacle-free initial path (OMPL), used with no-fly zones"));
  auto path = [](auto InitialPathOptions::*field) {
    return [field](Settings& s) -> auto& { return s.options.initial_path.*field; };
  };
  t.push_back(name<std::string>(
      "initial_path.planner", path(&InitialPathOptions::planner), {"rrtstar", "prmstar"},
      [](const std::string& n, const std::string&) { return n; },  // validate(InitialPathOptions) names a bad one
      [](const std::string& p) { return p; }, "OMPL planner for the obstacle-free initial path"));
  t.push_back(number("initial_path.time_budget_s", path(&InitialPathOptions::time_budget_s), "s", open_closed(0.0, 600.0),
                     "planning wall-time budget (a safety net)"));
  t.push_back(integer("initial_path.max_iterations", path(&InitialPathOptions::max_iterations), closed(1.0, 1e7),
                      "planner iterations (the usual stop; with a seed the path is repeatable)"));
  t.push_back(seed("initial_path.seed", path(&InitialPathOptions::seed), "RNG seed of sampler, planner and simplifier"));
  t.push_back(number("initial_path.simplify_time_s", path(&InitialPathOptions::simplify_time_s), "s", closed(0.0, 60.0),
                     "path simplification budget"));
}

// A mission under way (model/initial_state.h): what a replanned horizon carries in.
void add_initial_state_keys(std::vector<SchemaKey>& t) {
  SchemaKey g = group("initial_state", "initial state keys",
                      "a mission under way: the state carried over from the slots flown before the horizon "
                      "([Replanning a mission under way](#replanning-a-mission-under-way)); null = a fresh start");
  g.kind = KeyKind::kOptionalGroup;
  g.type = "mapping or `null`";
  g.default_text = "none";
  g.rule = "initial state keys";
  g.present = [](const Settings& s) { return s.scenario.initial_state.has_value(); };
  g.set_present = [](Settings& s, bool on) {
    if (!on) {
      s.scenario.initial_state.reset();
    } else if (!s.scenario.initial_state) {
      s.scenario.initial_state.emplace();
    }
  };
  g.equal = [](const Settings& a, const Settings& b) {
    return a.scenario.initial_state.has_value() == b.scenario.initial_state.has_value();
  };
  t.push_back(g);
  auto state = [](auto InitialState::*field) {
    return [field](Settings& s) -> auto& { return (*s.scenario.initial_state).*field; };
  };
  const std::string p = "initial_state.";
  t.push_back(number(p + "elapsed_s", state(&InitialState::elapsed_s), "s", at_least(0.0), "mission time already flown"));
  t.push_back(point<2>(p + "velocity_mps", state(&InitialState::velocity_mps), "m/s", "speed <= max_speed_mps",
                       "UAV velocity at the start"));
  t.push_back(optional_point(p + "flown_velocity_mps", state(&InitialState::flown_velocity_mps), "m/s",
                             "speed <= max_speed_mps", "with a measured velocity_mps: the kept slots' last move",
                             [](const YAML::Node& n, const std::string& field) -> std::optional<Vec2> {
                               return yaml_values::read_vec<2>(n, field);
                             }));
  t.push_back(number(p + "relay_received_bits_per_hz", state(&InitialState::relay_received_bits_per_hz), "bits/Hz",
                     at_least(0.0), "everything the relay has received so far (sum of per-slot rates)"));
  t.push_back(number(p + "relay_buffer_bits_per_hz", state(&InitialState::relay_buffer_bits_per_hz), "bits/Hz",
                     at_least(0.0), "received but not yet forwarded to Bob", "at most relay_received_bits_per_hz"));
  Ref<std::vector<double>> heard = state(&InitialState::eve_information_bits_per_hz);
  SchemaKey heard_key = value(
      p + "eve_information_bits_per_hz", "list of numbers", "one per eve, each >= 0 and at most relay_received_bits_per_hz",
      "what each eve has overheard so far",
      [heard, p](const YAML::Node& n, Settings& s) { heard(s) = yaml_values::read_numbers(n, p + "eve_information_bits_per_hz"); },
      [heard](const Settings& s) { return write_numbers(get(heard, s)); }, same(heard));
  heard_key.unit = "bits/Hz";
  heard_key.default_text = "[]";
  t.push_back(heard_key);
  t.push_back(number(p + "source_energy_j", state(&InitialState::source_energy_j), "J", at_least(0.0),
                     "energy Alice has spent so far", "within the mission budget"));
  t.push_back(number(p + "relay_energy_j", state(&InitialState::relay_energy_j), "J", at_least(0.0),
                     "energy the relay has spent so far", "within the mission budget"));
  t.push_back(number(p + "propulsion_energy_j", state(&InitialState::propulsion_energy_j), "J", at_least(0.0),
                     "propulsion energy the flown part used (a battery budget counts it)"));
}

std::vector<SchemaKey> make_schema() {
  std::vector<SchemaKey> t;
  add_scene_keys(t);
  add_mission_keys(t);
  add_vehicle_keys(t);
  add_solver_keys(t);
  add_initial_state_keys(t);
  return t;
}

// Whether every optional group above `key` is there in `s`.
bool reachable(const SchemaKey& key, const Settings& s) {
  for (std::string p = key.parent(); !p.empty(); p = p.find('.') == std::string::npos ? "" : p.substr(0, p.rfind('.'))) {
    const SchemaKey* g = find_schema_key(p);
    if (g && g->kind == KeyKind::kOptionalGroup && !g->present(s)) return false;
  }
  return true;
}

void write_level(const Settings& s, const std::string& parent, int indent, std::string& out) {
  for (const SchemaKey* k : schema_children(parent)) {
    const std::string pad(static_cast<size_t>(indent), ' ');
    const bool optional_group = k->kind == KeyKind::kOptionalGroup;
    if (k->kind == KeyKind::kGroup || (optional_group && k->present(s))) {
      out += pad + k->name() + ":\n";
      write_level(s, k->path, indent + 2, out);
    } else if (optional_group) {
      out += pad + k->name() + ": null\n";
    } else {
      out += pad + k->name() + ": " + k->write(s) + "\n";
    }
  }
}

std::string markdown_cell(std::string text) {
  for (size_t i = 0; (i = text.find('|', i)) != std::string::npos; i += 2) text.replace(i, 1, "\\|");
  return text;
}

}  // namespace

bool NumberRange::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  return hi_open ? v < hi : v <= hi;
}

std::string NumberRange::text() const {
  if (std::isinf(hi)) return std::string(lo_open ? "> " : ">= ") + format_number(lo);
  if (std::isinf(lo)) return std::string(hi_open ? "< " : "<= ") + format_number(hi);
  return std::string(lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) + (hi_open ? ")" : "]");
}

const std::vector<SchemaKey>& scenario_schema() {
  static const std::vector<SchemaKey> table = make_schema();
  return table;
}

const SchemaKey* find_schema_key(const std::string& path) {
  static const std::map<std::string, const SchemaKey*> index = [] {
    std::map<std::string, const SchemaKey*> m;
    for (const SchemaKey& k : scenario_schema()) m[k.path] = &k;
    return m;
  }();
  const auto it = index.find(path);
  return it == index.end() ? nullptr : it->second;
}

std::vector<const SchemaKey*> schema_children(const std::string& parent) {
  std::vector<const SchemaKey*> out;
  for (const SchemaKey& k : scenario_schema())
    if (k.parent() == parent) out.push_back(&k);
  return out;
}

std::string schema_markdown() {
  // An optional group's keys show the defaults they have once the group is given.
  Settings defaults;
  for (const SchemaKey& k : scenario_schema())
    if (k.kind == KeyKind::kOptionalGroup) k.set_present(defaults, true);
  std::string out = "| key | type | unit | default | rule | what it is |\n| --- | --- | --- | --- | --- | --- |\n";
  for (const SchemaKey& k : scenario_schema()) {
    std::string def = k.default_text;
    if (def.empty() && k.write) def = "`" + k.write(defaults) + "`";
    std::string rule = k.range ? "in " + k.range->text() : "";
    if (k.range && k.range->text()[0] != '(' && k.range->text()[0] != '[') rule = k.range->text();
    if (k.kind == KeyKind::kGroup || k.kind == KeyKind::kOptionalGroup) rule = "a mapping of " + k.rule;
    else if (!k.rule.empty()) rule += (rule.empty() ? "" : "; ") + k.rule;
    out += "| `" + k.path + "` | " + markdown_cell(k.type) + " | " + markdown_cell(k.unit) + " | " + markdown_cell(def) +
           " | " + markdown_cell(rule) + " | " + markdown_cell(k.doc) + " |\n";
  }
  return out;
}

std::string to_yaml(const Settings& s) {
  std::string out = "# Every scenario key (uav_relay_planner scenario_schema: loads back exactly).\n";
  write_level(s, "", 0, out);
  return out;
}

std::string to_yaml(const Scenario& scenario, const PlannerOptions& options) {
  Settings s;
  s.scenario = scenario;
  s.options = options;
  return to_yaml(s);
}

bool same_settings(const Settings& a, const Settings& b, std::string* first_difference) {
  for (const SchemaKey& k : scenario_schema()) {
    if (!k.equal) continue;
    if (!reachable(k, a) || !reachable(k, b)) continue;
    if (!k.equal(a, b)) {
      if (first_difference) *first_difference = k.path + ": " + (k.write ? k.write(a) + " vs " + k.write(b) : "differs");
      return false;
    }
  }
  return true;
}

}  // namespace uav_relay_planner
