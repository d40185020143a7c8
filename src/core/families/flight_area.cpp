// Flight area: every slot and straight flight stays inside the optional rectangle. Key
// flight_area (scenario_io.cpp, validate_airspace()).
#include "uav_relay_planner/families/family.h"

#include <algorithm>

namespace uav_relay_planner {
namespace {

// The rectangle the UAV stays in; in the subproblems it clips the position boxes.
class FlightAreaFamily final : public ConstraintFamily {
 public:
  const char* name() const override { return "flight_area"; }
  const char* scale() const override { return "V"; }
  // Farthest excursion out of the area / V, over the points and segments.
  double violation(const EvalContext& c, double*) const override {
    if (!c.scenario.flight_area) return 0.0;
    return path_incursion_m({}, 0.0, c.scenario.flight_area, c.path) / c.scenario.step_m();
  }
  RowPhase phase() const override { return RowPhase::kPositions; }
  void add_rows(const RowContext& c) const override {
    if (!c.positions || !c.scenario.flight_area) return;
    const FlightArea& area = *c.scenario.flight_area;
    nlp::Problem& p = c.problem;
    for (int n = 0; n < c.positions->slots(); ++n) {
      for (int axis = 0; axis < 2; ++axis) {
        const int v = axis == 0 ? c.positions->x(n) : c.positions->y(n);
        p.set_variable(v, std::max(p.lower()[v], area.min_m[axis] / kMetresPerUnit),
                       std::min(p.upper()[v], area.max_m[axis] / kMetresPerUnit), p.start()[v]);
      }
    }
  }
};

}  // namespace

const ConstraintFamily& flight_area_family() {
  static const FlightAreaFamily family;
  return family;
}

}  // namespace uav_relay_planner
