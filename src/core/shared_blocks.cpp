#include "uav_relay_planner/problems/shared_blocks.h"

#include <Eigen/Geometry>
#include <algorithm>

namespace uav_relay_planner {

void add_position_variables(nlp::Problem& problem, const Scenario& scenario, const Plan& current, int& x, int& y) {
  const int slots = current.slots();
  x = problem.add_variables("x_km", slots, -nlp::kInf, nlp::kInf, 0.0);
  y = problem.add_variables("y_km", slots, -nlp::kInf, nlp::kInf, 0.0);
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
    if (scenario.flight_area) {
      low = low.cwiseMax(scenario.flight_area->min_m);
      high = high.cwiseMin(scenario.flight_area->max_m);
    }
    const Vec2 q = current.position(n);
    problem.set_variable(x + n, low.x() / kMetresPerUnit, high.x() / kMetresPerUnit, q.x() / kMetresPerUnit);
    problem.set_variable(y + n, low.y() / kMetresPerUnit, high.y() / kMetresPerUnit, q.y() / kMetresPerUnit);
  }
}

void add_mobility_rows(nlp::Problem& problem, const Scenario& scenario, int x, int y, int slots) {
  const double step = scenario.step_m() / kMetresPerUnit;
  const double inv_step_sq = 1.0 / (step * step);
  problem.begin_constraints("mobility");
  for (int n = 0; n + 1 < slots; ++n) {
    nlp::Row row;
    row.terms.push_back(nlp::sq_diff(x + n + 1, x + n, y + n + 1, y + n, inv_step_sq));
    row.upper = 1.0;
    problem.add_row(std::move(row));
  }
  auto endpoint = [&](const char* name, const std::optional<Vec2>& point, int slot) {
    if (!point) return;
    problem.begin_constraints(name);
    nlp::Row row;
    const Vec2 p = *point / kMetresPerUnit;
    row.terms.push_back(nlp::sq_dist(x + slot, y + slot, inv_step_sq, p.x(), p.y()));
    row.upper = 1.0;
    problem.add_row(std::move(row));
  };
  endpoint("start", scenario.start, 0);
  endpoint("end", scenario.end, slots - 1);
}

void add_keep_out_rows(nlp::Problem& problem, const Scenario& scenario, const Plan& current, int x, int y) {
  if (scenario.no_fly_zones.empty()) return;
  const int slots = current.slots();
  // Path points: -1 = fixed start, slots = fixed end, else the slot's variables.
  std::vector<int> points;
  if (scenario.start) points.push_back(-1);
  for (int n = 0; n < slots; ++n) points.push_back(n);
  if (scenario.end) points.push_back(slots);
  auto where = [&](int p) {
    return p < 0 ? *scenario.start : p >= slots ? *scenario.end : current.position(p);
  };
  problem.begin_constraints("keep_out");
  for (size_t i = 0; i + 1 < points.size(); ++i) {
    for (const NoFlyZone& zone : scenario.no_fly_zones) {
      const HalfPlane h = separating_half_plane(zone, where(points[i]), where(points[i + 1]), scenario.clearance_m);
      for (int p : {points[i], points[i + 1]}) {
        if (p < 0 || p >= slots) continue;  // a fixed endpoint: nothing to constrain
        nlp::Row row;
        row.terms.push_back(nlp::linear(x + p, h.normal.x()));
        row.terms.push_back(nlp::linear(y + p, h.normal.y()));
        row.lower = (h.offset_m + kKeepOutMargin_m) / kMetresPerUnit;
        problem.add_row(std::move(row));
      }
    }
  }
}

void add_budget_chain(nlp::Problem& problem, const std::string& name, int first, int count, int slots) {
  const int spent = problem.add_variables(name + ".spent", count, 0.0, 1.0, 0.0);
  problem.begin_constraints(name);
  double running = 0.0;
  for (int i = 0; i < count; ++i) {
    running += problem.start()[first + i] / slots;
    problem.set_variable(spent + i, 0.0, 1.0, std::min(running, 1.0));
    nlp::Row row;
    row.terms.push_back(nlp::linear(first + i, 1.0 / slots));
    row.terms.push_back(nlp::linear(spent + i, -1.0));
    if (i > 0) row.terms.push_back(nlp::linear(spent + i - 1, 1.0));
    row.upper = 0.0;
    problem.add_row(std::move(row));
  }
}

}  // namespace uav_relay_planner
