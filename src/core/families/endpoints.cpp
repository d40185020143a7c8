// Start and end (paper (vb), (vc)): a fixed start is at most V from slot 1, a fixed end at most V
// from slot N. Free endpoints have no rule.
#include "uav_relay_planner/families/family.h"

#include "common.h"

namespace uav_relay_planner {
namespace {

using families_detail::positive_part;

class Endpoint final : public ConstraintFamily {
 public:
  explicit Endpoint(bool start) : start_(start) {}
  const char* name() const override { return start_ ? "start" : "end"; }
  const char* scale() const override { return "V"; }
  // (|q[0] - q0| - V)+ / V, or (|qF - q[N-1]| - V)+ / V; 0 when free
  double violation(const EvalContext& c, double*) const override {
    const std::optional<Vec2>& point = start_ ? c.scenario.start : c.scenario.end;
    if (!point) return 0.0;
    const double step = c.scenario.step_m();
    const Vec2 q = c.plan.position(start_ ? 0 : c.plan.slots() - 1);
    return positive_part((start_ ? Vec2(q - *point) : Vec2(*point - q)).norm() - step) / step;
  }
  RowPhase phase() const override { return RowPhase::kPositions; }
  // |q - point|^2 / V^2 <= 1 on the first or last slot.
  void add_rows(const RowContext& c) const override {
    const std::optional<Vec2>& point = start_ ? c.scenario.start : c.scenario.end;
    if (!c.positions || !point) return;
    const double step = c.scenario.step_m() / kMetresPerUnit;
    const double inv_step_sq = 1.0 / (step * step);
    const int slot = start_ ? 0 : c.positions->slots() - 1;
    c.problem.begin_constraints(name());
    nlp::Row row;
    const Vec2 p = *point / kMetresPerUnit;
    row.terms.push_back(nlp::sq_dist(c.positions->x(slot), c.positions->y(slot), inv_step_sq, p.x(), p.y()));
    row.upper = 1.0;
    c.problem.add_row(std::move(row));
  }

 private:
  bool start_;
};

}  // namespace

const ConstraintFamily& start_family() {
  static const Endpoint family(true);
  return family;
}

const ConstraintFamily& end_family() {
  static const Endpoint family(false);
  return family;
}

}  // namespace uav_relay_planner
