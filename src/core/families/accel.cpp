// Acceleration limit: |q[n+1] - 2 q[n] + q[n-1]| / slot_s^2 <= max_accel_mps2 over the flown
// path, the fixed start and end included (a plan a real multirotor can follow). Off unless
// max_accel_mps2 is set. A fixed start is left with the vehicle profile's start velocity (at rest
// by default: the point one slot before it is the start), and a fixed end is reached at rest
// unless vehicle.end_at_rest is false (the point one slot after it is the end), so the flight
// reference (flight/reference.h) starts and stops within the limit too. A convex second-order constraint, enforced exactly (not linearised) in
// the trajectory SCP and the joint NLP, so an accel-feasible current plan stays feasible there.
// A mission under way (initial_state) adds the point flown one slot before the start,
// start - velocity_mps * slot_s: the first hop then respects the UAV's current velocity, so the
// spliced mission has no jump in velocity. With a measured velocity (odometry) that differs from
// the kept slots' last move, the first hop respects both: the UAV's motion and the whole
// mission's flown path, which the evaluator judges across the splice.
#include "uav_relay_planner/families/family.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "uav_relay_planner/model/format.h"
#include "uav_relay_planner/model/input_error.h"
#include "common.h"

namespace uav_relay_planner {
namespace {

using families_detail::FlownPoints;
using families_detail::positive_part;

// Where the UAV was one slot before a fixed start (one point per velocity it carries in): a
// resumed horizon's carried velocities, or a fresh mission's start velocity from the vehicle
// profile (at rest by default: the point is the start itself). None with a free start.
std::vector<Vec2> points_before_start(const Scenario& s) {
  std::vector<Vec2> before;
  if (!s.start) return before;
  before.push_back(*s.start - s.start_velocity_mps() * s.slot_s);
  if (!s.initial_state) return before;
  if (s.initial_state->flown_velocity_mps)
    before.push_back(*s.start - *s.initial_state->flown_velocity_mps * s.slot_s);
  return before;
}

// A fixed end the vehicle profile stops at: one more second difference, to the end held a slot.
bool stops_at_end(const Scenario& s) { return s.end.has_value() && s.vehicle.end_at_rest; }

// Half-width of the band each linear second-difference row is held in [km], times max(1, |bound|)
// (the fixed endpoints' part, at most kMaxBandScale km here).
constexpr double kBand_km = 1e-7;
constexpr double kMaxBandScale = 10.0;

class Accel final : public ConstraintFamily {
 public:
  const char* name() const override { return "accel"; }
  const char* scale() const override { return "max_accel_mps2"; }
  const char* measure_name() const override { return "worst_accel_mps2"; }

  // (worst - A)+ / A; the measure is the worst second difference [m/s^2], reported with or
  // without a limit.
  double violation(const EvalContext& c, double* measure) const override {
    const double dt2 = c.scenario.slot_s * c.scenario.slot_s;
    double worst = 0.0;
    for (size_t i = 1; i + 1 < c.path.size(); ++i)
      worst = std::max(worst, (c.path[i + 1] - 2.0 * c.path[i] + c.path[i - 1]).norm() / dt2);
    for (const Vec2& before : points_before_start(c.scenario))
      if (c.path.size() >= 2) worst = std::max(worst, (c.path[1] - 2.0 * c.path[0] + before).norm() / dt2);
    if (stops_at_end(c.scenario) && c.path.size() >= 2)  // the point after the end is the end
      worst = std::max(worst, (c.path[c.path.size() - 2] - c.path.back()).norm() / dt2);
    if (measure) *measure = worst;
    if (!c.scenario.max_accel_mps2) return 0.0;
    return positive_part(worst - *c.scenario.max_accel_mps2) / *c.scenario.max_accel_mps2;
  }

  RowPhase phase() const override { return RowPhase::kPositions; }

  // Per interior point i of the path (start?, q[0..N-1], end?): a normalised second difference
  // (ax, ay) in [-1, 1]^2 with s * a = p[i+1] - 2 p[i] + p[i-1] (linear rows; a fixed endpoint's
  // coordinates go to the bound), s = A slot_s^2 in km, and ax^2 + ay^2 <= 1.
  void add_rows(const RowContext& c) const override {
    const Scenario& sc = c.scenario;
    if (!c.positions || !sc.max_accel_mps2) return;
    const double scale_km = *sc.max_accel_mps2 * sc.slot_s * sc.slot_s / kMetresPerUnit;
    const FlownPoints path(sc, c.current);
    const std::vector<int>& points = path.points;
    // -2 - j: the j-th point before a resumed start (fixed, like the endpoints).
    const std::vector<Vec2> before = points_before_start(sc);
    auto where = [&](int p) { return p <= -2 ? before[-2 - p] : path.where(p); };
    // Second differences (prev, mid, next): each point before the start, then the path's own.
    std::vector<std::array<int, 3>> triples;
    if (points.size() >= 2)
      for (size_t j = 0; j < before.size(); ++j) triples.push_back({-2 - static_cast<int>(j), points[0], points[1]});
    for (size_t i = 1; i + 1 < points.size(); ++i) triples.push_back({points[i - 1], points[i], points[i + 1]});
    // The end held one slot (index slots + 1 is fixed at the end, FlownPoints::where).
    if (stops_at_end(sc) && points.size() >= 2) triples.push_back({points[points.size() - 2], path.slots, path.slots + 1});
    if (triples.empty()) return;
    const int count = static_cast<int>(triples.size());
    const int a = c.problem.add_variables("accel", 2 * count, -1.0, 1.0, 0.0);
    c.problem.begin_constraints("accel");
    for (int j = 0; j < count; ++j) {
      const int prev = triples[j][0], mid = triples[j][1], next = triples[j][2];
      const Vec2 d0 = where(next) - 2.0 * where(mid) + where(prev);
      for (int axis = 0; axis < 2; ++axis) {
        const int v = a + 2 * j + axis;
        c.problem.set_variable(v, -1.0, 1.0, std::clamp(d0[axis] / kMetresPerUnit / scale_km, -1.0, 1.0));
        nlp::Row row;
        double constant_km = 0.0;  // fixed endpoints' part, moved to the bound
        const double weights[3] = {1.0, -2.0, 1.0};
        const int at[3] = {prev, mid, next};
        for (int k = 0; k < 3; ++k) {
          if (path.fixed(at[k])) {
            constant_km += weights[k] * where(at[k])[axis] / kMetresPerUnit;
          } else {
            row.terms.push_back(nlp::linear(axis == 0 ? c.positions->x(at[k]) : c.positions->y(at[k]), weights[k]));
          }
        }
        row.terms.push_back(nlp::linear(v, -scale_km));
        // Ipopt relaxes every bound by 1e-8 relative, so an exact equality row would have crossed
        // bounds: a band of kBand_km instead, paid for by the tighter norm row below.
        const double band = kBand_km * std::max(1.0, std::abs(constant_km));
        row.lower = -constant_km - band;
        row.upper = -constant_km + band;
        c.problem.add_row(std::move(row));
      }
      nlp::Row norm;
      norm.terms.push_back(nlp::sq_dist(a + 2 * j, a + 2 * j + 1, 1.0, 0.0, 0.0));
      const double shrink = std::max(0.0, 1.0 - 2.0 * std::sqrt(2.0) * kBand_km * kMaxBandScale / scale_km);
      norm.upper = shrink * shrink;
      c.problem.add_row(std::move(norm));
    }
  }

  void validate(const Scenario& s) const override {
    if (!s.max_accel_mps2) return;
    const double a = *s.max_accel_mps2;
    if (!std::isfinite(a) || a <= 0.0)
      throw InputError("max_accel_mps2", "must be a finite number > 0 [m/s^2] or null for none (got " + format_number(a) +
                       ")");
  }
};

}  // namespace

const ConstraintFamily& accel_family() {
  static const Accel family;
  return family;
}

}  // namespace uav_relay_planner
