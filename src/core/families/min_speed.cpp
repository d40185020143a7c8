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
      throw InputError("vehicle.fixed_wing.min_speed_mps: must be below max_speed_mps for a fixed wing (got " +
                       format_number(v_min) + " m/s and max_speed_mps " + format_number(s.max_speed_mps) + " m/s)");
  }
};

}  // namespace

const ConstraintFamily& min_speed_family() {
  static const MinSpeed family;
  return family;
}

}  // namespace uav_relay_planner
