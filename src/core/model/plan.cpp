// Plan helpers (plan.h).
#include "uav_relay_planner/model/plan.h"

namespace uav_relay_planner {

Plan hover_plan(int slots, const Vec2& at) {
  const std::size_t n = slots > 0 ? static_cast<std::size_t>(slots) : 0;
  Plan plan;
  plan.x_m.assign(n, at.x());
  plan.y_m.assign(n, at.y());
  plan.source_power_w.assign(n, 0.0);
  plan.relay_power_w.assign(n, 0.0);
  return plan;
}

}  // namespace uav_relay_planner
