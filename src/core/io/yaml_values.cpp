// One YAML value of a scenario, read and written (yaml_values.h).
#include "uav_relay_planner/io/yaml_values.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

#include "uav_relay_planner/model/format.h"

namespace uav_relay_planner {
namespace yaml_values {
namespace {

// A plain (unquoted, untagged) scalar: quoted scalars are strings, never numbers, and an explicit
// tag (`!!str 100`, `!!float 1`) is refused rather than second-guessed. yaml-cpp tags a plain
// scalar "?" and a quoted one "!".
bool plain_scalar(const YAML::Node& node) { return node.IsScalar() && node.Tag() == "?"; }

std::string key_list(const std::map<std::string, Handler>& handlers) {
  std::string out;
  for (const auto& kv : handlers) out += (out.empty() ? "" : ", ") + kv.first;
  return out;
}

}  // namespace

void fail(const std::string& field, const std::string& rule) {
  throw InputError(field, rule);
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

double read_double(const YAML::Node& node, const std::string& field, const std::string& expected) {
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
static NoFlyZone read_zone(const YAML::Node& node, const std::string& field) {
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


std::vector<double> read_numbers(const YAML::Node& node, const std::string& field) {
  if (!node.IsSequence()) fail(field, "must be a list of numbers (got " + describe(node) + ")");
  if (node.size() > static_cast<std::size_t>(kMaxEves))  // before reading them all: one per eve
    fail(field, "must list at most " + std::to_string(kMaxEves) + " numbers (got " + std::to_string(node.size()) + ")");
  std::vector<double> out;
  for (std::size_t i = 0; i < node.size(); ++i) out.push_back(read_double(node[i], field + "[" + std::to_string(i) + "]"));
  return out;
}

template Eigen::Matrix<double, 2, 1> read_vec<2>(const YAML::Node&, const std::string&);
template Eigen::Matrix<double, 3, 1> read_vec<3>(const YAML::Node&, const std::string&);

std::string number(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  char buf[64];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

std::string vector(const Eigen::Vector2d& v) { return "[" + number(v.x()) + ", " + number(v.y()) + "]"; }
std::string vector(const Eigen::Vector3d& v) {
  return "[" + number(v.x()) + ", " + number(v.y()) + ", " + number(v.z()) + "]";
}

}  // namespace yaml_values
}  // namespace uav_relay_planner
