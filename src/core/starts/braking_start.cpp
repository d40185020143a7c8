// The braking start of a resumed horizon (initial_plan.h).
#include <algorithm>
#include <vector>

#include "uav_relay_planner/starts/initial_plan.h"
#include "uav_relay_planner/starts/speed_profile.h"

namespace uav_relay_planner {

std::optional<Plan> braking_start_plan(const Scenario& s) {
  if (!s.initial_state || !s.max_accel_mps2 || !s.start) return std::nullopt;
  const double a = *s.max_accel_mps2 * s.slot_s * s.slot_s;
  const int slots = s.slots();
  const int moves = slots + (s.end ? 1 : 0);  // start -> q[0], ..., q[N-1] (-> end)
  std::vector<Vec2> step;                     // one move per slot
  // Brake: each move a shorter, same direction, down to a hover (a zero move).
  Vec2 m = s.initial_state->velocity_mps * s.slot_s;
  if (const auto& flown = s.initial_state->flown_velocity_mps) {
    // Two velocities (measured and flown): the first move halfway between them fits both if any does.
    const Vec2 f = *flown * s.slot_s;
    if ((m - f).norm() > 2.0 * a) return std::nullopt;
    m = 0.5 * (m + f);
    step.push_back(m);
  }
  while (m.norm() > 0.0 && static_cast<int>(step.size()) <= moves) {
    const double left = std::max(0.0, m.norm() - a);
    m = left > 0.0 ? Vec2(m * (left / m.norm())) : Vec2::Zero();
    step.push_back(m);
  }
  Vec2 at = *s.start;
  for (const Vec2& d : step) at += d;
  if (s.end) {  // then hover to hover to the end, ramped
    const Vec2 to_end = *s.end - at;
    const double distance = to_end.norm();
    if (distance > 0.0) {
      const int trip = fewest_ramped_moves(distance, a, s.step_m(), RampEnds{}, moves);  // hover to hover
      if (trip < 0) return std::nullopt;                                                   // does not fit
      for (double d : ramped_moves_m(distance, trip, a, s.step_m(), RampEnds{})) step.push_back(d * to_end / distance);
    }
  }
  if (static_cast<int>(step.size()) > moves) return std::nullopt;  // does not fit the horizon
  step.resize(moves, Vec2::Zero());                               // hover at the end
  Plan plan = hover_plan(slots, *s.start);
  Vec2 q = *s.start;
  for (int n = 0; n < slots; ++n) plan.set_position(n, q += step[n]);
  if (s.end) plan.set_position(slots - 1, *s.end - step[slots]);  // the last move lands on the end exactly
  set_equal_power(s, plan);
  return plan;
}

}  // namespace uav_relay_planner
