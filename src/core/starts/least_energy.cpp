#include "uav_relay_planner/starts/least_energy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/model/format.h"
#include "uav_relay_planner/starts/initial_plan.h"
#include "uav_relay_planner/starts/speed_profile.h"

namespace uav_relay_planner {
namespace {

// P convex on [from, to]: every second difference on a fine grid is >= 0 (up to round-off).
bool convex_on(const PropulsionModel& m, double from, double to) {
  constexpr int kSteps = 2000;
  if (to <= from) return true;
  const double h = (to - from) / kSteps;
  for (int i = 1; i < kSteps; ++i) {
    const double v = from + i * h;
    const double second = m.power_w(v + h) - 2.0 * m.power_w(v) + m.power_w(v - h);
    if (second < -1e-9 * std::max(1.0, m.power_w(v))) return false;
  }
  return true;
}

// A plan whose flown path starts at `from` and goes along `direction` by the move lengths `d`
// (scenario.moves() of them), equal power.
Plan plan_along(const Scenario& s, const Vec2& from, const Vec2& direction, const std::vector<double>& d) {
  Plan plan = hover_plan(s.slots(), from);
  double flown = 0.0;
  int move = 0;
  // A free start is the first slot itself (no move before it).
  for (int n = s.start ? 0 : 1; n < plan.slots(); ++n) {
    flown += d[move++];
    plan.set_position(n, from + flown * direction);
  }
  set_equal_power(s, plan);
  return plan;
}

}  // namespace

std::string LeastEnergy::describe() const {
  const std::string moves_at =
      std::to_string(moves) + " moves of the slot at " + format_number(speed_mps) + " m/s at least";
  if (distance_m > 0.0)
    return "fixed start and end " + format_number(distance_m) + " m apart: " + moves_at;
  return "a free end: " + std::to_string(moves) + " moves at the least-power speed " + format_number(speed_mps) + " m/s";
}

LeastEnergy least_mission_energy(const Scenario& s) {
  LeastEnergy least;
  const PropulsionModel& m = s.vehicle.propulsion;
  least.moves = s.moves();
  if (s.start && s.end) least.distance_m = (*s.end - *s.start).norm();
  if (m.kind != PropulsionKind::kRotaryWing) {
    least.energy_j = std::numeric_limits<double>::quiet_NaN();
    return least;
  }
  const double total_s = least.moves * s.slot_s;
  const double mean_mps = total_s > 0.0 ? least.distance_m / total_s : 0.0;
  const double least_power_mps = m.min_power_speed_mps();
  least.speed_mps = std::max(mean_mps, least_power_mps);
  least.convex_above_least_power = convex_on(m, least_power_mps, std::max(least.speed_mps, s.max_speed_mps));
  // Without convexity above V* the envelope can lie below P there: fall back to the global floor.
  const double power = least.convex_above_least_power ? m.power_w(least.speed_mps) : m.power_w(least_power_mps);
  least.energy_j = total_s * power;
  return least;
}

std::optional<Plan> least_energy_plan(const Scenario& s) {
  const LeastEnergy least = least_mission_energy(s);
  if (!std::isfinite(least.energy_j)) return std::nullopt;
  const int moves = s.moves();
  if (moves <= 0) return std::nullopt;
  const double step = least.speed_mps * s.slot_s;  // the move length at the floor's speed
  const Vec2 alice(s.alice.x(), s.alice.y()), bob(s.bob.x(), s.bob.y());
  if (s.start && s.end) {
    const double length = least.distance_m;
    if (step * moves <= length * (1.0 + 1e-12)) {  // the mean speed: the straight line
      if (s.max_accel_mps2) return ramped_line_plan(s);
      return initial_plan(s);
    }
    if (s.max_accel_mps2) return ramped_line_plan(s);  // a sharp corner would break the limit
    // A detour through one corner, both legs equal, of total length moves * step.
    const double half = 0.5 * moves * step;
    const Vec2 mid = 0.5 * (*s.start + *s.end);
    const Vec2 axis = length > 0.0 ? Vec2((*s.end - *s.start) / length) : Vec2(1.0, 0.0);
    const Vec2 normal(-axis.y(), axis.x());
    const double h = std::sqrt(std::max(0.0, half * half - 0.25 * length * length));
    return polyline_plan(s, {mid + h * normal});
  }
  // A free end: a straight line of moves * step. From the fixed end towards the other node, or
  // with both ends free along Alice -> Bob about its middle.
  const double length = moves * step;
  Vec2 from, direction;
  if (s.start) {
    from = *s.start;
    direction = bob - from;
  } else if (s.end) {
    direction = *s.end - alice;
    from = *s.end - length * (direction.norm() > 0.0 ? Vec2(direction.normalized()) : Vec2(1.0, 0.0));
  } else {
    direction = bob - alice;
    from = 0.5 * (alice + bob) - 0.5 * length * (direction.norm() > 0.0 ? Vec2(direction.normalized()) : Vec2(1.0, 0.0));
  }
  direction = direction.norm() > 0.0 ? Vec2(direction.normalized()) : Vec2(1.0, 0.0);
  std::vector<double> d(moves, step);
  if (s.max_accel_mps2) {
    const double a = 0.99 * *s.max_accel_mps2 * s.slot_s * s.slot_s;  // a little inside, as ramped_line_plan
    const RampEnds ends{s.start ? s.start_velocity_mps().norm() * s.slot_s / a : kFreeEnd,
                        s.end && s.vehicle.end_at_rest ? 0.0 : kFreeEnd};
    d = ramped_moves_m(length, moves, a, s.step_m(), ends);
    if (static_cast<int>(d.size()) != moves) return std::nullopt;
  }
  return plan_along(s, from, direction, d);
}

}  // namespace uav_relay_planner
