// A fixed wing's starting plan keeps moving (keep_moving.h).
#include "uav_relay_planner/starts/keep_moving.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/model/propulsion.h"

namespace uav_relay_planner {
namespace {

constexpr double kLengthMargin = 1e-7;  // l = d (1 + margin): round-off cannot make a move shorter than d
constexpr int kSidesPerTurn = 8;        // a loiter of m moves makes max(1, m / 8) turns

// k >= 3 chords of length l on one circle from a to b, |b - a| = D < l, turning `turns` times:
// the radius solves 2 k asin(l / 2r) + 2 asin(D / 2r) = 2 pi turns (the chords go the long way
// round; the left side is decreasing in r, >= k pi at r = l / 2). Writes points 1 .. k-1.
void circle_chords(const Vec2& a, const Vec2& b, int k, double l, const Vec2& u, Vec2* out) {
  const double D = (b - a).norm();
  const int turns = std::max(1, k / kSidesPerTurn);
  auto g = [&](double r) { return 2.0 * k * std::asin(std::min(1.0, l / (2.0 * r))) + 2.0 * std::asin(std::min(1.0, D / (2.0 * r))); };
  double lo = 0.5 * std::max(l, D), hi = lo + (k * l + D) / (4.0 * turns) + l;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) > 2.0 * M_PI * turns ? lo : hi) = mid;
  }
  const double r = 0.5 * (lo + hi);
  const Vec2 n(-u.y(), u.x());
  const Vec2 centre = 0.5 * (a + b) + n * std::sqrt(std::max(0.0, r * r - 0.25 * D * D));
  const double theta0 = std::atan2(a.y() - centre.y(), a.x() - centre.x());
  const double step = (2.0 * M_PI * turns - 2.0 * std::asin(std::min(1.0, D / (2.0 * r)))) / k;
  auto at = [&](double angle) { return Vec2(centre + r * Vec2(std::cos(angle), std::sin(angle))); };
  // One of the two senses ends at b.
  const double sense = (at(theta0 + k * step) - b).norm() <= (at(theta0 - k * step) - b).norm() ? 1.0 : -1.0;
  for (int t = 1; t < k; ++t) out[t] = at(theta0 + sense * t * step);
}

// Points a+1 .. b-1 of `p` anew: m = b - a moves from p[a] to p[b], each of length >= l (see the header).
void refly(std::vector<Vec2>& p, size_t a, size_t b, double l, const Vec2& hint) {
  const Vec2 from = p[a], to = p[b];
  const int m = static_cast<int>(b - a);
  const double D = (to - from).norm();
  if (D >= m * l) {  // long enough: evenly spaced
    for (int t = 1; t < m; ++t) p[a + t] = from + (to - from) * (double(t) / m);
    return;
  }
  const Vec2 u = D > 0.0 ? Vec2((to - from) / D) : hint;
  int straight = static_cast<int>(std::floor(D / l));
  if (m - straight == 1) --straight;  // leave the loop two moves
  for (int t = 1; t <= straight; ++t) p[a + t] = from + t * l * u;
  const Vec2 loop_from = p[a + straight];
  const int k = m - straight;
  if (k == 2) {  // out and back: the apex l from both ends
    const double half = 0.5 * (to - loop_from).norm();
    p[a + straight + 1] = 0.5 * (loop_from + to) + Vec2(-u.y(), u.x()) * std::sqrt(std::max(0.0, l * l - half * half));
    return;
  }
  circle_chords(loop_from, to, k, l, u, &p[a + straight]);
}

}  // namespace

Plan keep_moving(const Scenario& scenario, Plan plan) {
  if (scenario.vehicle.propulsion.kind != PropulsionKind::kFixedWing || plan.slots() == 0) return plan;
  const double least = scenario.vehicle.propulsion.fixed_wing.min_speed_mps * scenario.slot_s;
  const double l = std::min(least * (1.0 + kLengthMargin), scenario.step_m());
  std::vector<Vec2> p = flown_path(scenario, plan);
  const size_t moves = p.size() - 1;
  auto slow = [&](size_t i) { return (p[i + 1] - p[i]).norm() < least; };
  bool changed = false;
  for (size_t i = 0; i < moves;) {
    if (!slow(i)) {
      ++i;
      continue;
    }
    size_t a = i, b = i + 1;
    while (b < moves && slow(b)) ++b;
    if (b - a == 1) {  // one move cannot loop: take a neighbour with it
      if (b < moves) ++b;
      else if (a > 0) --a;
      else break;
    }
    Vec2 hint(1.0, 0.0);
    if (a > 0 && (p[a] - p[a - 1]).norm() > 0.0) hint = (p[a] - p[a - 1]).normalized();
    refly(p, a, b, l, hint);
    changed = true;
    i = b;
  }
  if (!changed) return plan;
  const int offset = scenario.start ? 1 : 0;
  for (int n = 0; n < plan.slots(); ++n) plan.set_position(n, p[n + offset]);
  return plan;
}

}  // namespace uav_relay_planner
