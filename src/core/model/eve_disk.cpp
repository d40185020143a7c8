#include "uav_relay_planner/model/eve_disk.h"

#include <cmath>

namespace uav_relay_planner {

EveDisk::EveDisk(const Vec3& eve, double altitude_m, double radius)
    : center_xy(eve.x(), eve.y()),
      vertical_sq_m2((altitude_m - eve.z()) * (altitude_m - eve.z())),
      radius_m(radius) {}

EveDisk::EveDisk(const Scenario& scenario, size_t k)
    : EveDisk(scenario.eves[k], scenario.altitude_m, scenario.eve_radius_m(k)) {}

EveDisk EveDisk::in_units(double metres_per_unit) const {
  EveDisk d = *this;
  d.center_xy = center_xy / metres_per_unit;
  d.vertical_sq_m2 = vertical_sq_m2 / (metres_per_unit * metres_per_unit);
  d.radius_m = radius_m / metres_per_unit;
  return d;
}

double EveDisk::gap_m(const Vec2& q) const { return std::max(0.0, (q - center_xy).norm() - radius_m); }

double EveDisk::gap_sq_m2(const Vec2& q) const {
  if (radius_m <= 0.0) return (q - center_xy).squaredNorm();
  const double s = gap_m(q);
  return s * s;
}

Vec2 EveDisk::nearest_point(const Vec2& q) const {
  const Vec2 d = q - center_xy;
  const double dist = d.norm();
  if (dist <= radius_m) return q;
  return center_xy + d * (radius_m / dist);
}

EveDisk::Tangent EveDisk::gap_sq_tangent(const Vec2& q0) const {
  const Vec2 d = q0 - center_xy;
  if (radius_m <= 0.0) return {d.squaredNorm(), 2.0 * d};
  const double dist = d.norm();
  if (dist <= radius_m) return {0.0, Vec2::Zero()};
  const double s = dist - radius_m;
  return {s * s, (2.0 * s / dist) * d};
}

}  // namespace uav_relay_planner
