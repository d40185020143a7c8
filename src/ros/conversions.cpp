// ROS messages <-> core types (conversions.h).
#include "uav_relay_planner/ros/conversions.h"

#include <algorithm>
#include <cmath>

#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/flight/reference.h"
#include "uav_relay_planner/io/scenario_io.h"
#include "uav_relay_planner/io/scenario_schema.h"
#include "uav_relay_planner/io/yaml_values.h"
#include "uav_relay_planner/model/format.h"

namespace uav_relay_planner {
namespace ros_bridge {

// The zone list is checked here for what the message allows but the core cannot express (a type
// other than CYLINDER / POLYGON, too many zones or vertices); validate() checks the geometry.
NoFlyZone zone_from_msg(const KeepOutZone& m, const std::string& where) {
  if (m.type == KeepOutZone::CYLINDER) {
    if (!m.vertices.empty()) throw InputError(where + ".vertices: must be empty for a CYLINDER");
    return NoFlyZone::cylinder(Vec2(m.center.x, m.center.y), m.radius_m);
  }
  if (m.type == KeepOutZone::POLYGON) {
    if (m.vertices.size() > static_cast<std::size_t>(kMaxPolygonVertices)) {
      throw InputError(where + ".vertices: a polygon needs between 3 and " + std::to_string(kMaxPolygonVertices) +
                       " vertices (got " + std::to_string(m.vertices.size()) + ")");
    }
    std::vector<Vec2> vertices;
    for (const auto& v : m.vertices) vertices.emplace_back(v.x, v.y);
    return NoFlyZone::polygon(std::move(vertices));
  }
  throw InputError(where + ".type: must be CYLINDER (0) or POLYGON (1) (got " + std::to_string(m.type) + ")");
}

std::vector<NoFlyZone> zones_from_msg(const std::vector<KeepOutZone>& msgs, const std::string& field) {
  if (static_cast<int>(msgs.size()) > kMaxNoFlyZones) {
    throw InputError(field, "at most " + std::to_string(kMaxNoFlyZones) + " zones (got " + std::to_string(msgs.size()) + ")");
  }
  std::vector<NoFlyZone> zones;
  for (std::size_t i = 0; i < msgs.size(); ++i) zones.push_back(zone_from_msg(msgs[i], field + "[" + std::to_string(i) + "]"));
  return zones;
}

namespace {

std::string yaml_point(const geometry_msgs::Point& p) {
  return "[" + yaml_values::number(p.x) + ", " + yaml_values::number(p.y) + ", " + yaml_values::number(p.z) + "]";
}

std::string yaml_xy(double x, double y) { return "[" + yaml_values::number(x) + ", " + yaml_values::number(y) + "]"; }

std::string trim(const std::string& t) {
  const auto b = t.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = t.find_last_not_of(" \t\r");
  return t.substr(b, e - b + 1);
}

// The request's start / end choice as a key=value override ("start=[x, y]" or "start=null").
std::string endpoint_override(const std::string& key, std::uint8_t choice, const geometry_msgs::Point& point,
                              const std::optional<Vec2>& fallback, const std::optional<Vec2>& current_xy) {
  switch (choice) {
    case PlanRequest::ENDPOINT_DEFAULT:
      return key + "=" + (fallback ? yaml_xy(fallback->x(), fallback->y()) : "null");
    case PlanRequest::ENDPOINT_FREE:
      return key + "=null";
    case PlanRequest::ENDPOINT_FIXED:
      return key + "=" + yaml_xy(point.x, point.y);
    case PlanRequest::ENDPOINT_CURRENT:
      if (key != "start") throw InputError(key + ": ENDPOINT_CURRENT (3) is for start only");
      if (!current_xy) throw InputError(key + ": ENDPOINT_CURRENT (3): the UAV's current pose is not available");
      return key + "=" + yaml_xy(current_xy->x(), current_xy->y());
    default:
      throw InputError(key + ": must be ENDPOINT_DEFAULT (0), ENDPOINT_FREE (1), ENDPOINT_FIXED (2)" +
                       std::string(key == "start" ? " or ENDPOINT_CURRENT (3)" : "") + " (got " +
                       std::to_string(choice) + ")");
  }
}

}  // namespace

std::vector<std::string> overrides_from_request(const std::vector<std::string>& lines) {
  // Request fields, not settings: one way to send each.
  static const char* const kFields[] = {"alice", "bob", "eves", "start", "end"};
  std::vector<std::string> out;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string where = "overrides[" + std::to_string(i) + "]";
    const auto colon = lines[i].find(':');
    const std::string key = colon == std::string::npos ? "" : trim(lines[i].substr(0, colon));
    const bool key_ok = !key.empty() && key.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.") ==
                                            std::string::npos;
    if (!key_ok) {
      throw InputError(where, "expected a `key: value` YAML line, e.g. `slot_s: 4` (got '" + lines[i] + "')");
    }
    const std::string top = key.substr(0, key.find('.'));
    for (const char* f : kFields) {
      if (top == f) throw InputError(where, key + " is a request field; set it there, not in overrides");
    }
    const std::string value = trim(lines[i].substr(colon + 1));
    if (value.empty()) throw InputError(where, key + " has no value (write `" + key + ": null` for null)");
    out.push_back(key + "=" + value);
  }
  return out;
}

void check_mission_start(const PlanRequest& r, const ros::Time& now) {
  const bool own = !r.mission_start.isZero();
  if (!own && r.header.stamp.isZero()) return;
  const ros::Time& start = own ? r.mission_start : r.header.stamp;
  const double offset_s = start.toSec() - now.toSec();  // doubles: no ros::Duration range to leave
  if (std::abs(offset_s) <= kMaxMissionStartOffset_s) return;
  throw InputError(std::string(own ? "mission_start" : "header.stamp (the mission start, mission_start 0)") +
                   ": must be 0 or within " + format_number(kMaxMissionStartOffset_s) +
                   " s (one day) of the planner's clock " + format_number(now.toSec(), 12) + " s (got " +
                   format_number(start.toSec(), 12) + " s, " + format_number(offset_s, 6) + " s away)");
}

PlanInput plan_input_from_request(const PlanRequest& r, const NodeDefaults& d, const std::optional<Vec2>& current_xy) {
  if (!r.header.frame_id.empty() && r.header.frame_id != d.world_frame) {
    throw InputError("header.frame_id", "must be \"\" or the planner's world frame '" + d.world_frame + "' (got '" +
                     r.header.frame_id + "')");
  }
  // Each line's errors name it (overrides[i]); the request fields' name their field alone.
  std::vector<Override> overrides;
  const std::vector<std::string> lines = overrides_from_request(r.overrides);
  for (std::size_t i = 0; i < lines.size(); ++i) overrides.push_back({lines[i], "overrides[" + std::to_string(i) + "]"});
  auto field = [&overrides](const std::string& key_eq_value) { overrides.push_back({key_eq_value, ""}); };
  field("alice=" + yaml_point(r.alice));
  field("bob=" + yaml_point(r.bob));
  if (!r.eve_uncertainty_radius_m.empty() && r.eve_uncertainty_radius_m.size() != r.eves.size()) {
    throw InputError("eve_uncertainty_radius_m", "must be empty or have one radius per eve (got " +
                     std::to_string(r.eve_uncertainty_radius_m.size()) + " for " + std::to_string(r.eves.size()) +
                     " eves)");
  }
  std::string eves = "eves=[";
  for (std::size_t k = 0; k < r.eves.size(); ++k) {
    eves += k ? ", " : "";
    if (r.eve_uncertainty_radius_m.empty()) {
      eves += yaml_point(r.eves[k]);
    } else {  // the scenario's uncertain-eve form; the loader validates the radius, naming eves[k]
      eves += "{position: " + yaml_point(r.eves[k]) + ", uncertainty_radius_m: " + yaml_values::number(r.eve_uncertainty_radius_m[k]) + "}";
    }
  }
  field(eves + "]");
  field(endpoint_override("start", r.start, r.start_point, d.scenario.start, current_xy));
  field(endpoint_override("end", r.end, r.end_point, d.scenario.end, current_xy));
  field("solver.verbose=false");  // the node logs through rosconsole, not stderr

  PlanInput in;
  load_scenario_string(d.scenario_yaml, in.scenario, in.options, overrides);  // validate_scene, validate(options)
  in.mode = parse_plan_mode(r.mode.empty() ? d.mode : r.mode);
  validate(scenario_for_mode(in.scenario, in.mode));  // where fixed endpoints lie (static and ferry ignore them)
  return in;
}

std::string override_line(const std::string& key, double value) { return key + ": " + yaml_values::number(value); }

std::string zones_override(const std::vector<NoFlyZone>& zones) {
  Settings s;  // the settings table's own writer: one way to write zones as YAML
  s.scenario.no_fly_zones = zones;
  return "no_fly_zones: " + find_schema_key("no_fly_zones")->write(s);
}

std::vector<KeepOutZone> zones_to_msg(const std::vector<NoFlyZone>& zones) {
  std::vector<KeepOutZone> out;
  for (const NoFlyZone& z : zones) {
    KeepOutZone m;
    if (z.shape == NoFlyZone::Shape::kCylinder) {
      m.type = KeepOutZone::CYLINDER;
      m.center = to_point(z.center.x(), z.center.y(), 0.0);
      m.radius_m = z.radius_m;
    } else {
      m.type = KeepOutZone::POLYGON;
      for (const Vec2& v : z.vertices) m.vertices.push_back(to_point(v.x(), v.y(), 0.0));
    }
    out.push_back(m);
  }
  return out;
}

geometry_msgs::Point to_point(double x, double y, double z) {
  geometry_msgs::Point p;
  p.x = x;
  p.y = y;
  p.z = z;
  return p;
}

geometry_msgs::Point to_point(const Vec3& v) { return to_point(v.x(), v.y(), v.z()); }

Vec3 to_vec3(const geometry_msgs::Point& p) { return Vec3(p.x, p.y, p.z); }

RelayPlan to_plan_msg(const Scenario& s, const PlannerOptions& options, const SolveResult& r, PlanMode mode,
                      const std::string& frame_id, const ros::Time& stamp, const ros::Time& planned_at) {
  RelayPlan m;
  m.header.frame_id = frame_id;
  m.header.stamp = stamp;
  m.planned_at = planned_at;
  m.mode = to_string(mode);
  m.scenario_yaml = to_yaml(s, options);

  // The geometry again, for rviz and a quick read (scenario_yaml is what counts).
  m.alice = to_point(s.alice);
  m.bob = to_point(s.bob);
  for (const auto& e : s.eves) m.eves.push_back(to_point(e));
  m.eve_uncertainty_radius_m = s.eve_uncertainty_m;
  m.altitude_m = s.altitude_m;
  m.horizon_s = s.horizon_s;
  m.slot_s = s.slot_s;
  m.max_speed_mps = s.max_speed_mps;
  m.fixed_start = s.start.has_value();
  if (s.start) m.start = to_point(s.start->x(), s.start->y(), s.altitude_m);
  m.fixed_end = s.end.has_value();
  if (s.end) m.end = to_point(s.end->x(), s.end->y(), s.altitude_m);
  m.no_fly_zones = zones_to_msg(s.no_fly_zones);
  m.clearance_m = s.clearance_m;
  m.has_flight_area = s.flight_area.has_value();
  if (s.flight_area) {
    m.flight_area_min = to_point(s.flight_area->min_m.x(), s.flight_area->min_m.y(), 0.0);
    m.flight_area_max = to_point(s.flight_area->max_m.x(), s.flight_area->max_m.y(), 0.0);
  }
  m.has_bandwidth = s.bandwidth_hz.has_value();
  m.bandwidth_hz = s.bandwidth_hz.value_or(0.0);

  const Plan& plan = r.plan;
  const int n = plan.slots();
  m.positions.reserve(n);
  for (int i = 0; i < n; ++i) m.positions.push_back(to_point(plan.x_m[i], plan.y_m[i], s.altitude_m));
  m.source_power_w = plan.source_power_w;
  m.relay_power_w = plan.relay_power_w;

  const Evaluation& e = r.evaluation;
  m.rate_relay = e.rate_relay;
  m.rate_bob = e.rate_bob;
  m.rate_eve = e.rate_eve;
  m.avg_secrecy_rate_bps_hz = e.avg_secrecy_rate_bps_hz;
  m.secrecy_rate_bits_per_hz = e.secrecy_rate_bits_per_hz;
  m.secrecy_bits = e.secrecy_bits;
  m.avg_guaranteed_secrecy_rate_bps_hz = e.avg_guaranteed_secrecy_rate_bps_hz;
  m.feasible = e.feasible;
  m.max_violation = e.max_violation;
  m.no_fly_violation_m = e.no_fly_violation_m;
  m.worst_accel_mps2 = e.measures.empty() ? 0.0 : e.measures[family_index("accel")];
  m.worst_constraint = e.max_violation > 0.0 ? e.violations.worst() : "";
  m.propulsion_energy_j = e.propulsion_energy_j;
  m.mean_propulsion_power_w = e.mean_propulsion_power_w;
  m.peak_propulsion_power_w = e.peak_propulsion_power_w;
  m.hover_power_w = s.vehicle.propulsion.hover_power_w();
  m.secrecy_bits_per_hz_per_joule = e.secrecy_bits_per_hz_per_joule;
  m.move_propulsion_power_w = e.move_power_w;
  m.propulsion_note = e.propulsion_note;
  m.status = to_string(r.status);
  m.status_message = r.message;
  m.iterations = r.iterations;
  m.ipopt_iterations = r.ipopt_iterations;
  m.solve_time_s = r.solve_time_s;
  if (n > 0 && plan.source_power_w.size() == static_cast<size_t>(n) && plan.relay_power_w.size() == static_cast<size_t>(n)) {
    const FlightReference reference(s, plan);
    const ReferenceReport rr = report_reference(s, plan, reference, sample_reference(s, reference), e.avg_secrecy_rate_bps_hz);
    m.reference_duration_s = rr.duration_s;
    m.reference_worst_speed_mps = rr.worst_speed_mps;
    m.reference_worst_accel_mps2 = rr.worst_accel_mps2;
    m.reference_worst_yaw_rate_radps = rr.worst_yaw_rate_radps;
    m.reference_start_speed_mps = rr.start_speed_mps;
    m.reference_avg_secrecy_rate_bps_hz = rr.avg_secrecy_rate_bps_hz;
    m.reference_secrecy_ratio = rr.secrecy_ratio;
  }
  return m;
}

RelayPlan to_plan_msg(const Scenario& scenario, const SolveResult& result, PlanMode mode, const std::string& frame_id,
                      const ros::Time& stamp, const ros::Time& planned_at) {
  return to_plan_msg(scenario, PlannerOptions{}, result, mode, frame_id, stamp, planned_at);
}

PlanIterate to_msg(const IterateRecord& rec) {
  PlanIterate m;
  m.outer = rec.outer;
  m.inner = rec.inner;
  m.stage = rec.stage;
  m.member = rec.member;
  m.secrecy_rate_bits_per_hz = rec.secrecy_rate_bits_per_hz;
  m.avg_secrecy_rate_bps_hz = rec.avg_secrecy_rate_bps_hz;
  m.max_violation = rec.max_violation;
  m.feasible = rec.feasible;
  m.ipopt_iterations = rec.ipopt_iterations;
  m.elapsed_s = rec.elapsed_s;
  return m;
}

std::vector<PlanIterate> to_msg(const std::vector<IterateRecord>& history) {
  std::vector<PlanIterate> out;
  out.reserve(history.size());
  for (const auto& rec : history) out.push_back(to_msg(rec));
  return out;
}

Mission mission_from_msg(const RelayPlan& m) {
  if (m.scenario_yaml.empty())
    throw InputError("plan.scenario_yaml", "is empty: a plan carries the scenario it was planned for (from a planner before it?)");
  Mission mission;
  try {
    load_scenario_string(m.scenario_yaml, mission.scenario, mission.options);
  } catch (const InputError& e) {
    throw e.from("plan.scenario_yaml");  // "plan.scenario_yaml: vehicle.yaw_policy: ..."
  }
  return mission;
}

Scenario scenario_from_msg(const RelayPlan& m) { return mission_from_msg(m).scenario; }

Plan plan_from_msg(const RelayPlan& m) {
  const std::size_t n = m.positions.size();
  if (m.source_power_w.size() != n || m.relay_power_w.size() != n) {
    throw InputError("plan", "positions, source_power_w and relay_power_w must have one entry per slot (got " +
                     std::to_string(n) + ", " + std::to_string(m.source_power_w.size()) + ", " +
                     std::to_string(m.relay_power_w.size()) + ")");
  }
  Plan p;
  p.x_m.reserve(n);
  p.y_m.reserve(n);
  for (const auto& q : m.positions) {
    p.x_m.push_back(q.x);
    p.y_m.push_back(q.y);
  }
  p.source_power_w = m.source_power_w;
  p.relay_power_w = m.relay_power_w;
  return p;
}

FlightReference reference_from_msg(const RelayPlan& m, const Scenario& scenario) {
  const Plan plan = plan_from_msg(m);
  if (plan.slots() == 0) throw InputError("plan", "has no slots, so no flight reference");
  return FlightReference(scenario, plan);
}

FlightReference reference_from_msg(const RelayPlan& m) { return reference_from_msg(m, scenario_from_msg(m)); }

}  // namespace ros_bridge
}  // namespace uav_relay_planner
