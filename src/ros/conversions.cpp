// ROS messages <-> core types (conversions.h).
#include "uav_relay_planner/ros/conversions.h"

#include <algorithm>
#include <cmath>

#include "uav_relay_planner/evaluator.h"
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
    throw InputError(field + ": at most " + std::to_string(kMaxNoFlyZones) + " zones (got " + std::to_string(msgs.size()) + ")");
  }
  std::vector<NoFlyZone> zones;
  for (std::size_t i = 0; i < msgs.size(); ++i) zones.push_back(zone_from_msg(msgs[i], field + "[" + std::to_string(i) + "]"));
  return zones;
}

namespace {

// The service request and the action goal have the same fields.
template <typename Request>
PlanInput plan_input(const Request& r, const NodeDefaults& d) {
  PlanInput in;
  Scenario& s = in.scenario;
  PlannerOptions& o = in.options;
  s = d.scenario;
  o = d.options;

  s.alice = to_vec3(r.alice);
  s.bob = to_vec3(r.bob);
  s.eves.clear();
  for (const auto& e : r.eves) s.eves.push_back(to_vec3(e));

  // 0 = the node's default. NaN compares unequal to 0, so it reaches validate(), which names it.
  auto pick = [](double requested, double fallback) { return requested != 0.0 ? requested : fallback; };
  s.altitude_m = pick(r.altitude_m, s.altitude_m);
  s.horizon_s = pick(r.horizon_s, s.horizon_s);
  s.slot_s = pick(r.slot_s, s.slot_s);
  s.max_speed_mps = pick(r.max_speed_mps, s.max_speed_mps);
  s.source_power_dbm = pick(r.source_power_dbm, s.source_power_dbm);
  s.relay_power_dbm = pick(r.relay_power_dbm, s.relay_power_dbm);
  s.ref_snr_db = pick(r.ref_snr_db, s.ref_snr_db);

  if (r.free_start && r.fixed_start) {
    throw InputError("start: free_start and fixed_start are both true (set at most one)");
  }
  if (r.free_start) s.start.reset();
  if (r.fixed_start) s.start = Vec2(r.start.x, r.start.y);
  if (r.free_end && r.fixed_end) {
    throw InputError("end: free_end and fixed_end are both true (set at most one)");
  }
  if (r.free_end) s.end.reset();
  if (r.fixed_end) s.end = Vec2(r.end.x, r.end.y);
  if (r.clear_zones && !r.no_fly_zones.empty()) {
    throw InputError("no_fly_zones: clear_zones is true but " + std::to_string(r.no_fly_zones.size()) +
                     " zones were sent (set one or the other)");
  }
  if (r.clear_zones) s.no_fly_zones.clear();
  if (!r.no_fly_zones.empty()) s.no_fly_zones = zones_from_msg(r.no_fly_zones, "no_fly_zones");
  s.clearance_m = pick(r.clearance_m, s.clearance_m);
  if (r.free_flight_area && r.fixed_flight_area) {
    throw InputError("flight_area: free_flight_area and fixed_flight_area are both true (set at most one)");
  }
  if (r.free_flight_area) s.flight_area.reset();
  if (r.fixed_flight_area)
    s.flight_area = FlightArea{Vec2(r.flight_area_min.x, r.flight_area_min.y), Vec2(r.flight_area_max.x, r.flight_area_max.y)};
  if (r.no_accel_limit && r.max_accel_mps2 != 0.0) {
    throw InputError("max_accel_mps2: no_accel_limit is true but max_accel_mps2 is " + format_number(r.max_accel_mps2) +
                     " (set one or the other)");
  }
  if (r.no_accel_limit) s.max_accel_mps2.reset();
  if (r.max_accel_mps2 != 0.0) s.max_accel_mps2 = r.max_accel_mps2;  // validate() checks it

  if (r.max_outer_iterations != 0) o.max_outer_iterations = r.max_outer_iterations;
  if (r.max_inner_iterations != 0) o.max_inner_iterations = r.max_inner_iterations;
  if (r.ipopt_max_iterations != 0) o.ipopt_max_iterations = r.ipopt_max_iterations;
  o.time_limit_s = pick(r.time_limit_s, o.time_limit_s);
  o.verbose = false;  // the node logs through rosconsole, not stderr

  in.mode = parse_plan_mode(r.mode.empty() ? d.mode : r.mode);
  validate(scenario_for_mode(s, in.mode));  // static and ferry ignore the endpoints
  validate(o);
  return in;
}

std_msgs::ColorRGBA color(float r, float g, float b, float a = 1.0f) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

// blue (0) -> green (0.5) -> red (1)
std_msgs::ColorRGBA heat(double f) {
  f = std::clamp(std::isfinite(f) ? f : 0.0, 0.0, 1.0);
  const float r = static_cast<float>(std::clamp(2.0 * f - 1.0, 0.0, 1.0));
  const float b = static_cast<float>(std::clamp(1.0 - 2.0 * f, 0.0, 1.0));
  const float g = 1.0f - r - b;
  return color(r, g, b);
}

visualization_msgs::Marker base_marker(const RelayPlan& p, const std::string& ns, int id, int type) {
  visualization_msgs::Marker m;
  m.header = p.header;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.frame_locked = false;
  return m;
}

}  // namespace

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

PlanInput plan_input_from_request(const PlanRelayRequest& request, const NodeDefaults& defaults) {
  return plan_input(request, defaults);
}

PlanInput plan_input_from_goal(const PlanRelayGoal& goal, const NodeDefaults& defaults) {
  return plan_input(goal, defaults);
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
                      const ros::Time& stamp) {
  RelayPlan m;
  m.header.frame_id = frame_id;
  m.header.stamp = stamp;
  m.mode = to_string(mode);

  m.alice = to_point(s.alice);
  m.bob = to_point(s.bob);
  for (const auto& e : s.eves) m.eves.push_back(to_point(e));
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
  m.feasible = e.feasible;
  m.max_violation = e.max_violation;
  m.no_fly_violation_m = e.no_fly_violation_m;
  m.max_accel_mps2 = s.max_accel_mps2.value_or(0.0);
  m.worst_accel_mps2 = e.measures.empty() ? 0.0 : e.measures[family_index("accel")];
  m.worst_constraint = e.max_violation > 0.0 ? e.violations.worst() : "";
  m.status = to_string(r.status);
  m.status_message = r.message;
  m.iterations = r.iterations;
  m.ipopt_iterations = r.ipopt_iterations;
  m.solve_time_s = r.solve_time_s;
  return m;
}

PlanIterate to_msg(const IterateRecord& rec) {
  PlanIterate m;
  m.outer = rec.outer;
  m.inner = rec.inner;
  m.stage = rec.stage;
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
  return s;
}

Plan plan_from_msg(const RelayPlan& m) {
  const std::size_t n = m.positions.size();
  if (m.source_power_w.size() != n || m.relay_power_w.size() != n) {
    throw InputError("plan: positions, source_power_w and relay_power_w must have one entry per slot (got " +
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

nav_msgs::Path to_path_msg(const RelayPlan& m) {
  nav_msgs::Path path;
  path.header = m.header;
  const std::size_t n = m.positions.size();
  path.poses.reserve(n);
  double yaw = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    geometry_msgs::PoseStamped ps;
    ps.header.frame_id = m.header.frame_id;
    const double t = (static_cast<double>(i) + 0.5) * m.slot_s;
    ps.header.stamp = m.header.stamp + ros::Duration(std::isfinite(t) ? t : 0.0);
    ps.pose.position = m.positions[i];
    // Heading along the next move (the last pose keeps the previous heading).
    if (i + 1 < n) {
      const double dx = m.positions[i + 1].x - m.positions[i].x;
      const double dy = m.positions[i + 1].y - m.positions[i].y;
      if (std::hypot(dx, dy) > 1e-9) yaw = std::atan2(dy, dx);
    }
    ps.pose.orientation.z = std::sin(yaw / 2.0);
    ps.pose.orientation.w = std::cos(yaw / 2.0);
    path.poses.push_back(ps);
  }
  return path;
}

visualization_msgs::MarkerArray to_marker_array(const RelayPlan& p) {
  using visualization_msgs::Marker;
  visualization_msgs::MarkerArray out;

  Marker clear;
  clear.header = p.header;
  clear.action = Marker::DELETEALL;
  out.markers.push_back(clear);

  const double node_size = 40.0;  // the scene is kilometres wide
  auto node = [&](const std::string& label, const geometry_msgs::Point& at, int id, const std_msgs::ColorRGBA& c) {
    Marker m = base_marker(p, "nodes", id, Marker::SPHERE);
    m.pose.position = at;
    m.scale.x = m.scale.y = m.scale.z = node_size;
    m.color = c;
    out.markers.push_back(m);
    Marker t = base_marker(p, "labels", id, Marker::TEXT_VIEW_FACING);
    t.pose.position = at;
    t.pose.position.z += 1.5 * node_size;
    t.scale.z = node_size;
    t.color = color(1, 1, 1);
    t.text = label;
    out.markers.push_back(t);
  };
  node("Alice", p.alice, 0, color(0.1f, 0.8f, 0.1f));
  node("Bob", p.bob, 1, color(0.1f, 0.4f, 1.0f));
  for (std::size_t k = 0; k < p.eves.size(); ++k) {
    node("Eve " + std::to_string(k), p.eves[k], 2 + static_cast<int>(k), color(0.9f, 0.1f, 0.1f));
  }

  // Start / end: the plan's first and last slot, and the fixed endpoints when there are any.
  auto cube = [&](const std::string& ns, int id, const geometry_msgs::Point& at, const std_msgs::ColorRGBA& c,
                  double size) {
    Marker m = base_marker(p, ns, id, Marker::CUBE);
    m.pose.position = at;
    m.scale.x = m.scale.y = m.scale.z = size;
    m.color = c;
    out.markers.push_back(m);
  };
  if (!p.positions.empty()) {
    cube("endpoints", 0, p.positions.front(), color(0.2f, 1.0f, 0.2f), 30.0);
    cube("endpoints", 1, p.positions.back(), color(1.0f, 0.6f, 0.0f), 30.0);
  }
  if (p.fixed_start) cube("endpoints", 2, p.start, color(0.2f, 1.0f, 0.2f, 0.4f), 45.0);
  if (p.fixed_end) cube("endpoints", 3, p.end, color(1.0f, 0.6f, 0.0f, 0.4f), 45.0);

  // No-fly zones: translucent red prisms from the ground to above the flight altitude.
  const double zone_height = 1.5 * std::max(p.altitude_m, 1.0);
  for (std::size_t i = 0; i < p.no_fly_zones.size(); ++i) {
    const auto& z = p.no_fly_zones[i];
    const int id = static_cast<int>(i);
    if (z.type == KeepOutZone::CYLINDER) {
      Marker m = base_marker(p, "no_fly_zones", id, Marker::CYLINDER);
      m.pose.position = to_point(z.center.x, z.center.y, 0.5 * zone_height);
      m.scale.x = m.scale.y = 2.0 * z.radius_m;
      m.scale.z = zone_height;
      m.color = color(1.0f, 0.1f, 0.1f, 0.35f);
      out.markers.push_back(m);
    } else if (z.vertices.size() >= 3) {
      // Side walls as a triangle list (two triangles per edge) plus the top face as a fan.
      Marker m = base_marker(p, "no_fly_zones", id, Marker::TRIANGLE_LIST);
      m.scale.x = m.scale.y = m.scale.z = 1.0;
      m.color = color(1.0f, 0.1f, 0.1f, 0.35f);
      const std::size_t n = z.vertices.size();
      auto at = [&](std::size_t k, double h) { return to_point(z.vertices[k % n].x, z.vertices[k % n].y, h); };
      for (std::size_t k = 0; k < n; ++k) {
        for (const auto& q : {at(k, 0), at(k + 1, 0), at(k + 1, zone_height), at(k, 0), at(k + 1, zone_height),
                              at(k, zone_height)})
          m.points.push_back(q);
      }
      for (std::size_t k = 1; k + 1 < n; ++k)
        for (const auto& q : {at(0, zone_height), at(k, zone_height), at(k + 1, zone_height)}) m.points.push_back(q);
      out.markers.push_back(m);
    }
    // The clearance margin as a ring at the flight altitude.
    Marker ring = base_marker(p, "no_fly_clearance", id, Marker::LINE_STRIP);
    ring.scale.x = 3.0;
    ring.color = color(1.0f, 0.5f, 0.5f, 0.8f);
    NoFlyZone core;
    try {
      core = zone_from_msg(z, "no_fly_zones[" + std::to_string(i) + "]");
    } catch (const InputError&) {
      continue;  // a zone the core cannot express gets no ring
    }
    // The inflated zone's boundary point facing u: its support point plus clearance along u.
    for (int k = 0; k <= 72 && (core.shape == NoFlyZone::Shape::kCylinder || core.vertices.size() >= 3); ++k) {
      const Vec2 u(std::cos(k * M_PI / 36.0), std::sin(k * M_PI / 36.0));
      const Vec2 q = support_point(core, u) + p.clearance_m * u;
      ring.points.push_back(to_point(q.x(), q.y(), p.altitude_m));
    }
    if (ring.points.size() >= 2) out.markers.push_back(ring);
  }

  // The trajectory, coloured by relay power.
  double max_pr = 0.0;
  for (const double pr : p.relay_power_w) {
    if (std::isfinite(pr)) max_pr = std::max(max_pr, pr);
  }
  Marker line = base_marker(p, "trajectory", 0, Marker::LINE_STRIP);
  line.scale.x = 8.0;
  Marker dots = base_marker(p, "trajectory", 1, Marker::SPHERE_LIST);
  dots.scale.x = dots.scale.y = dots.scale.z = 14.0;
  for (std::size_t i = 0; i < p.positions.size(); ++i) {
    const double pr = i < p.relay_power_w.size() ? p.relay_power_w[i] : 0.0;
    const std_msgs::ColorRGBA c = heat(max_pr > 0.0 ? pr / max_pr : 0.0);
    line.points.push_back(p.positions[i]);
    line.colors.push_back(c);
    dots.points.push_back(p.positions[i]);
    dots.colors.push_back(c);
  }
  line.color = color(1, 1, 1);
  dots.color = color(1, 1, 1);
  if (line.points.size() >= 2) out.markers.push_back(line);
  if (!dots.points.empty()) out.markers.push_back(dots);
  return out;
}

}  // namespace ros_bridge
}  // namespace uav_relay_planner
