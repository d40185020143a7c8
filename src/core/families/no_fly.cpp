// No-fly zones: no slot and no straight flight of the flown path (fixed start, slots, fixed end)
// enters a zone inflated by clearance_m. Keys no_fly_zones and clearance_m (scenario_io.cpp,
// validate_airspace()).
#include "uav_relay_planner/families/family.h"

#include "common.h"

namespace uav_relay_planner {
namespace {

using families_detail::FlownPoints;
using families_detail::positive_part;

class NoFly final : public ConstraintFamily {
 public:
  const char* name() const override { return "no_fly"; }
  const char* scale() const override { return "V"; }
  const char* measure_name() const override { return "no_fly_violation_m"; }
  // Deepest incursion into a zone (inflated by clearance) / V, over the points and segments.
  double violation(const EvalContext& c, double* measure) const override {
    if (!c.scenario.has_airspace_limits()) return 0.0;
    const double incursion_m = positive_part(path_incursion_m(c.scenario.no_fly_zones, c.scenario.clearance_m, {}, c.path));
    if (measure) *measure = incursion_m;
    return incursion_m / c.scenario.step_m();
  }
  RowPhase phase() const override { return RowPhase::kPositions; }
  // Convex restriction around the current plan: for every zone and every straight flight of the
  // path start -> q[0] .. q[N-1] -> end, both ends must lie in the zone's separating half-plane at
  // the current segment (no_fly_zone.h), so the segment, not just its ends, stays out. The
  // current plan satisfies its own rows when it is clear of the zones, which keeps SCP monotone.
  // Rows keep kKeepOutMargin_m from the inflated zone so solver round-off cannot cross it.
  void add_rows(const RowContext& c) const override {
    const Scenario& scenario = c.scenario;
    if (!c.positions || scenario.no_fly_zones.empty()) return;
    const FlownPoints path(scenario, c.current);
    const std::vector<int>& points = path.points;
    c.problem.begin_constraints("keep_out");
    for (size_t i = 0; i + 1 < points.size(); ++i) {
      for (const NoFlyZone& zone : scenario.no_fly_zones) {
        const HalfPlane h = separating_half_plane(zone, path.where(points[i]), path.where(points[i + 1]), scenario.clearance_m);
        for (int p : {points[i], points[i + 1]}) {
          if (path.fixed(p)) continue;  // a fixed endpoint: nothing to constrain
          nlp::Row row;
          row.terms.push_back(nlp::linear(c.positions->x(p), h.normal.x()));
          row.terms.push_back(nlp::linear(c.positions->y(p), h.normal.y()));
          row.lower = (h.offset_m + kKeepOutMargin_m) / kMetresPerUnit;
          c.problem.add_row(std::move(row));
        }
      }
    }
  }
};

}  // namespace

const ConstraintFamily& no_fly_family() {
  static const NoFly family;
  return family;
}

}  // namespace uav_relay_planner
