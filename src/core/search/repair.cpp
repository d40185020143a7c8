#include "uav_relay_planner/search/repair.h"

#include "uav_relay_planner/evaluator.h"

namespace uav_relay_planner {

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
