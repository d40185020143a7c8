// ROS messages <-> core types (conversions.h).
#include "uav_relay_planner/ros/conversions.h"

#include <algorithm>
#include <cmath>

#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/flight/reference.h"
#include "uav_relay_planner/io/scenario_io.h"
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
  return "[" + yaml_double(p.x) + ", " + yaml_double(p.y) + ", " + yaml_double(p.z) + "]";
}

std::string yaml_xy(double x, double y) { return "[" + yaml_double(x) + ", " + yaml_double(y) + "]"; }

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
      throw InputError(where + ": expected a `key: value` YAML line, e.g. `slot_s: 4` (got '" + lines[i] + "')");
    }
    const std::string top = key.substr(0, key.find('.'));
    for (const char* f : kFields) {
      if (top == f) throw InputError(where + ": " + key + " is a request field; set it there, not in overrides");
    }
    const std::string value = trim(lines[i].substr(colon + 1));
    if (value.empty()) throw InputError(where + ": " + key + " has no value (write `" + key + ": null` for null)");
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
  std::vector<std::string> overrides = overrides_from_request(r.overrides);
  overrides.push_back("alice=" + yaml_point(r.alice));
  overrides.push_back("bob=" + yaml_point(r.bob));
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
      eves += "{position: " + yaml_point(r.eves[k]) + ", uncertainty_radius_m: " + yaml_double(r.eve_uncertainty_radius_m[k]) + "}";
    }
  }
  overrides.push_back(eves + "]");
  overrides.push_back(endpoint_override("start", r.start, r.start_point, d.scenario.start, current_xy));
  overrides.push_back(endpoint_override("end", r.end, r.end_point, d.scenario.end, current_xy));
  overrides.push_back("solver.verbose=false");  // the node logs through rosconsole, not stderr

  PlanInput in;
  try {
    load_scenario_string(d.scenario_yaml, in.scenario, in.options, overrides);  // validate_scene, validate(options)
  } catch (const InputError& e) {
    // The core speaks of the CLI's --set; here a line came from `overrides` or is a request field.
    std::string what = e.what();
    if (what.rfind("--set ", 0) != 0) throw;
    what = what.substr(6);
    for (const std::string& line : r.overrides) {
      const std::string key = trim(line.substr(0, line.find(':')));
      if (what.rfind(key, 0) == 0) throw InputError("overrides", "" + what);
    }
    throw InputError(what);
  }
  in.mode = parse_plan_mode(r.mode.empty() ? d.mode : r.mode);
  validate(scenario_for_mode(in.scenario, in.mode));  // where fixed endpoints lie (static and ferry ignore them)
  return in;
}

std::string override_line(const std::string& key, double value) { return key + ": " + yaml_double(value); }

std::string zones_override(const std::vector<NoFlyZone>& zones) {
  std::string out = "no_fly_zones: [";
  for (std::size_t i = 0; i < zones.size(); ++i) {
    const NoFlyZone& z = zones[i];
    out += i ? ", " : "";
    if (z.shape == NoFlyZone::Shape::kCylinder) {
      out += "{center: " + yaml_xy(z.center.x(), z.center.y()) + ", radius_m: " + yaml_double(z.radius_m) + "}";
    } else {
      out += "{vertices: [";
      for (std::size_t k = 0; k < z.vertices.size(); ++k) {
        out += (k ? ", " : "") + yaml_xy(z.vertices[k].x(), z.vertices[k].y());
      }
      out += "]}";
    }
  }
  return out + "]";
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

RelayPlan to_plan_msg(const Scenario& s, const SolveResult& r, PlanMode mode, const std::string& frame_id,
                      const ros::Time& stamp, const ros::Time& planned_at) {
  RelayPlan m;
  m.header.frame_id = frame_id;
  m.header.stamp = stamp;
  m.planned_at = planned_at;
  m.mode = to_string(mode);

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
  m.source_power_dbm = s.source_power_dbm;
  m.relay_power_dbm = s.relay_power_dbm;
  m.ref_snr_db = s.ref_snr_db;
  m.bandwidth_hz = s.bandwidth_hz.value_or(0.0);
  m.no_fly_zones = zones_to_msg(s.no_fly_zones);
  m.clearance_m = s.clearance_m;
  m.has_flight_area = s.flight_area.has_value();
  if (s.flight_area) {
    m.flight_area_min = to_point(s.flight_area->min_m.x(), s.flight_area->min_m.y(), 0.0);
    m.flight_area_max = to_point(s.flight_area->max_m.x(), s.flight_area->max_m.y(), 0.0);
  }

  m.has_initial_state = s.initial_state.has_value();
  if (s.initial_state) {
    const InitialState& st = *s.initial_state;
    m.initial_elapsed_s = st.elapsed_s;
    m.initial_relay_received = st.relay_received_bits_per_hz;
    m.initial_relay_buffer = st.relay_buffer_bits_per_hz;
    m.initial_eve_information = st.eve_information_bits_per_hz;
    m.initial_source_energy_j = st.source_energy_j;
    m.initial_relay_energy_j = st.relay_energy_j;
    m.initial_propulsion_energy_j = st.propulsion_energy_j;
  }
  m.has_energy_budget = s.max_energy_j.has_value();
  m.max_energy_j = s.max_energy_j.value_or(0.0);
  m.energy_reserve_j = s.energy_reserve_j.value_or(0.0);
  m.objective = objective_name(s.objective);

  const VehicleProfile& v = s.vehicle;
  // The velocity it really starts with (a plan from ENDPOINT_CURRENT: the UAV's, in initial_state),
  // so the message alone rebuilds the plan's accel rows and reference.
  const Vec2 start_velocity_mps = s.start_velocity_mps();
  m.start_velocity_mps.x = start_velocity_mps.x();
  m.start_velocity_mps.y = start_velocity_mps.y();
  m.end_at_rest = v.end_at_rest;
  m.max_yaw_rate_radps = v.max_yaw_rate_radps;
  m.max_climb_rate_mps = v.max_climb_rate_mps;
  m.yaw_policy = yaw_policy_name(v.yaw_policy);
  m.yaw_hold_speed_mps = v.yaw_hold_speed_mps;
  m.fixed_yaw_rad = v.fixed_yaw_rad;
  m.setpoint_rate_hz = v.setpoint_rate_hz;
  m.has_start_altitude = v.start_altitude_m.has_value();
  m.start_altitude_m = v.start_altitude_m.value_or(0.0);
  const PropulsionModel& pm = v.propulsion;
  m.propulsion = propulsion_name(pm.kind);
  m.rotary_wing_weight_n = pm.rotary_wing.weight_n;
  m.rotary_wing_air_density_kg_m3 = pm.rotary_wing.air_density_kg_m3;
  m.rotary_wing_rotor_radius_m = pm.rotary_wing.rotor_radius_m;
  m.rotary_wing_rotor_disc_area_m2 = pm.rotary_wing.rotor_disc_area_m2;
  m.rotary_wing_blade_angular_velocity_radps = pm.rotary_wing.blade_angular_velocity_radps;
  m.rotary_wing_rotor_solidity = pm.rotary_wing.rotor_solidity;
  m.rotary_wing_fuselage_drag_ratio = pm.rotary_wing.fuselage_drag_ratio;
  m.rotary_wing_profile_drag_coefficient = pm.rotary_wing.profile_drag_coefficient;
  m.rotary_wing_induced_power_correction = pm.rotary_wing.induced_power_correction;
  m.fixed_wing_c1_kg_per_m = pm.fixed_wing.c1_kg_per_m;
  m.fixed_wing_c2_kg_m3_per_s4 = pm.fixed_wing.c2_kg_m3_per_s4;
  m.fixed_wing_min_speed_mps = pm.fixed_wing.min_speed_mps;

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
  m.max_accel_mps2 = s.max_accel_mps2.value_or(0.0);
  m.worst_accel_mps2 = e.measures.empty() ? 0.0 : e.measures[family_index("accel")];
  m.worst_constraint = e.max_violation > 0.0 ? e.violations.worst() : "";
  m.propulsion_energy_j = e.propulsion_energy_j;
  m.mean_propulsion_power_w = e.mean_propulsion_power_w;
  m.peak_propulsion_power_w = e.peak_propulsion_power_w;
  m.hover_power_w = pm.hover_power_w();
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

Scenario scenario_from_msg(const RelayPlan& m) {
  Scenario s;
  s.alice = to_vec3(m.alice);
  s.bob = to_vec3(m.bob);
  s.eves.clear();
  for (const auto& e : m.eves) s.eves.push_back(to_vec3(e));
  s.eve_uncertainty_m = m.eve_uncertainty_radius_m;
  s.altitude_m = m.altitude_m;
  s.horizon_s = m.horizon_s;
  s.slot_s = m.slot_s;
  s.max_speed_mps = m.max_speed_mps;
  s.start.reset();
  if (m.fixed_start) s.start = Vec2(m.start.x, m.start.y);
  s.end.reset();
  if (m.fixed_end) s.end = Vec2(m.end.x, m.end.y);
  s.source_power_dbm = m.source_power_dbm;
  s.relay_power_dbm = m.relay_power_dbm;
  s.ref_snr_db = m.ref_snr_db;
  s.bandwidth_hz.reset();
  if (m.bandwidth_hz > 0.0) s.bandwidth_hz = m.bandwidth_hz;
  s.no_fly_zones = zones_from_msg(m.no_fly_zones, "plan.no_fly_zones");
  s.clearance_m = m.clearance_m;
  s.flight_area.reset();
  if (m.has_flight_area)
    s.flight_area = FlightArea{Vec2(m.flight_area_min.x, m.flight_area_min.y), Vec2(m.flight_area_max.x, m.flight_area_max.y)};
  s.max_accel_mps2.reset();
  if (m.max_accel_mps2 > 0.0) s.max_accel_mps2 = m.max_accel_mps2;
  s.max_energy_j.reset();
  s.energy_reserve_j.reset();
  if (m.has_energy_budget) {
    s.max_energy_j = m.max_energy_j;
    if (m.energy_reserve_j > 0.0) s.energy_reserve_j = m.energy_reserve_j;
  }
  // A message from before the objective field has an empty one: the default.
  s.objective = m.objective.empty() ? Objective::kSecrecyRate : parse_objective(m.objective, "plan.objective");
  VehicleProfile& v = s.vehicle;
  v.start_velocity_mps = Vec2(m.start_velocity_mps.x, m.start_velocity_mps.y);
  v.end_at_rest = m.end_at_rest;
  v.max_yaw_rate_radps = m.max_yaw_rate_radps;
  v.max_climb_rate_mps = m.max_climb_rate_mps;
  v.yaw_policy = parse_yaw_policy(m.yaw_policy, "plan.yaw_policy");
  v.yaw_hold_speed_mps = m.yaw_hold_speed_mps;
  v.fixed_yaw_rad = m.fixed_yaw_rad;
  v.setpoint_rate_hz = m.setpoint_rate_hz;
  v.start_altitude_m.reset();
  if (m.has_start_altitude) v.start_altitude_m = m.start_altitude_m;
  // A message from before the propulsion fields has an empty name: the default model.
  v.propulsion = PropulsionModel{};
  if (!m.propulsion.empty()) {
    v.propulsion.kind = parse_propulsion(m.propulsion, "plan.propulsion");
    RotaryWingParams& rw = v.propulsion.rotary_wing;
    rw.weight_n = m.rotary_wing_weight_n;
    rw.air_density_kg_m3 = m.rotary_wing_air_density_kg_m3;
    rw.rotor_radius_m = m.rotary_wing_rotor_radius_m;
    rw.rotor_disc_area_m2 = m.rotary_wing_rotor_disc_area_m2;
    rw.blade_angular_velocity_radps = m.rotary_wing_blade_angular_velocity_radps;
    rw.rotor_solidity = m.rotary_wing_rotor_solidity;
    rw.fuselage_drag_ratio = m.rotary_wing_fuselage_drag_ratio;
    rw.profile_drag_coefficient = m.rotary_wing_profile_drag_coefficient;
    rw.induced_power_correction = m.rotary_wing_induced_power_correction;
    FixedWingParams& fw = v.propulsion.fixed_wing;
    fw.c1_kg_per_m = m.fixed_wing_c1_kg_per_m;
    fw.c2_kg_m3_per_s4 = m.fixed_wing_c2_kg_m3_per_s4;
    fw.min_speed_mps = m.fixed_wing_min_speed_mps;
  }
  try {
    validate(v);
  } catch (const InputError& e) {
    const std::string what = e.what();  // "vehicle.<field>: ...": the message has no vehicle block
    throw InputError("plan." + (what.rfind("vehicle.", 0) == 0 ? what.substr(8) : what));
  }
  s.initial_state.reset();
  if (m.has_initial_state) {
    InitialState st;
    st.elapsed_s = m.initial_elapsed_s;
    st.velocity_mps = v.start_velocity_mps;
    st.relay_received_bits_per_hz = m.initial_relay_received;
    st.relay_buffer_bits_per_hz = m.initial_relay_buffer;
    st.eve_information_bits_per_hz = m.initial_eve_information;
    st.source_energy_j = m.initial_source_energy_j;
    st.relay_energy_j = m.initial_relay_energy_j;
    st.propulsion_energy_j = m.initial_propulsion_energy_j;
    s.initial_state = st;
    try {
      validate_initial_state(s);
    } catch (const InputError& e) {
      throw InputError(std::string("plan.") + e.what());  // "plan.initial_state.<field>: ..."
    }
  }
  return s;
}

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

FlightReference reference_from_msg(const RelayPlan& m) {
  const Plan plan = plan_from_msg(m);
  if (plan.slots() == 0) throw InputError("plan", "has no slots, so no flight reference");
  return FlightReference(scenario_from_msg(m), plan);
}

}  // namespace ros_bridge
}  // namespace uav_relay_planner
