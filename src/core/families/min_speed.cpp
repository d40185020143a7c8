// Minimum speed of a fixed wing (vehicle.propulsion fixed_wing): every move of the flown path
// (fixed start, slots, fixed end) is at least d = vehicle.fixed_wing.min_speed_mps * slot_s long,
// so the aircraft never flies below its stall speed (it cannot hover). Off for a rotary wing. The
// bound is the existing key vehicle.fixed_wing.min_speed_mps (the propulsion model's own floor),
// not a second key that could disagree with it.
//
// Nonconvex (|q[n+1] - q[n]| >= d is reverse-convex): the rows are its tangent at the current plan,
// u . (q[n+1] - q[n]) >= d with u the unit direction of the current move, which implies the true
// constraint (u . m <= |m|) and holds at the current plan when it does, as no_fly's half-planes.
#include "uav_relay_planner/families/family.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "uav_relay_planner/model/format.h"
#include "uav_relay_planner/model/input_error.h"
#include "uav_relay_planner/model/propulsion.h"
#include "common.h"

namespace uav_relay_planner {
namespace {

using families_detail::FlownPoints;
using families_detail::positive_part;

bool fixed_wing(const Scenario& s) { return s.vehicle.propulsion.kind == PropulsionKind::kFixedWing; }

class MinSpeed final : public ConstraintFamily {
 public:
  const char* name() const override { return "min_speed"; }
  const char* scale() const override { return "V"; }
  // max over the flown path's moves of (d - |move|)+ / V; 0 for a rotary wing.
  double violation(const EvalContext& c, double*) const override {
    if (!fixed_wing(c.scenario)) return 0.0;
    const double least = c.scenario.vehicle.propulsion.fixed_wing.min_speed_mps * c.scenario.slot_s;
    double worst = 0.0;
    for (size_t i = 0; i + 1 < c.path.size(); ++i)
      worst = std::max(worst, positive_part(least - (c.path[i + 1] - c.path[i]).norm()));
    return worst / c.scenario.step_m();
  }
  RowPhase phase() const override { return RowPhase::kPositions; }
  // One linear row per move: u . (q[i+1] - q[i]) >= d (km), u the current move's direction (a
  // zero current move takes the previous move's, or +x: any unit u gives a valid restriction).
  void add_rows(const RowContext& c) const override {
    if (!c.positions || !fixed_wing(c.scenario)) return;
    const FlownPoints path(c.scenario, c.current);
    const std::vector<int>& points = path.points;
    const double least_km = c.scenario.vehicle.propulsion.fixed_wing.min_speed_mps * c.scenario.slot_s / kMetresPerUnit;
    Vec2 u(1.0, 0.0);
    c.problem.begin_constraints("min_speed");
    for (size_t i = 0; i + 1 < points.size(); ++i) {
      const int from = points[i], to = points[i + 1];
      if (path.fixed(from) && path.fixed(to)) continue;
      const Vec2 move = path.where(to) - path.where(from);
      if (move.norm() > 0.0) u = move / move.norm();
      nlp::Row row;
      row.lower = least_km;
      for (const auto& [p, sign] : {std::pair<int, double>{to, 1.0}, std::pair<int, double>{from, -1.0}}) {
        if (path.fixed(p)) {
          row.lower -= sign * u.dot(path.where(p)) / kMetresPerUnit;
        } else {
          row.terms.push_back(nlp::linear(c.positions->x(p), sign * u.x()));
          row.terms.push_back(nlp::linear(c.positions->y(p), sign * u.y()));
        }
      }
      c.problem.add_row(std::move(row));
    }
  }
  // The key is vehicle.fixed_wing.min_speed_mps (validated > 0 with the model); here only that the
  // mobility bound leaves room for it.
  void validate(const Scenario& s) const override {
    if (!fixed_wing(s)) return;
    const double v_min = s.vehicle.propulsion.fixed_wing.min_speed_mps;
    if (!(v_min < s.max_speed_mps))
      throw InputError("vehicle.fixed_wing.min_speed_mps", "must be below max_speed_mps for a fixed wing (got " +
                       format_number(v_min) + " m/s and max_speed_mps " + format_number(s.max_speed_mps) + " m/s)");
    if (!s.max_accel_mps2) return;
    // Under an acceleration limit the first move from a fixed start is at most (|v0| + A dt) dt and
    // the last move into a fixed end reached at rest at most A dt^2: no plan exists when that is
    // below d, which is said here rather than as "no feasible plan".
    const double dv = *s.max_accel_mps2 * s.slot_s;
    const double v0 = s.start_velocity_mps().norm();
    if (s.start && v0 + dv < v_min)
      throw InputError("vehicle.fixed_wing.min_speed_mps", "a fixed wing cannot leave the fixed start at " + format_number(v0) +
                       " m/s (vehicle.start_velocity_mps) under max_accel_mps2: its first move reaches at most " +
                       format_number(v0 + dv) + " m/s (start speed + max_accel_mps2 * slot_s), below the " +
                       format_number(v_min) + " m/s minimum; give it a start velocity or free the start");
    if (s.end && s.vehicle.end_at_rest && dv < v_min)
      throw InputError("vehicle.end_at_rest", "a fixed wing cannot stop at the fixed end under max_accel_mps2: its last move "
                       "reaches at most " + format_number(dv) + " m/s (max_accel_mps2 * slot_s), below "
                       "vehicle.fixed_wing.min_speed_mps " + format_number(v_min) + " m/s; set vehicle.end_at_rest: false");
  }
};

}  // namespace

const ConstraintFamily& min_speed_family() {
  static const MinSpeed family;
  return family;
}

}  // namespace uav_relay_planner
