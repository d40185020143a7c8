#include "uav_relay_planner/initial_plan.h"

#include <algorithm>

#include "uav_relay_planner/evaluator.h"

namespace uav_relay_planner {

Plan straight_line_trajectory(const Scenario& scenario) {
  const int slots = scenario.slots();
  const int fixed_ends = (scenario.start ? 1 : 0) + (scenario.end ? 1 : 0);
  const int moves = slots - 1 + fixed_ends;
  Vec2 from = scenario.start.value_or(Vec2(scenario.alice.x(), scenario.alice.y()));
  Vec2 to = scenario.end.value_or(Vec2(scenario.bob.x(), scenario.bob.y()));
  const double reach = moves * scenario.step_m();
  const double length = (to - from).norm();
  if (length > reach && fixed_ends < 2) {  // validated reachable when both ends are fixed
    const Vec2 middle = 0.5 * (from + to), half = 0.5 * (to - from) * (reach / length);
    if (!scenario.start) from = scenario.end ? Vec2(to - 2.0 * half) : Vec2(middle - half);
    if (!scenario.end) to = scenario.start ? Vec2(from + 2.0 * half) : Vec2(middle + half);
  }
  Plan plan = hover_plan(slots, from);
  const int offset = scenario.start ? 1 : 0;
  for (int n = 0; n < slots; ++n) plan.set_position(n, from + (to - from) * (double(n + offset) / moves));
  return plan;
}

void set_equal_power(const Scenario& scenario, Plan& plan) {
  const int slots = plan.slots();
  const double share = double(slots) / (slots - 1);
  for (int n = 0; n < slots; ++n) {
    plan.source_power_w[n] = n + 1 < slots ? share * scenario.source_budget_w() : 0.0;
    plan.relay_power_w[n] = n > 0 ? share * scenario.relay_budget_w() : 0.0;
  }
}

Plan initial_plan(const Scenario& scenario) {
  Plan plan = straight_line_trajectory(scenario);
  set_equal_power(scenario, plan);
  return plan;
}

double scale_relay_power_to_feasible(const Scenario& scenario, Plan& plan) {
  // Aim well inside the tolerance: a start right at its edge leaves later steps no margin.
  const double target = 1e-3 * kFeasibilityTolerance;
  if (evaluate(scenario, plan).max_violation <= target) return 1.0;
  const std::vector<double> full = plan.relay_power_w;
  auto feasible_at = [&](double factor) {
    for (size_t n = 0; n < full.size(); ++n) plan.relay_power_w[n] = factor * full[n];
    return evaluate(scenario, plan).max_violation <= target;
  };
  double low = 0.0, high = 1.0;
  for (int i = 0; i < 50 && high - low > 1e-12; ++i) {
    const double mid = 0.5 * (low + high);
    (feasible_at(mid) ? low : high) = mid;
  }
  feasible_at(low);
  return low;
}

}  // namespace uav_relay_planner
