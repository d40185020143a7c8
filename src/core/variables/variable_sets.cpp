#include "uav_relay_planner/variables/variable_sets.h"

#include <Eigen/Geometry>
#include <algorithm>

namespace uav_relay_planner {

PositionSet PositionSet::add(nlp::Problem& problem, const Scenario& scenario, const Plan& current) {
  PositionSet set;
  const int slots = current.slots();
  set.slots_ = slots;
  set.x_ = problem.add_variables("x_km", slots, -nlp::kInf, nlp::kInf, 0.0);
  set.y_ = problem.add_variables("y_km", slots, -nlp::kInf, nlp::kInf, 0.0);
  const double step = scenario.step_m();
  Eigen::AlignedBox2d area;
  for (const Vec3* node : {&scenario.alice, &scenario.bob}) area.extend(Vec2(node->x(), node->y()));
  for (const Vec3& eve : scenario.eves) area.extend(Vec2(eve.x(), eve.y()));
  for (int n = 0; n < slots; ++n) area.extend(current.position(n));
  const double margin = std::min(slots * step, 10.0 * (area.sizes().maxCoeff() + step));
  for (int n = 0; n < slots; ++n) {
    Vec2 low = area.min() - Vec2::Constant(margin), high = area.max() + Vec2::Constant(margin);
    auto clip = [&](const std::optional<Vec2>& anchor, int moves) {
      if (!anchor) return;
      low = low.cwiseMax(*anchor - Vec2::Constant(moves * step));
      high = high.cwiseMin(*anchor + Vec2::Constant(moves * step));
    };
    clip(scenario.start, n + 1);
    clip(scenario.end, slots - n);
    const Vec2 q = current.position(n);
    problem.set_variable(set.x(n), low.x() / kMetresPerUnit, high.x() / kMetresPerUnit, q.x() / kMetresPerUnit);
    problem.set_variable(set.y(n), low.y() / kMetresPerUnit, high.y() / kMetresPerUnit, q.y() / kMetresPerUnit);
  }
  return set;
}

void PositionSet::write_to(const std::vector<double>& solution, Plan& plan) const {
  for (int n = 0; n < slots_; ++n) {
    plan.x_m[n] = solution[x(n)] * kMetresPerUnit;
    plan.y_m[n] = solution[y(n)] * kMetresPerUnit;
  }
}

PowerSet PowerSet::add(nlp::Problem& problem, const Scenario& scenario, const Plan& current, Transmitter who,
                       const std::vector<bool>& may_send) {
  PowerSet set;
  const int slots = current.slots();
  const bool source = who == Transmitter::kSource;
  set.who_ = who;
  // The relay may send in slot 0 when it carries a buffer in (initial_state.h).
  set.first_slot_ = source ? 0 : scenario.first_relay_slot();
  set.count_ = slots - (source ? 1 : set.first_slot_);
  set.budget_w_ = source ? scenario.source_budget_w() : scenario.relay_budget_w();
  const double cap = slots;  // no slot can use more than the whole budget
  set.first_ = problem.add_variables(source ? "source_power" : "relay_power", set.count_, 0.0, cap, 0.0);
  const std::vector<double>& power = source ? current.source_power_w : current.relay_power_w;
  for (int n = set.first_slot_; n < set.end_slot(); ++n) {
    const double upper = may_send.empty() || may_send[n] ? cap : 0.0;
    problem.set_variable(set.index(n), 0.0, upper, std::clamp(power[n] / set.budget_w_, 0.0, upper));
  }
  return set;
}

void PowerSet::write_to(const std::vector<double>& solution, Plan& plan) const {
  std::vector<double>& power = who_ == Transmitter::kSource ? plan.source_power_w : plan.relay_power_w;
  std::fill(power.begin(), power.end(), 0.0);
  for (int n = first_slot_; n < end_slot(); ++n) power[n] = std::max(0.0, solution[index(n)]) * budget_w_;
}

}  // namespace uav_relay_planner
