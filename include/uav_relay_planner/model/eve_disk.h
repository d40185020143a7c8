// The worst case of an eve known only up to a horizontal disk (scenario.eve_uncertainty_m).
// In a slot the UAV at q is nearest to the disk point on the segment from the estimate towards
// q: with h = altitude - z_eve and s = max(0, |q - e| - r), the worst-case gain is g0/(h^2 + s^2).
// One place for this geometry: the evaluator, the three subproblems and the robust report use it.
#pragma once

#include "uav_relay_planner/model/scenario.h"

namespace uav_relay_planner {

struct EveDisk {
  Vec2 center_xy;         // the estimate's horizontal position [m]
  double vertical_sq_m2;  // h^2 [m^2]
  double radius_m;        // r [m]; 0 = exactly known

  EveDisk(const Scenario& scenario, size_t k);
  EveDisk(const Vec3& eve, double altitude_m, double radius_m);
  // The same disk with lengths divided by `metres_per_unit` (the NLPs work in km).
  EveDisk in_units(double metres_per_unit) const;

  // s = max(0, |q - e| - r) [m].
  double gap_m(const Vec2& q) const;
  // s^2 [m^2]; exactly |q - e|^2 when r = 0 (the nominal eve, same numbers as before).
  double gap_sq_m2(const Vec2& q) const;
  // h^2 + s^2: the squared distance to the disk point nearest the UAV [m^2].
  double worst_distance_sq_m2(const Vec2& q) const { return gap_sq_m2(q) + vertical_sq_m2; }
  // That point (the UAV's own xy when it is over the disk).
  Vec2 nearest_point(const Vec2& q) const;

  // s^2 is convex in q (the square of a nonnegative convex function), so its tangent at q0 is a
  // global lower bound: s^2(q) >= value + gradient . (q - q0). Over the disk it is 0 (s = 0).
  struct Tangent {
    double value;
    Vec2 gradient;
  };
  Tangent gap_sq_tangent(const Vec2& q0) const;
};

}  // namespace uav_relay_planner
