// The rviz view of a plan (markers.h).
#include "uav_relay_planner/ros/markers.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "uav_relay_planner/model/format.h"
#include "uav_relay_planner/model/no_fly_zone.h"
#include "uav_relay_planner/ros/conversions.h"

namespace uav_relay_planner {
namespace ros_bridge {

namespace {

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

// Below the scene's south-west corner: the colour scale of the trajectory, five swatches from 0 to
// the plan's largest relay power, each with its value in mW.
void add_power_legend(const RelayPlan& p, double max_pr_w, visualization_msgs::MarkerArray& out) {
  using visualization_msgs::Marker;
  double min_x = std::min(p.alice.x, p.bob.x), min_y = std::min(p.alice.y, p.bob.y);
  for (const auto& q : p.eves) {
    min_x = std::min(min_x, q.x);
    min_y = std::min(min_y, q.y);
  }
  for (const auto& q : p.positions) {
    min_x = std::min(min_x, q.x);
    min_y = std::min(min_y, q.y);
  }
  if (!std::isfinite(min_x) || !std::isfinite(min_y)) return;
  const double text_m = 40.0, step_m = 160.0, y = min_y - 300.0;
  Marker title = base_marker(p, "legend", 0, Marker::TEXT_VIEW_FACING);
  title.pose.position = to_point(min_x + 2.0 * step_m, y + 90.0, 0.0);
  title.scale.z = text_m;
  title.color = color(1, 1, 1);
  title.text = max_pr_w > 0.0 ? "relay power (trajectory colour)" : "relay power: silent in every slot (all blue)";
  out.markers.push_back(title);
  if (!(max_pr_w > 0.0)) return;
  for (int k = 0; k <= 4; ++k) {
    const double f = k / 4.0;
    Marker swatch = base_marker(p, "legend", 1 + 2 * k, Marker::CUBE);
    swatch.pose.position = to_point(min_x + k * step_m, y, 0.0);
    swatch.scale.x = swatch.scale.y = swatch.scale.z = 50.0;
    swatch.color = heat(f);
    out.markers.push_back(swatch);
    Marker value = base_marker(p, "legend", 2 + 2 * k, Marker::TEXT_VIEW_FACING);
    value.pose.position = to_point(min_x + k * step_m, y - 70.0, 0.0);
    value.scale.z = 0.8 * text_m;
    value.color = color(1, 1, 1);
    value.text = format_number(1e3 * f * max_pr_w, 3) + " mW";
    out.markers.push_back(value);
  }
}

}  // namespace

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
    t.pose.position.y += 2.0 * node_size;  // north of the node: its tf frame name is drawn at the node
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
  add_power_legend(p, max_pr, out);
  return out;
}

}  // namespace ros_bridge
}  // namespace uav_relay_planner
