#include "uav_relay_planner/families/energy_bound.h"

#include <algorithm>
#include <cmath>

#include "uav_relay_planner/model/propulsion.h"
#include "common.h"

namespace uav_relay_planner {

double induced_slack(double speed_mps, double v0_mps) {
  const double x = speed_mps * speed_mps / (2.0 * v0_mps * v0_mps);
  return 1.0 / std::sqrt(std::sqrt(1.0 + x * x) + x);
}

EnergyBound add_energy_bound(nlp::Problem& problem, const Scenario& sc, const Plan& current,
                             const PositionSet& positions, double scale, const std::string& name) {
  EnergyBound bound;
  const RotaryWingParams& rw = sc.vehicle.propulsion.rotary_wing;
  const double dt = sc.slot_s;
  const double p0 = rw.blade_profile_power_w(), pi = rw.induced_power_w();
  const double v0 = rw.hover_induced_velocity_mps(), tip = rw.tip_speed_mps();
  const double parasite = 0.5 * rw.fuselage_drag_ratio * rw.air_density_kg_m3 * rw.rotor_solidity * rw.rotor_disc_area_m2;
  const families_detail::FlownPoints path(sc, current);
  const std::vector<int>& points = path.points;
  const int moves = static_cast<int>(points.size()) - 1;
  if (moves <= 0) return bound;
  bound.moves = moves;
  const double k = kMetresPerUnit / dt;  // speed of a move of 1 km [m/s]
  const double a_square = 3.0 * p0 * dt * k * k / (tip * tip * scale);
  const double a_cube = parasite * dt * k * k * k / scale;
  const double a_slack = pi * dt / scale;
  // A floor well below the slack at any speed the mobility rows allow keeps y^-2 finite.
  const double floor = 0.5 * induced_slack(2.0 * sc.max_speed_mps, v0);
  const int y = problem.add_variables(name, moves, floor, nlp::kInf, 1.0);
  auto x_of = [&](int p) { return positions.x(p); };
  auto y_of = [&](int p) { return positions.y(p); };

  problem.begin_constraints(name);
  nlp::Row& energy = bound.terms;
  bound.constant = moves * p0 * dt / scale;
  for (int j = 0; j < moves; ++j) {
    const int from = points[j], to = points[j + 1];
    const Vec2 d_km = (path.where(to) - path.where(from)) / kMetresPerUnit;
    const double speed = k * d_km.norm();
    const double yl = std::max(floor, induced_slack(speed, v0));
    problem.set_variable(y + j, floor, nlp::kInf, yl);

    // The move's convex terms, on the free end(s) of the move.
    if (path.fixed(from)) {
      const Vec2 f = path.where(from) / kMetresPerUnit;
      energy.terms.push_back(nlp::sq_dist(x_of(to), y_of(to), a_square, f.x(), f.y()));
      energy.terms.push_back(nlp::dist_cube(x_of(to), y_of(to), a_cube, f.x(), f.y()));
    } else if (path.fixed(to)) {
      const Vec2 t = path.where(to) / kMetresPerUnit;
      energy.terms.push_back(nlp::sq_dist(x_of(from), y_of(from), a_square, t.x(), t.y()));
      energy.terms.push_back(nlp::dist_cube(x_of(from), y_of(from), a_cube, t.x(), t.y()));
    } else {
      energy.terms.push_back(nlp::sq_diff(x_of(to), x_of(from), y_of(to), y_of(from), a_square));
      energy.terms.push_back(nlp::diff_cube(x_of(to), x_of(from), y_of(to), y_of(from), a_cube));
    }
    energy.terms.push_back(nlp::linear(y + j, a_slack));

    // s (y^-2 - 2 yl y - 2 k^2 d_l.d / v0^2) <= s (-yl^2 - k^2 |d_l|^2 / v0^2), s = yl^2 (rows ~ 1).
    const double s = yl * yl;
    const double w = 2.0 * k * k / (v0 * v0);  // per km^2 of d_l.d
    nlp::Row slack;
    slack.terms.push_back(nlp::inv_sq(y + j, s));
    slack.terms.push_back(nlp::linear(y + j, -2.0 * s * yl));
    double upper = -s * (yl * yl + k * k * d_km.squaredNorm() / (v0 * v0));
    for (int axis = 0; axis < 2; ++axis) {
      const double coef = -s * w * d_km[axis];  // times (to - from)[axis]
      if (path.fixed(to)) upper -= coef * path.where(to)[axis] / kMetresPerUnit;
      else slack.terms.push_back(nlp::linear(axis == 0 ? x_of(to) : y_of(to), coef));
      if (path.fixed(from)) upper += coef * path.where(from)[axis] / kMetresPerUnit;
      else slack.terms.push_back(nlp::linear(axis == 0 ? x_of(from) : y_of(from), -coef));
    }
    slack.upper = upper;
    problem.add_row(std::move(slack));
  }
  return bound;
}

}  // namespace uav_relay_planner
