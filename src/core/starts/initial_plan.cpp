#include "uav_relay_planner/starts/initial_plan.h"

#include <algorithm>
#include <cmath>

#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/starts/baseline_plans.h"
#include "uav_relay_planner/starts/speed_profile.h"

namespace uav_relay_planner {

Plan straight_line_trajectory(const Scenario& scenario) {
  const int slots = scenario.slots();
  const int fixed_ends = (scenario.start ? 1 : 0) + (scenario.end ? 1 : 0);
  const int moves = scenario.moves();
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

std::optional<Plan> ramped_line_plan(const Scenario& scenario) {
  if (!scenario.max_accel_mps2) return std::nullopt;
  const Plan line = straight_line_trajectory(scenario);
  const std::vector<Vec2> path = flown_path(scenario, line);
  const Vec2 from = path.front(), to = path.back();
  const double length = (to - from).norm();
  const int moves = scenario.moves();
  // A little inside the limit: the SCP holds its accel rows slightly tighter than A.
  const double a = 0.99 * *scenario.max_accel_mps2 * scenario.slot_s * scenario.slot_s;
  const RampEnds ends{scenario.start ? scenario.start_velocity_mps().norm() * scenario.slot_s / a : kFreeEnd,
                      scenario.end && scenario.vehicle.end_at_rest ? 0.0 : kFreeEnd};
  std::vector<double> d = length > 0.0 ? ramped_moves_m(length, moves, a, scenario.step_m(), ends)
                                       : std::vector<double>(moves, 0.0);
  if (static_cast<int>(d.size()) != moves) return std::nullopt;  // the ramps do not fit the horizon
  Plan plan = line;
  const Vec2 direction = length > 0.0 ? Vec2((to - from) / length) : Vec2::Zero();
  double flown = 0.0;
  int move = 0;
  if (!scenario.start) plan.set_position(0, from);  // a free start is the first slot itself
  for (int n = scenario.start ? 0 : 1; n < plan.slots(); ++n) {
    flown += d[move++];
    plan.set_position(n, from + flown * direction);
  }
  set_equal_power(scenario, plan);
  return plan;
}

void set_equal_power(const Scenario& scenario, Plan& plan) {
  const int slots = plan.slots();
  const int first_relay = scenario.first_relay_slot();
  const double source_share = double(slots) / (slots - 1), relay_share = double(slots) / (slots - first_relay);
  for (int n = 0; n < slots; ++n) {
    plan.source_power_w[n] = n + 1 < slots ? source_share * scenario.source_budget_w() : 0.0;
    plan.relay_power_w[n] = n >= first_relay ? relay_share * scenario.relay_budget_w() : 0.0;
  }
}

Plan initial_plan(const Scenario& scenario) {
  Plan plan = straight_line_trajectory(scenario);
  set_equal_power(scenario, plan);
  return plan;
}

std::optional<Plan> polyline_plan(const Scenario& scenario, const std::vector<Vec2>& waypoints) {
  std::vector<Vec2> path;
  if (scenario.start) path.push_back(*scenario.start);
  path.insert(path.end(), waypoints.begin(), waypoints.end());
  if (scenario.end) path.push_back(*scenario.end);
  if (path.empty()) return std::nullopt;
  const int slots = scenario.slots();
  const int moves = scenario.moves();
  std::vector<double> at(path.size(), 0.0);  // arc length at each vertex
  for (size_t i = 1; i < path.size(); ++i) at[i] = at[i - 1] + (path[i] - path[i - 1]).norm();
  const double length = at.back();
  if (length > moves * scenario.step_m() * (1.0 - 1e-9)) return std::nullopt;
  Plan plan = hover_plan(slots, path.front());
  size_t segment = 0;
  for (int n = 0; n < slots; ++n) {
    const double s = moves > 0 ? length * double(n + (scenario.start ? 1 : 0)) / moves : 0.0;
    while (segment + 2 < path.size() && at[segment + 1] < s) ++segment;
    const double span = at[segment + 1 < path.size() ? segment + 1 : segment] - at[segment];
    const double f = span > 0.0 ? std::clamp((s - at[segment]) / span, 0.0, 1.0) : 0.0;
    const Vec2 to = segment + 1 < path.size() ? path[segment + 1] : path[segment];
    plan.set_position(n, path[segment] + f * (to - path[segment]));
  }
  set_equal_power(scenario, plan);
  return plan;
}

std::vector<Plan> multi_start_plans(const Scenario& scenario, int count) {
  std::vector<Plan> plans{initial_plan(scenario)};
  // The constant-speed line breaks an acceleration limit at its first move: a resumed horizon
  // carries a velocity in (the braking start flies it), a fresh one leaves the start at the vehicle
  // profile's velocity, at rest by default (the line, ramped).
  if (scenario.max_accel_mps2 && evaluate(scenario, plans[0]).violations.at("accel") > 0.0) {
    std::optional<Plan> start = scenario.initial_state ? braking_start_plan(scenario) : ramped_line_plan(scenario);
    if (start) plans[0] = std::move(*start);
  }
  const Vec2 alice(scenario.alice.x(), scenario.alice.y()), bob(scenario.bob.x(), scenario.bob.y());
  // A start that breaks the acceleration limit (a polyline's corners) is left out: no stage
  // repairs it. The straight line (constant velocity) and a hover always respect it.
  auto add = [&](std::optional<Plan> plan) {
    if (!plan || static_cast<int>(plans.size()) >= count) return;
    if (scenario.max_accel_mps2 && evaluate(scenario, *plan).violations.at("accel") > 0.0) return;
    plans.push_back(std::move(*plan));
  };
  if (scenario.start || scenario.end) add(polyline_plan(scenario, {alice, bob}));
  if (!scenario.start && !scenario.end) {
    // Hovering at the best static point: AO from there never ends below the static relay, and it
    // rescues short horizons where the shrunk Alice -> Bob segment passes over Eve.
    add(static_initial_plan(scenario, find_static_point(scenario).point));
    // Offset the Alice -> Bob sweep to the side of the axis away from the eavesdroppers' mean.
    Vec2 eve_mean = Vec2::Zero();
    for (const Vec3& eve : scenario.eves) eve_mean += Vec2(eve.x(), eve.y()) / double(scenario.eves.size());
    const Vec2 axis = (bob - alice).normalized();
    Vec2 normal(-axis.y(), axis.x());
    if (normal.dot(eve_mean - alice) > 0.0) normal = -normal;
    const double offset = 0.25 * (bob - alice).norm();
    add(polyline_plan(scenario, {alice + offset * normal, bob + offset * normal}));
    add(polyline_plan(scenario, {alice, 0.5 * (alice + bob) + offset * normal, bob}));
    const FerryTimeline ferry = best_ferry_timeline(scenario);
    if (ferry.fits()) add(ferry_initial_plan(scenario, ferry));
  }
  return plans;
}

}  // namespace uav_relay_planner
