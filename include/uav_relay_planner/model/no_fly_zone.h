// No-fly zones (vertical cylinders and convex prisms blocking the flight altitude), the optional
// flight area, and the exact geometry every part of the planner shares: the evaluator's incursion
// depth, the OMPL validity checks and the SCP keep-out half-planes all come from here.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace uav_relay_planner {

using Vec2 = Eigen::Vector2d;

// Largest number of no-fly zones we accept (each adds 2 rows per slot per zone to every SCP step).
constexpr int kMaxNoFlyZones = 32;
// Vertices a polygon zone may have.
constexpr int kMaxPolygonVertices = 64;
// Distance every planned point and straight flight keeps from the inflated zones [m], beyond
// clearance_m: the SCP keep-out rows, the OMPL validity checks and the static point search all
// use it, so solver round-off never lands a plan on a zone boundary.
constexpr double kKeepOutMargin_m = 1e-3;

struct NoFlyZone {
  enum class Shape { kCylinder, kPolygon };
  Shape shape = Shape::kCylinder;
  Vec2 center{0.0, 0.0};        // kCylinder: axis (x, y) [m]
  double radius_m = 0.0;        // kCylinder: radius [m]
  std::vector<Vec2> vertices;   // kPolygon: convex polygon (x, y) [m], either orientation

  static NoFlyZone cylinder(const Vec2& center, double radius_m);
  static NoFlyZone polygon(std::vector<Vec2> vertices);
};

// Rectangle the UAV must stay inside (inclusive).
struct FlightArea {
  Vec2 min_m{0.0, 0.0};  // lower-left corner (min x, min y) [m]
  Vec2 max_m{0.0, 0.0};  // upper-right corner (max x, max y) [m]
  bool contains(const Vec2& p) const;
  double outside_m(const Vec2& p) const;  // distance outside the rectangle, 0 inside
};

// Throws InputError for `field` (e.g. "no_fly_zones[2]"): finite numbers, radius > 0, polygon
// with at least 3 vertices, not collinear, convex, at most 64 vertices.
void validate_zone(const NoFlyZone& zone, const std::string& field);
void validate_flight_area(const FlightArea& area, const std::string& field);

// Signed distance from p to the zone's boundary: > 0 outside, < 0 inside.
double signed_distance_m(const NoFlyZone& zone, const Vec2& p);

// How deep p lies inside the zone inflated by `clearance_m` (> 0 inside, <= 0 outside).
double penetration_m(const NoFlyZone& zone, const Vec2& p, double clearance_m);

// Deepest penetration of any point of the segment a-b into the inflated zone. The signed
// distance to a convex set is convex, so along a segment the penetration is concave and its
// maximum is found by a bracketing search to 1e-9 of the length.
double segment_penetration_m(const NoFlyZone& zone, const Vec2& a, const Vec2& b, double clearance_m);

// Support point: a point of the zone maximising u.z (u a unit vector); the inflated zone's
// boundary point facing u is support_point(zone, u) + c * u.
Vec2 support_point(const NoFlyZone& zone, const Vec2& unit);
// Support function h(u) = u.support_point(u): the zone inflated by c lies in {z : u.z <= h(u) + c}.
double support_m(const NoFlyZone& zone, const Vec2& unit);

// A half-plane {q : normal.q >= offset_m} that contains no point of the inflated zone.
struct HalfPlane {
  Vec2 normal{1.0, 0.0};  // unit
  double offset_m = 0.0;
  double slack_m(const Vec2& q) const { return normal.dot(q) - offset_m; }  // >= 0: allowed
};

// The separating half-plane for segment a-b (a == b for a point): the supporting line of the
// inflated zone facing the segment's nearest point, so a segment outside the zone lies inside
// its half-plane and keeps its distance as slack. For a segment that cuts the zone the normal
// points from the zone's centre towards the segment's middle.
HalfPlane separating_half_plane(const NoFlyZone& zone, const Vec2& a, const Vec2& b, double clearance_m);

// Centre of the zone (cylinder axis, polygon vertex mean), and the radius of the smallest circle
// about that centre holding the zone.
Vec2 zone_center(const NoFlyZone& zone);
double bounding_radius_m(const NoFlyZone& zone);

// Deepest incursion of the path into any zone (inflated) or out of the area, over the points
// and the segments between consecutive points; 0 when clear.
double path_incursion_m(const std::vector<NoFlyZone>& zones, double clearance_m,
                        const std::optional<FlightArea>& area, const std::vector<Vec2>& path);

}  // namespace uav_relay_planner
