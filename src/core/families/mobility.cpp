// Mobility (paper (va)): every move between consecutive slots is at most V = max_speed_mps * slot_s.
#include "uav_relay_planner/families/family.h"

#include <algorithm>

#include "common.h"

namespace uav_relay_planner {
namespace {

using families_detail::positive_part;

class Mobility final : public ConstraintFamily {
 public:
  const char* name() const override { return "mobility"; }
  const char* scale() const override { return "V"; }
  // max_n (|q[n+1] - q[n]| - V)+ / V
  double violation(const EvalContext& c, double*) const override {
    const double step = c.scenario.step_m();
    double worst = 0.0;
    for (int n = 0; n + 1 < c.plan.slots(); ++n)
      worst = std::max(worst, positive_part((c.plan.position(n + 1) - c.plan.position(n)).norm() - step) / step);
    return worst;
  }
  RowPhase phase() const override { return RowPhase::kPositions; }
  // Rows |q[n+1] - q[n]|^2 / V^2 <= 1 (km), so every row has unit scale.
  void add_rows(const RowContext& c) const override {
    if (!c.positions) return;
    const double step = c.scenario.step_m() / kMetresPerUnit;
    const double inv_step_sq = 1.0 / (step * step);
    const PositionSet& q = *c.positions;
    c.problem.begin_constraints("mobility");
    for (int n = 0; n + 1 < q.slots(); ++n) {
      nlp::Row row;
      row.terms.push_back(nlp::sq_diff(q.x(n + 1), q.x(n), q.y(n + 1), q.y(n), inv_step_sq));
      row.upper = 1.0;
      c.problem.add_row(std::move(row));
    }
  }
};

}  // namespace

const ConstraintFamily& mobility_family() {
  static const Mobility family;
  return family;
}

}  // namespace uav_relay_planner
