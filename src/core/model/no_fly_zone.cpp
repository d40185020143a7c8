#include "uav_relay_planner/model/no_fly_zone.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "uav_relay_planner/model/format.h"
#include "uav_relay_planner/model/input_error.h"
#include "uav_relay_planner/model/limits.h"

namespace uav_relay_planner {

namespace {

// Finite and inside the documented coordinate range (limits.h).
bool in_range(const Vec2& p) { return p.allFinite() && p.cwiseAbs().maxCoeff() <= kMaxCoordinate_m; }
const std::string kRange = " in [-" + format_number(kMaxCoordinate_m) + ", " + format_number(kMaxCoordinate_m) + "] m";

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Closest point to p on segment a-b.
Vec2 closest_on_segment(const Vec2& a, const Vec2& b, const Vec2& p) {
  const Vec2 d = b - a;
  const double len_sq = d.squaredNorm();
  if (len_sq <= 0.0) return a;
  return a + std::clamp((p - a).dot(d) / len_sq, 0.0, 1.0) * d;
}

bool polygon_contains(const std::vector<Vec2>& v, const Vec2& p) {
  bool positive = false, negative = false;
  for (size_t i = 0; i < v.size(); ++i) {
    const double c = cross(v[(i + 1) % v.size()] - v[i], p - v[i]);
    positive |= c > 0.0;
    negative |= c < 0.0;
  }
  return !(positive && negative);
}

double polygon_boundary_distance(const std::vector<Vec2>& v, const Vec2& p) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < v.size(); ++i)
    best = std::min(best, (closest_on_segment(v[i], v[(i + 1) % v.size()], p) - p).norm());
  return best;
}

bool segments_intersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  return ((d1 > 0.0) != (d2 > 0.0)) && ((d3 > 0.0) != (d4 > 0.0)) && d1 != 0.0 && d2 != 0.0 && d3 != 0.0 &&
         d4 != 0.0;
}

// Nearest pair (on segment, on zone) when they are disjoint; false when the segment touches or
// cuts the zone (uninflated).
bool nearest_pair(const NoFlyZone& zone, const Vec2& a, const Vec2& b, Vec2& on_segment, Vec2& on_zone) {
  if (zone.shape == NoFlyZone::Shape::kCylinder) {
    on_segment = closest_on_segment(a, b, zone.center);
    const Vec2 d = on_segment - zone.center;
    if (d.norm() <= zone.radius_m) return false;
    on_zone = zone.center + zone.radius_m * d.normalized();
    return true;
  }
  const std::vector<Vec2>& v = zone.vertices;
  if (polygon_contains(v, a) || polygon_contains(v, b)) return false;
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < v.size(); ++i) {
    const Vec2& c = v[i];
    const Vec2& d = v[(i + 1) % v.size()];
    if (segments_intersect(a, b, c, d)) return false;
    for (const Vec2& end : {a, b}) {  // segment ends against the polygon's edges
      const Vec2 z = closest_on_segment(c, d, end);
      if ((z - end).norm() < best) { best = (z - end).norm(); on_segment = end; on_zone = z; }
    }
    const Vec2 s = closest_on_segment(a, b, c);  // polygon vertices against the segment
    if ((s - c).norm() < best) { best = (s - c).norm(); on_segment = s; on_zone = c; }
  }
  return best > 0.0;
}

// Radius of the smallest circle about `center` (the zone's centre) holding the zone.
double radius_about(const NoFlyZone& zone, const Vec2& center) {
  if (zone.shape == NoFlyZone::Shape::kCylinder) return zone.radius_m;
  double r = 0.0;
  for (const Vec2& v : zone.vertices) r = std::max(r, (v - center).norm());
  return r;
}

[[noreturn]] void fail(const std::string& field, const std::string& rule) { throw InputError(field, rule); }

}  // namespace

NoFlyZone NoFlyZone::cylinder(const Vec2& center, double radius_m) {
  NoFlyZone z;
  z.shape = Shape::kCylinder;
  z.center = center;
  z.radius_m = radius_m;
  return z;
}

NoFlyZone NoFlyZone::polygon(std::vector<Vec2> vertices) {
  NoFlyZone z;
  z.shape = Shape::kPolygon;
  z.vertices = std::move(vertices);
  return z;
}

bool FlightArea::contains(const Vec2& p) const { return outside_m(p) <= 0.0; }

double FlightArea::outside_m(const Vec2& p) const {
  const Vec2 below = (min_m - p).cwiseMax(0.0), above = (p - max_m).cwiseMax(0.0);
  return (below + above).norm();
}

void validate_zone(const NoFlyZone& zone, const std::string& field) {
  if (zone.shape == NoFlyZone::Shape::kCylinder) {
    if (!in_range(zone.center)) fail(field + ".center", "every coordinate must be a finite number" + kRange);
    if (!std::isfinite(zone.radius_m) || zone.radius_m <= 0.0 || zone.radius_m > kMaxLength_m)
      fail(field + ".radius_m", "must be a finite number in (0, " + format_number(kMaxLength_m) + "] m (got " +
                                    format_number(zone.radius_m) + ")");
    return;
  }
  const std::vector<Vec2>& v = zone.vertices;
  const std::string where = field + ".vertices";
  if (v.size() < 3 || static_cast<int>(v.size()) > kMaxPolygonVertices)
    fail(where, "a polygon needs between 3 and " + std::to_string(kMaxPolygonVertices) + " vertices (got " +
                    std::to_string(v.size()) + ")");
  double scale = 0.0;
  for (size_t i = 0; i < v.size(); ++i) {
    if (!in_range(v[i])) fail(where + "[" + std::to_string(i) + "]", "every coordinate must be a finite number" + kRange);
    scale = std::max(scale, (v[i] - v[0]).norm());
  }
  // Convex: every turn has the same sign (collinear turns allowed), and the area is not zero.
  double area2 = 0.0;
  int sign = 0;
  for (size_t i = 0; i < v.size(); ++i) {
    const Vec2& a = v[i];
    const Vec2& b = v[(i + 1) % v.size()];
    const Vec2& c = v[(i + 2) % v.size()];
    area2 += cross(a, b);
    const double turn = cross(b - a, c - b);
    if (std::abs(turn) <= 1e-12 * scale * scale) continue;
    const int s = turn > 0.0 ? 1 : -1;
    if (sign != 0 && s != sign)
      fail(where, "must be a convex polygon with its vertices in order (the turn at vertex " +
                      std::to_string((i + 1) % v.size()) + " goes the other way)");
    sign = s;
  }
  if (sign == 0 || std::abs(area2) <= 1e-9 * scale * scale)
    fail(where, "must not be collinear (the polygon has no area)");
  // Turning the same way at every vertex still allows a star that winds twice: total |area| check.
  double winding = 0.0;
  for (size_t i = 0; i < v.size(); ++i) {
    const Vec2 e1 = v[(i + 1) % v.size()] - v[i], e2 = v[(i + 2) % v.size()] - v[(i + 1) % v.size()];
    winding += std::atan2(cross(e1, e2), e1.dot(e2));
  }
  if (std::abs(std::abs(winding) - 2.0 * M_PI) > 1e-6)
    fail(where, "must be a simple convex polygon (its edges wind around more than once)");
}

void validate_flight_area(const FlightArea& area, const std::string& field) {
  if (!in_range(area.min_m) || !in_range(area.max_m)) fail(field, "every bound must be a finite number" + kRange);
  if (!(area.min_m.x() < area.max_m.x()) || !(area.min_m.y() < area.max_m.y()))
    fail(field, "needs min_x < max_x and min_y < max_y");
}

double signed_distance_m(const NoFlyZone& zone, const Vec2& p) {
  if (zone.shape == NoFlyZone::Shape::kCylinder) return (p - zone.center).norm() - zone.radius_m;
  const double d = polygon_boundary_distance(zone.vertices, p);
  return polygon_contains(zone.vertices, p) ? -d : d;
}

double penetration_m(const NoFlyZone& zone, const Vec2& p, double clearance_m) {
  return clearance_m - signed_distance_m(zone, p);
}

double segment_penetration_m(const NoFlyZone& zone, const Vec2& a, const Vec2& b, double clearance_m) {
  const Vec2 center = zone_center(zone);
  const double reach = radius_about(zone, center) + clearance_m;
  const double miss = (closest_on_segment(a, b, center) - center).norm() - reach;
  // A cylinder is its bounding circle, so -miss is exact; for a polygon far away it is an upper
  // bound of the (negative) exact value.
  if (zone.shape == NoFlyZone::Shape::kCylinder || miss > 0.0) return -miss;
  Vec2 on_segment, on_zone;
  if (nearest_pair(zone, a, b, on_segment, on_zone)) return clearance_m - (on_segment - on_zone).norm();
  // The segment enters the polygon: maximise the concave penetration along it.
  auto depth = [&](double t) { return penetration_m(zone, a + t * (b - a), clearance_m); };
  double lo = 0.0, hi = 1.0;
  const double golden = 0.5 * (std::sqrt(5.0) - 1.0);
  double t1 = hi - golden * (hi - lo), t2 = lo + golden * (hi - lo);
  double f1 = depth(t1), f2 = depth(t2);
  while (hi - lo > 1e-9) {
    if (f1 < f2) { lo = t1; t1 = t2; f1 = f2; t2 = lo + golden * (hi - lo); f2 = depth(t2); }
    else { hi = t2; t2 = t1; f2 = f1; t1 = hi - golden * (hi - lo); f1 = depth(t1); }
  }
  return std::max({f1, f2, depth(0.0), depth(1.0)});
}

Vec2 support_point(const NoFlyZone& zone, const Vec2& unit) {
  if (zone.shape == NoFlyZone::Shape::kCylinder) return zone.center + zone.radius_m * unit;
  Vec2 best = zone.vertices.front();
  for (const Vec2& v : zone.vertices)
    if (unit.dot(v) > unit.dot(best)) best = v;
  return best;
}

double support_m(const NoFlyZone& zone, const Vec2& unit) { return unit.dot(support_point(zone, unit)); }

HalfPlane separating_half_plane(const NoFlyZone& zone, const Vec2& a, const Vec2& b, double clearance_m) {
  Vec2 on_segment, on_zone, normal;
  if (nearest_pair(zone, a, b, on_segment, on_zone)) {
    normal = (on_segment - on_zone).normalized();
  } else {
    normal = 0.5 * (a + b) - zone_center(zone);
    if (normal.norm() <= 1e-9 * std::max(1.0, zone_center(zone).norm())) {
      const Vec2 d = b - a;
      normal = d.norm() > 0.0 ? Vec2(-d.y(), d.x()) : Vec2(1.0, 0.0);
    }
    normal.normalize();
  }
  HalfPlane h;
  h.normal = normal;
  h.offset_m = support_m(zone, normal) + clearance_m;
  return h;
}

Vec2 zone_center(const NoFlyZone& zone) {
  if (zone.shape == NoFlyZone::Shape::kCylinder) return zone.center;
  Vec2 c = Vec2::Zero();
  for (const Vec2& v : zone.vertices) c += v / double(zone.vertices.size());
  return c;
}

double bounding_radius_m(const NoFlyZone& zone) { return radius_about(zone, zone_center(zone)); }

double path_incursion_m(const std::vector<NoFlyZone>& zones, double clearance_m,
                        const std::optional<FlightArea>& area, const std::vector<Vec2>& path) {
  double worst = 0.0;
  for (size_t i = 0; i < path.size(); ++i) {
    const Vec2& a = path[i];
    const Vec2& b = i + 1 < path.size() ? path[i + 1] : path[i];
    if (area) worst = std::max(worst, area->outside_m(a));  // the rectangle is convex: points suffice
    for (const NoFlyZone& zone : zones) worst = std::max(worst, segment_penetration_m(zone, a, b, clearance_m));
  }
  return worst;
}

}  // namespace uav_relay_planner
