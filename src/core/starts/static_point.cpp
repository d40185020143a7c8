// Static relaying's starting plan (paper Sec. V-B benchmark): the hover point maximising the
// closed-form static secrecy rate (baseline_plans.h), and the endpoint-free scenario copy.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>
#include <vector>

#include "uav_relay_planner/starts/baseline_plans.h"
#include "uav_relay_planner/model/channel.h"
#include "uav_relay_planner/starts/initial_plan.h"
#include "uav_relay_planner/model/limits.h"
#include "uav_relay_planner/starts/keep_moving.h"

namespace uav_relay_planner {

namespace {

// Per-budget SNR of a ground node seen from the UAV at horizontal point q.
double unit_snr(const Scenario& s, const Vec3& node, const Vec2& q, double budget_w) {
  return budget_w * s.ref_snr() / GroundLink(node, s.altitude_m).distance_sq_m2(q);
}

// Largest per-budget SNR over the eavesdroppers at q.
double worst_eve_snr(const Scenario& s, const Vec2& q) {
  double e = 0.0;
  for (const Vec3& eve : s.eves) e = std::max(e, unit_snr(s, eve, q, s.relay_budget_w()));
  return e;
}

struct Scored {
  Vec2 point;
  double rate;
};

}  // namespace

Scenario free_endpoints(const Scenario& scenario) {
  Scenario copy = scenario;
  copy.start.reset();
  copy.end.reset();
  return copy;
}

double static_secrecy_rate(const Scenario& s, const Vec2& q) {
  const int slots = s.slots();
  if (slots < 2) return 0.0;
  const double spread = double(slots) / (slots - 1);  // each budget over N-1 active slots
  const double a = unit_snr(s, s.alice, q, s.source_budget_w());
  const double b = unit_snr(s, s.bob, q, s.relay_budget_w());
  const double e = worst_eve_snr(s, q);
  // The relay forwards what it receives, up to what its own budget carries (uniform is optimal).
  const double x = std::min(rate_bps_hz(a * spread), rate_bps_hz(b * spread));
  return (slots - 1) * detail::slot_secrecy(x, b, e) / slots;
}

StaticPoint find_static_point(const Scenario& s) {
  StaticPoint out;
  // Points in a no-fly zone or out of the flight area are never chosen.
  auto score = [&](const Vec2& q) {
    ++out.evaluations;
    if (s.has_airspace_limits() && !point_clear(s, q, kKeepOutMargin_m)) return -std::numeric_limits<double>::infinity();
    return static_secrecy_rate(s, q);
  };

  // Coarse grid over the bounding box of the ground nodes, expanded by max(H, 10 % of the diagonal).
  Vec2 lo(s.alice.x(), s.alice.y()), hi = lo;
  auto include = [&](const Vec3& p) {
    lo = lo.cwiseMin(Vec2(p.x(), p.y()));
    hi = hi.cwiseMax(Vec2(p.x(), p.y()));
  };
  include(s.bob);
  for (const Vec3& eve : s.eves) include(eve);
  const double margin = std::max(s.altitude_m, 0.1 * (hi - lo).norm());
  lo.array() -= margin;
  hi.array() += margin;
  constexpr int kCoarseCells = 400;  // along the longer side
  const double h = std::max(hi.x() - lo.x(), hi.y() - lo.y()) / kCoarseCells;
  // Inside the coordinate range (limits.h) h > 0 and both counts are at most kCoarseCells + 1.
  const int nx = checked_count(std::ceil((hi.x() - lo.x()) / h), kCoarseCells + 1) + 1;
  const int ny = checked_count(std::ceil((hi.y() - lo.y()) / h), kCoarseCells + 1) + 1;
  if (nx < 1 || ny < 1)
    throw InputError("static", "the hover grid over the ground nodes has no finite cell size (coordinates out of range)");
  std::vector<double> grid(size_t(nx) * ny);
  auto at = [&](int i, int j) { return Vec2(lo.x() + i * h, lo.y() + j * h); };
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) grid[size_t(i) * ny + j] = score(at(i, j));

  // Local maxima of the coarse grid (ties kept), best first; refine a few of them.
  std::vector<Scored> peaks;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const double v = grid[size_t(i) * ny + j];
      bool peak = true;
      for (int di = -1; di <= 1 && peak; ++di)
        for (int dj = -1; dj <= 1 && peak; ++dj) {
          const int ii = i + di, jj = j + dj;
          if ((di || dj) && ii >= 0 && jj >= 0 && ii < nx && jj < ny && grid[size_t(ii) * ny + jj] > v) peak = false;
        }
      if (peak) peaks.push_back({at(i, j), v});
    }
  std::stable_sort(peaks.begin(), peaks.end(), [](const Scored& l, const Scored& r) { return l.rate > r.rate; });
  if (peaks.size() > 5) peaks.resize(5);

  // Local refinement: a 9 x 9 grid covering +-spacing around the best point, spacing / 4 each round,
  // down to 1 mm. The coarse peak lies within one coarse cell of the local maximum it belongs to.
  Scored best{peaks.front().point, -std::numeric_limits<double>::infinity()};
  for (Scored p : peaks) {
    for (double spacing = h; spacing > 1e-3; spacing /= 4.0) {
      const Vec2 centre = p.point;
      for (int di = -4; di <= 4; ++di)
        for (int dj = -4; dj <= 4; ++dj) {
          if (!di && !dj) continue;
          const Vec2 q = centre + Vec2(di, dj) * (spacing / 4.0);
          const double v = score(q);
          if (v > p.rate) p = {q, v};
        }
    }
    if (p.rate > best.rate) best = p;
  }
  out.point = best.point;
  out.avg_secrecy_rate_bps_hz = best.rate;
  return out;
}

Plan static_initial_plan(const Scenario& scenario, const Vec2& point) {
  Plan plan = hover_plan(scenario.slots(), point);
  set_equal_power(scenario, plan);
  return keep_moving(scenario, std::move(plan));  // a fixed wing loiters there
}

namespace detail {

// Written with expm1/log1p so small rates keep their digits.
double slot_secrecy(double x, double bob_snr, double eve_snr) {
  if (!(bob_snr > eve_snr) || x <= 0.0) return 0.0;
  return x - std::log1p(eve_snr / bob_snr * std::expm1(x * std::log(2.0))) / std::log(2.0);
}

}  // namespace detail

}  // namespace uav_relay_planner
