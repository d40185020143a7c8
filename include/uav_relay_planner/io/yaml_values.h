// Reading and writing one YAML value of a scenario (numbers, points, eves, zones, the flight area):
// the pieces the settings table (scenario_schema.cpp) is built from. Internal to the io layer;
// every error is an InputError naming the field and the rule.
#pragma once

#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "uav_relay_planner/model/scenario.h"

namespace uav_relay_planner {
namespace yaml_values {

[[noreturn]] void fail(const std::string& field, const std::string& rule);
// What a node holds, for "(got ...)".
std::string describe(const YAML::Node& node);

// Plain scalars only: quoted or tagged ones ("100", !!str 100) are refused.
double read_double(const YAML::Node& node, const std::string& field, const std::string& expected = "a number");
int read_int(const YAML::Node& node, const std::string& field);
unsigned read_seed(const YAML::Node& node, const std::string& field);
bool read_bool(const YAML::Node& node, const std::string& field);
std::vector<double> read_numbers(const YAML::Node& node, const std::string& field);
template <int D>
Eigen::Matrix<double, D, 1> read_vec(const YAML::Node& node, const std::string& field);
std::optional<Vec2> read_endpoint(const YAML::Node& node, const std::string& field);  // null = free
void read_eves(const YAML::Node& node, Scenario& s);                                  // eves + radii
std::vector<NoFlyZone> read_zones(const YAML::Node& node);
std::optional<FlightArea> read_flight_area(const YAML::Node& node);

// Dispatches every key of a mapping to its handler; unknown and duplicate keys are errors naming
// `prefix`.key and listing the valid keys.
using Handler = std::function<void(const YAML::Node&)>;
void read_mapping(const YAML::Node& map, const std::string& prefix, const std::map<std::string, Handler>& handlers);

// A number that reads back to the same double (the shortest of 15, 16, 17 significant digits).
std::string number(double v);
std::string vector(const Eigen::Vector2d& v);
std::string vector(const Eigen::Vector3d& v);

}  // namespace yaml_values
}  // namespace uav_relay_planner
